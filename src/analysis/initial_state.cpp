// Initial state: attitudes and rates relative to the local orbital frame at t = 0, the first
// link placed so that the system's centre of mass (free) or the first link (pinned) is on the
// reference orbit, and optionally the longitudinal modes at static equilibrium.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/initial_state.hpp"
#include "chain/passes.hpp"
#include "compile/compile.hpp"
#include "mechanics/links.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/errors.hpp"
#include "tethys/invariants.hpp"
#include "tethys/limits.hpp"
#include "tethys/model.hpp"
#include "tethys/modes.hpp"
#include "tethys/orbit.hpp"

namespace tethys {

namespace {

// Angular velocity (body axes) of T_rel = Rz(a) Ry(b) Rx(c) for angle rates (ad, bd, cd).
Vec3 bodyRates321(double b, double c, double ad, double bd, double cd) {
  const Mat3 RxT = rotX(c).transpose(), RyT = rotY(b).transpose();
  return RxT * RyT * Vec3(0, 0, ad) + RxT * Vec3(0, bd, 0) + Vec3(cd, 0, 0);
}

// A tether's angles relative to P (= the local orbital frame at t = 0), its modal coordinates,
// and their rates; orbit_rate [rad/s] is the frame's rate about z.
void initialTether(const LinkModel& lm, double orbit_rate, double* y) {
  const ModalIntegrals& mi = lm.tether.modal();
  const LinkInitial& ic = lm.initial;
  const LinkLayout& L = lm.layout;
  double* angles = L.attitude.of(y);
  double* angle_rates = L.angular_rate.of(y);
  double* delta = L.modal.of(y);
  double* deltadot = L.modal_rate.of(y);
  if (lm.tether.controlledReel()) {  // a controlled reel starts at l(0) with its initial rate
    *L.reel_length.of(y) = lm.tether.length0;
    *L.reel_rate.of(y) = lm.tether.reel.initial_rate;
  }
  angles[0] = ic.pitch;
  angles[1] = ic.roll;
  angle_rates[0] = ic.pitch_rate + orbit_rate;
  angle_rates[1] = ic.roll_rate;
  auto put = [&](const std::vector<double>& v, const std::vector<double>& vd, int n,
                 int (ModalIntegrals::*index)(int) const) {
    for (int j = 0; j < n; ++j) {
      if (!v.empty()) delta[(mi.*index)(j)] = v[j];
      if (!vd.empty()) deltadot[(mi.*index)(j)] = vd[j];
    }
  };
  put(ic.longitudinal, ic.longitudinal_rate, mi.nx, &ModalIntegrals::modeX);
  put(ic.in_plane, ic.in_plane_rate, mi.ny, &ModalIntegrals::modeY);
  put(ic.out_of_plane, ic.out_of_plane_rate, mi.nz, &ModalIntegrals::modeZ);
  // Spin about the tether line is a whirl of the transverse modes (docs/theory.md 3.3).
  const double spin = ic.yaw_rate;
  for (int j = 0; j < std::min(mi.ny, mi.nz); ++j) {
    const double dy = delta[mi.modeY(j)], dz = delta[mi.modeZ(j)];
    deltadot[mi.modeY(j)] += -spin * dz;
    deltadot[mi.modeZ(j)] += spin * dy;
  }
}

// A bead tether (theory.md 15): straight and unstretched along the line of its pitch and roll
// (T 1, relative to P), turning as a rigid line with their rates (the pitch's about P's z with
// the orbital frame's): bead j at x_j = j l / N, s_j = x_j e, w_j = x_j edot.
void initialBeads(const LinkModel& lm, double orbit_rate, double* y) {
  const LinkInitial& ic = lm.initial;
  const LinkLayout& L = lm.layout;
  const double a = ic.pitch, b = ic.roll;
  const double ad = ic.pitch_rate + orbit_rate, bd = ic.roll_rate;
  const Vec3 e(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), -std::sin(b));
  const Vec3 edot(-std::sin(a) * std::cos(b) * ad - std::cos(a) * std::sin(b) * bd,
                  std::cos(a) * std::cos(b) * ad - std::sin(a) * std::sin(b) * bd,
                  -std::cos(b) * bd);
  const int n = lm.tether.beads;
  const double segment = lm.tether.length0 / n;
  for (int j = 0; j < n; ++j) {
    const double x = (j + 1) * segment;
    Vec3::Map(L.bead_offset.of(y) + 3 * j) = x * e;
    Vec3::Map(L.bead_velocity.of(y) + 3 * j) = x * edot;
  }
}

// A rigid body's attitude (3-2-1 angles relative to P) and body rates.
void initialRigid(const LinkModel& lm, double orbit_rate, double* y) {
  const LinkInitial& ic = lm.initial;
  const LinkLayout& L = lm.layout;
  Mat3 T = rotation321(ic.pitch, ic.roll, ic.yaw);
  if (ic.principal_axes) {
    // Body axes to L that put the principal axes about the centre of mass (ascending moments)
    // on L's x, y, z (theory.md 12.4): V's columns are those axes in body axes, so V^T, made
    // proper (det +1). I_cm = I_origin - m (|c|^2 1 - c c^T), c = S / m.
    const RigidModel& rb = lm.rigid;
    const Vec3 c = rb.first_moment_B / rb.mass;
    const Mat3 I_cm =
        rb.inertia_origin_B - rb.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(I_cm);
    Mat3 V = eig.eigenvectors();
    if (V.determinant() < 0.0) V.col(1) = -V.col(1);
    T = T * V.transpose();
  }
  const Quat q(T);
  double* q_wxyz = L.attitude.of(y);
  q_wxyz[0] = q.w();
  q_wxyz[1] = q.x();
  q_wxyz[2] = q.y();
  q_wxyz[3] = q.z();
  const Vec3 w = T.transpose() * Vec3(0, 0, orbit_rate) +
                 bodyRates321(ic.roll, ic.yaw, ic.pitch_rate, ic.roll_rate, ic.yaw_rate);
  Vec3::Map(L.angular_rate.of(y)) = w;
}

// The links that ask for it put at a relative equilibrium from their initial values (T 53-T 55);
// a search that does not converge refuses the scenario at the key that asked, with the residual.
void solveRelativeEquilibrium(const Model& model, VecX& y) {
  EquilibriumOptions options;
  bool any = false, all = true;
  for (const LinkModel& lm : model.links) {
    options.solve_links.push_back(lm.initial.equilibrium);
    any = any || lm.initial.equilibrium;
    all = all && lm.initial.equilibrium;
  }
  if (!any) return;
  Equilibrium e;
  try {
    e = findEquilibrium(model, 0.0, y, options);
  } catch (const AnalysisLimitError& limit) {  // (located: the key that asked for it)
    throw SpecError("initial", limit.what());
  }
  if (!e.converged) {
    std::string key = "initial";
    if (!all)
      for (const LinkModel& lm : model.links)
        if (lm.initial.equilibrium) {
          key = "links." + lm.name + ".initial";
          break;
        }
    char detail[160];
    std::snprintf(detail, sizeof detail, "residual %.3g n^2 at %s after %d iteration(s)",
                  e.residual, e.worst.c_str(), e.iterations);
    throw SpecError(key, std::string("no relative equilibrium from these initial values (") +
                             detail + "): " + e.message +
                             "; start nearer one, or list them with `tethys equilibria`");
  }
  y = e.y;
}

}  // namespace

