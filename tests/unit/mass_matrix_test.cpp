// The coupled mass matrix J^T M_t J (from the modal integrals and the joint maps) against one
// computed independently from the kinetic energy 1/2 int |dR/dt|^2 dm: material points are
// placed by an independent position function, their velocities come from central differences
// in time along the motion (Richardson-extrapolated), the tether integral is a Gauss quadrature
// over material points that move out of the deployer at dx/dt = ldot, and M_ij follows from the
// polarization identity of the quadratic form (exact for quadratic + linear + constant).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "../support/dense_reference.hpp"
#include "../support/random_chain.hpp"
#include "chain/workspace.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/modal_integrals.hpp"

namespace tethys {
namespace {

struct Geometry {
  std::vector<Mat3> T;
  std::vector<Vec3> D;  // relative to the first link's origin
};

// A tether's length at time t: its profile, or a controlled reel's state l (which the flow
// below advances with its rate, the extra velocity of the kinetic energy).
double lengthAt(const LinkModel& lm, const VecX& y, double t) {
  if (lm.tether.controlledReel()) return *lm.layout.reel_length.of(y.data());
  return lm.tether.length(t).value;
}

// Independent forward kinematics: the state positions at time t.
Geometry place(const Model& model, const VecX& y, double t) {
  Geometry g;
  Vec3 D = Vec3::Zero();
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const double* p = lm.layout.coordinates().of(y.data());
    Mat3 T;
    if (lm.isTether())
      T = (Eigen::AngleAxisd(p[0], Vec3::UnitZ()) * Eigen::AngleAxisd(p[1], Vec3::UnitY()))
              .toRotationMatrix();
    else
      T = Quat(p[0], p[1], p[2], p[3]).normalized().toRotationMatrix();
    g.T.push_back(T);
    g.D.push_back(D);
    if (k + 1 < model.numLinks()) {
      Vec3 att;
      if (lm.isTether()) {
        const ModalIntegrals& mi = lm.tether.modal();
        const double l = lengthAt(lm, y, t);
        const double* d = lm.layout.modal.of(y.data());
        att = Vec3(l, 0, 0);
        for (int j = 0; j < mi.nx; ++j) att.x() += shapeU(j, 1.0) * d[mi.modeX(j)];
        for (int j = 0; j < mi.ny; ++j) att.y() += shapeV(j, 1.0) * d[mi.modeY(j)];
        for (int j = 0; j < mi.nz; ++j) att.z() += shapeV(j, 1.0) * d[mi.modeZ(j)];
      } else {
        const VectorProfile& a = model.links[k + 1].attachment;
        att = Vec3(a.x(t).value, a.y(t).value, a.z(t).value);
      }
      D += T * att;
    }
  }
  return g;
}

// Position derivative of the state for free velocities v (first-order flow direction): the
// state's velocities, then one ldot per controlled reel in chain order.
VecX positionRates(const Model& model, const VecX& y, const VecX& v) {
  VecX yd = VecX::Zero(model.stateSize());
  int reel = model.nvel;
  for (const LinkModel& lm : model.links)
    if (lm.controlledReel()) yd[lm.layout.reel_length.start] = v[reel++];
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkLayout& L = model.links[k].layout;
    // v holds the state's velocities: index = state index - npos.
    for (int i = 0; i < L.root_position.size; ++i)
      yd[L.root_position.start + i] = v[L.root_velocity.start - model.npos + i];
    const int p = L.coordinates().start, w = L.rates().start - model.npos;
    if (model.links[k].isTether()) {
      for (int i = 0; i < L.coordinates().size; ++i) yd[p + i] = v[w + i];
    } else {
      const Quat q(y[p], y[p + 1], y[p + 2], y[p + 3]);
      const Quat qd = q * Quat(0.0, v[w], v[w + 1], v[w + 2]);
      yd[p] = 0.5 * qd.w();
      yd[p + 1] = 0.5 * qd.x();
      yd[p + 2] = 0.5 * qd.y();
      yd[p + 3] = 0.5 * qd.z();
    }
  }
  return yd;
}

// Position (relative to link 0's origin) of every material point at time t + s, for points
// labelled at time t: tethers by xi at t (the label x - l is constant in time), rigid bodies
// by the centre of mass and the stowed-tether point.
std::vector<Vec3> materialPoints(const Model& model, const VecX& y0, const VecX& yd, double t,
                                 double s, const std::vector<double>& xs) {
  const VecX y = y0 + s * yd;
  const Geometry g = place(model, y, t + s);
  std::vector<Vec3> pts;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    if (lm.isTether()) {
      const ModalIntegrals& mi = lm.tether.modal();
      const double l0 = lengthAt(lm, y0, t), l1 = lengthAt(lm, y, t + s);
      for (double xi0 : xs) {
        const double xi = (xi0 * l0 + (l1 - l0)) / l1;
        const double* d = lm.layout.modal.of(y.data());
        Vec3 gpt(xi * l1, 0, 0);
        for (int j = 0; j < mi.nx; ++j) gpt.x() += shapeU(j, xi) * d[mi.modeX(j)];
        for (int j = 0; j < mi.ny; ++j) gpt.y() += shapeV(j, xi) * d[mi.modeY(j)];
        for (int j = 0; j < mi.nz; ++j) gpt.z() += shapeV(j, xi) * d[mi.modeZ(j)];
        pts.push_back(g.D[k] + g.T[k] * gpt);
      }
    } else {
      const RigidModel& rm = lm.rigid;
      pts.push_back(g.D[k] + g.T[k] * (rm.first_moment_B / rm.mass));
      pts.push_back(g.D[k] + g.T[k] * rm.stow_point_B);
    }
  }
  return pts;
}

double kineticEnergy(const Model& model, const VecX& y, const VecX& v, double t) {
  std::vector<double> xs, ws;
  gaussLegendre01(60, xs, ws);
  const VecX yd = positionRates(model, y, v);
  const double h = 1e-3;
  auto velocities = [&](double hh) {
    const auto a = materialPoints(model, y, yd, t, hh, xs),
               b = materialPoints(model, y, yd, t, -hh, xs);
    std::vector<Vec3> out(a.size());
    for (size_t i = 0; i < a.size(); ++i) out[i] = (a[i] - b[i]) / (2 * hh);
    return out;
  };
  const auto v1 = velocities(h), v2 = velocities(h / 2);
  // A pinned first link's orbital velocity is prescribed: it enters only the linear and constant
  // terms of K, which the polarization identity removes, so leave it out to avoid cancellation.
  const LinkLayout& L0 = model.links[0].layout;
  const Vec3 D0dot =
      L0.hasRootState() ? Vec3(v.segment<3>(L0.root_velocity.start - model.npos)) : Vec3::Zero();
  double K = 0.0;
  size_t idx = 0;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    auto vel = [&](size_t i) { return Vec3(D0dot + (4.0 * v2[i] - v1[i]) / 3.0); };
    if (lm.isTether()) {
      const double l = lengthAt(lm, y, t), rho = lm.tether.density;
      for (size_t q = 0; q < xs.size(); ++q) K += 0.5 * rho * l * ws[q] * vel(idx++).squaredNorm();
    } else {
      const RigidModel& rm = lm.rigid;
      const int w = lm.layout.angular_rate.start - model.npos;
      const Vec3 omega(v[w], v[w + 1], v[w + 2]);
      const Vec3 c = rm.first_moment_B / rm.mass;
      const Mat3 Icm =
          rm.inertia_origin_B - rm.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
      K += 0.5 * rm.mass * vel(idx++).squaredNorm() + 0.5 * omega.dot(Icm * omega);
      // The stowed tether leaves the deployer: a point mass -rho (l - l0) at the stow point.
      double dm = 0.0;
      if (rm.deploys_tether >= 0) {
        const TetherModel& tm = model.links[rm.deploys_tether].tether;
        dm = -tm.density * (lengthAt(model.links[rm.deploys_tether], y, t) - tm.length0);
      }
      K += 0.5 * dm * vel(idx++).squaredNorm();
    }
  }
  return K;
}

void checkMassMatrix(bool pinned, unsigned seed) {
  std::mt19937 rng(seed);
  double worst = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 1 + static_cast<int>(rng() % 5);
    opt.pinned = pinned;
    const Model model = compile(testing::randomChain(rng, opt));
    const VecX y = testing::randomState(model, rng);
    const double t = 321.0;
    Workspace ws(model);
    VecX ydot(model.stateSize());
    evaluateDerivative(model, ws, t, y.data(), ydot.data());
    const MatX M = testing::assembleDense(model, ws).M;
    const int n = model.nvel;
    VecX zero = VecX::Zero(n);
    const double K0 = kineticEnergy(model, y, zero, t);
    VecX Ki(n);
    for (int i = 0; i < n; ++i) Ki[i] = kineticEnergy(model, y, VecX::Unit(n, i), t);
    for (int i = 0; i < n; ++i) {
      for (int j = i; j < n; ++j) {
        const double Kij = kineticEnergy(model, y, VecX::Unit(n, i) + VecX::Unit(n, j), t);
        // K(ei+ej) - K(ei) - K(ej) + K(0) = M_ij (i != j);  K(2 ei) form for i == j.
        double Mij;
        if (i == j) {
          const double K2 = kineticEnergy(model, y, 2.0 * VecX::Unit(n, i), t);
          Mij = K2 - 2.0 * Ki[i] + K0;
        } else {
          Mij = Kij - Ki[i] - Ki[j] + K0;
        }
        const double scale = std::sqrt(M(i, i) * M(j, j));
        worst = std::max(worst, std::abs(Mij - M(i, j)) / scale);
        EXPECT_LE(std::abs(Mij - M(i, j)) / scale, 1e-7)
            << "M(" << i << "," << j << ") = " << M(i, j) << " vs " << Mij << ", links "
            << model.numLinks();
      }
    }
  }
  std::printf("largest |M_ij - M_ij(kinetic energy)| / sqrt(M_ii M_jj) over 6 chains: %.2e\n",
              worst);
}