void detail::placeFirstLink(const Model& model, VecX& y) {
  const LinkLayout& L = model.links[0].layout;
  if (!L.hasRootState()) return;
  // The first link's state is its deviation from the reference orbit (Encke): put the centre
  // of mass on the reference orbit.
  const OrbitState o = model.orbit.at(0.0);
  Workspace ws(model);
  detail::writeInitialReference(model, y.data());
  Vec3::Map(L.root_position.of(y.data())).setZero();
  Vec3::Map(L.root_velocity.of(y.data())).setZero();
  computePositions(model, ws, 0.0, y.data());
  computeVelocities(model, ws, y.data());
  const Invariants inv = computeInvariants(model, ws);
  Vec3::Map(L.root_position.of(y.data())) = -(inv.r_cm - o.r);
  Vec3::Map(L.root_velocity.of(y.data())) = -(inv.v_cm - o.v);
}

namespace {

std::string initialKey(const LinkModel& lm, const char* what) {
  return "links." + lm.name + ".initial" + (what[0] ? std::string(".") + what : "");
}

// The initial state within the model's validity (docs/theory.md 6, limits::kMaxInitialStrain):
// each tether's strain on the probe points as given, and the pull of its rotation relative to
// the orbital frame, omega^2 l (m_r + rho l / 2) / EA (T 69) with m_r the reduced mass of the chain
// on its two sides (the whole chain below it when the first link is pinned). SpecError otherwise.
void requireValidInitialState(const Model& model, const double* y) {
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    if (lm.kind != LinkKind::kTether || lm.tether.modal().nx == 0) continue;  // (beads: 0)
    const TetherModel& tm = lm.tether;
    const ModalIntegrals& mi = tm.modal();
    const double l = tetherLength(lm, 0.0, y).value;
    for (int i = 0; i < mi.numProbes(); ++i) {
      const double eps = detail::probeStrain(mi, lm.layout.modal.of(y), l, i);
      if (std::abs(eps) > limits::kMaxInitialStrain) {
        std::ostringstream msg;
        msg << "the initial strain of tether '" << lm.name << "' is " << eps
            << " at x/l = " << ModalIntegrals::probeXi(i)
            << "; eq. (18) is a law for small strains: at most 0.1 in size";
        throw SpecError(initialKey(lm, lm.initial.longitudinal.empty() ? "" : "longitudinal_m"),
                        msg.str());
      }
    }
    const double m_r = massesAround(model, k).reduced(model.pinned());
    const double omega_sq =
        lm.initial.pitch_rate * lm.initial.pitch_rate + lm.initial.roll_rate * lm.initial.roll_rate;
    const double spin_strain = omega_sq * l * (m_r + 0.5 * tm.density * l) / tm.ea;
    if (spin_strain > limits::kMaxInitialStrain) {
      std::ostringstream msg;
      msg << "tether '" << lm.name << "' turning at " << std::sqrt(omega_sq) * 180.0 / kPi
          << " deg/s would pull itself to a strain of about " << spin_strain
          << " (omega^2 l (m_r + rho l / 2) / EA); eq. (18) is a law for small strains: at most "
             "0.1";
      throw SpecError(
          initialKey(lm, std::abs(lm.initial.pitch_rate) >= std::abs(lm.initial.roll_rate)
                             ? "pitch_rate_deg_s"
                             : "roll_rate_deg_s"),
          msg.str());
    }
  }
}

}  // namespace

VecX initialState(const Model& model) {
  VecX y = VecX::Zero(model.stateSize());
  detail::writeInitialReference(model, y.data());
  const OrbitState o = model.orbit.at(0.0);
  const double orbit_rate = o.r.cross(o.v).norm() / o.r.squaredNorm();  // [rad/s] about z of P
  std::vector<int> eq_index;  // state indices of longitudinal modes to put at equilibrium
  for (const LinkModel& lm : model.links) {
    if (lm.controlledOffset()) {  // a controlled attachment starts at rest at its nominal offset
      Vec3 d, ddot, dddot;
      lm.attachment.evaluate(0.0, d, ddot, dddot);
      Vec3::Map(lm.layout.offset.of(y.data())) = d;
    }
    if (!lm.isTether()) {
      initialRigid(lm, orbit_rate, y.data());
      continue;
    }
    if (lm.isBeads()) {
      initialBeads(lm, orbit_rate, y.data());
      continue;
    }
    initialTether(lm, orbit_rate, y.data());
    const ModalIntegrals& mi = lm.tether.modal();
    if (lm.initial.longitudinal_equilibrium)
      for (int j = 0; j < mi.nx; ++j) eq_index.push_back(lm.layout.modal.start + mi.modeX(j));
  }
  detail::placeFirstLink(model, y);
  if (!eq_index.empty()) detail::solveLongitudinalEquilibrium(model, eq_index, y);
  solveRelativeEquilibrium(model, y);
  requireValidInitialState(model, y.data());
  if (std::any_of(model.links.begin(), model.links.end(), [](const LinkModel& lm) {
        return lm.tether.sampledLaw() || lm.tether.lagsCommand();
      })) {
    Workspace ws(model);  // (the sampled laws' first sample, at t = 0: T 78b; the lags, T 78c)
    detail::sampleReelLaws(model, ws, 0.0, y.data());
    detail::startActuatorLags(model, ws, 0.0, y.data());
  }
  return y;
}

}  // namespace tethys