// The kinetic energy's Hessian H in (the state's velocities v, the reels' ldot) by the same
// polarization (n entries).
MatX kineticHessian(const Model& model, const VecX& y, int n, double t) {
  const VecX zero = VecX::Zero(n);
  const double K0 = kineticEnergy(model, y, zero, t);
  VecX Ki(n);
  for (int i = 0; i < n; ++i) Ki[i] = kineticEnergy(model, y, VecX::Unit(n, i), t);
  MatX H(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) {
      H(i, j) = i == j ? kineticEnergy(model, y, 2.0 * VecX::Unit(n, i), t) - 2.0 * Ki[i] + K0
                       : kineticEnergy(model, y, VecX::Unit(n, i) + VecX::Unit(n, j), t) - Ki[i] -
                             Ki[j] + K0;
      H(j, i) = H(i, j);
    }
  return H;
}

// With ldot as a velocity, the l equations read f_l = H_Lv vdot + H_LL lddot + (terms without
// accelerations) while H_vv vdot + H_vL lddot = (the same), so the reels' effective inertia
// through the chain, d f_l / d lddot, is the Schur complement H_LL - H_Lv H_vv^-1 H_vL of the
// kinetic energy's Hessian. The tension-mode solve's matrix (T 23, spool mass 0) must equal it:
// random chains (free and pinned, 1 to 3 tethers, up to 3 modes), every tether on a tension reel.
TEST(MassMatrix, ReelInertiaIsTheKineticEnergysSchurComplement) {
  std::mt19937 rng(21);
  double worst = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    testing::RandomChainOptions opt;
    opt.links = 3 + 2 * static_cast<int>(rng() % 3);
    opt.pinned = trial % 2 == 1;
    opt.time_varying = false;
    SystemSpec spec = testing::randomChain(rng, opt);
    for (LinkSpec& l : spec.links) {
      if (l.kind != LinkKind::kTether) continue;
      const double l0 = l.tether.length(0.0).value;
      l.tether.length = Profile::constant(l0);
      l.tether.reel.mode = ReelMode::kTension;
      l.tether.reel.max_length = 2.0 * l0;
      l.tether.reel.min_length = 0.5 * l0;
      l.tether.reel.initial_rate = 0.3;
    }
    const Model model = compile(spec);
    const VecX y = testing::randomState(model, rng);
    const double t = 321.0;
    Workspace ws(model);
    VecX ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, t, y.data(), ydot.data()));
    const int nv = model.nvel, m = static_cast<int>(ws.data().tension_reels.size());
    const MatX H = kineticHessian(model, y, nv + m, t);
    const MatX Hvv = H.topLeftCorner(nv, nv), HvL = H.topRightCorner(nv, m);
    const MatX schur = H.bottomRightCorner(m, m) - HvL.transpose() * Hvv.ldlt().solve(HvL);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        // The complement cancels H_LL (the tip body's mass, hundreds of kg) down to the tether's
        // share (a few kg): judge it against H_LL, where the KE's 1e-7 accuracy applies.
        const double scale = std::sqrt(H(nv + i, nv + i) * H(nv + j, nv + j));
        const double err = std::abs(ws.data().reel_matrix(i, j) - schur(i, j)) / scale;
        worst = std::max(worst, err);
        EXPECT_LT(err, 1e-7) << "reels (" << i << ", " << j << "): solve "
                             << ws.data().reel_matrix(i, j) << " vs " << schur(i, j) << " kg, "
                             << model.numLinks() << " links";
      }
  }
  std::printf(
      "largest |A_ij - (H_LL - H_Lv H_vv^-1 H_vL)_ij| / sqrt(H_ii H_jj) over 6 chains: "
      "%.2e\n",
      worst);
}

TEST(MassMatrix, MatchesKineticEnergyFreePlatform) {
  checkMassMatrix(false, 11);
}
TEST(MassMatrix, MatchesKineticEnergyPinnedPlatform) {
  checkMassMatrix(true, 12);
}

}  // namespace
}  // namespace tethys
