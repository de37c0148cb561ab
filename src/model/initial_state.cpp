// Initial state: attitudes and rates relative to the local orbital frame at t = 0, the first
// link placed so that the system's centre of mass (free) or the first link (pinned) is on the
// reference orbit, and optionally the longitudinal modes at static equilibrium.
#include <Eigen/LU>
#include <cmath>

#include "tethys/dynamics.hpp"
#include "tethys/errors.hpp"
#include "tethys/invariants.hpp"
#include "tethys/model.hpp"
#include "tethys/orbit.hpp"

namespace tethys {

namespace {

// Angular velocity (body axes) of T_rel = Rz(a) Ry(b) Rx(c) for angle rates (ad, bd, cd).
Vec3 bodyRates321(double b, double c, double ad, double bd, double cd) {
  const Mat3 RxT = rotX(c).transpose(), RyT = rotY(b).transpose();
  return RxT * RyT * Vec3(0, 0, ad) + RxT * Vec3(0, bd, 0) + Vec3(cd, 0, 0);
}

void placeFirstLink(const Model& model, VecX& y) {
  const LinkLayout& L = model.links[0].layout;
  if (!L.hasRootState()) return;
  // The first link's state is its deviation from the reference orbit (Encke): put the centre
  // of mass on the reference orbit.
  const OrbitState o = model.orbit.at(0.0);
  Workspace ws(model);
  Vec3::Map(L.root_position.of(y.data())).setZero();
  Vec3::Map(L.root_velocity.of(y.data())).setZero();
  computePositions(model, ws, 0.0, y.data());
  computeVelocities(model, ws, y.data());
  const Invariants inv = computeInvariants(model, ws);
  Vec3::Map(L.root_position.of(y.data())) = -(inv.r_cm - o.r);
  Vec3::Map(L.root_velocity.of(y.data())) = -(inv.v_cm - o.v);
}

// One inverse-dynamics sweep with every free acceleration zero except link 0's translation,
// which is a0: link accelerations from the joint biases, then the joint forces backward. The
// residuals M vdot - h (+ B^T lambda of the link below) go to `holding` (state order), and
// link 0's translational residual is returned.
Vec3 holdingSweep(const Model& model, Workspace& ws, const Vec3& a0, VecX& holding) {
  const int n = model.numLinks();
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.links[k];
    c.vdot.setZero();
    if (k == 0) {
      c.vdot.head<3>() = a0;
    } else {
      const LinkCache& p = ws.links[k - 1];
      c.vdot.head<3>() = c.gamma;
      c.vdot.head<3>().noalias() += p.B * p.vdot;
    }
  }
  Vec3 link0_force = Vec3::Zero();
  for (int k = n - 1; k >= 0; --k) {
    LinkCache& c = ws.links[k];
    VecX res = c.M * c.vdot - c.h;
    if (k + 1 < n) res += c.B.transpose() * ws.links[k + 1].lambda;
    const LinkLayout& L = model.links[k].layout;
    const bool joint = !L.hasRootState();  // a free first link has no joint at its root
    c.lambda = joint ? Vec3(res.head<3>()) : Vec3::Zero();
    res.head<3>() -= c.lambda;
    if (k == 0) link0_force = res.head<3>();
    const int first = L.firstStateVelocity();
    for (int i = first; i < L.nv; ++i)
      holding[L.velocities.start - model.npos + i - first] = res[i];
  }
  return link0_force;
}

}  // namespace

void holdingForces(const Model& model, Workspace& ws, double t, const double* y, VecX& holding) {
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  computeLinkTerms(model, ws);
  // A pinned first link follows the reference orbit (its joint supplies the holding force).
  const Vec3 a_ref = ws.orbit_state.a;
  const Vec3 f0 = holdingSweep(model, ws, a_ref, holding);
  if (!model.links[0].layout.hasRootState()) return;
  // A free system is held relative to its centre of mass: the whole chain translates with the
  // acceleration a0 at which no force is needed on link 0's position. Shifting every link's
  // translational acceleration by da changes that force by (total mass) da, exactly (the
  // joints pass the translational rows of every link to link 0), so one correction is exact.
  double total_mass = 0.0;
  for (const LinkCache& c : ws.links) total_mass += c.m;
  holdingSweep(model, ws, a_ref - f0 / total_mass, holding);
}

namespace {

// Partial static equilibrium (docs/theory.md section 6): the longitudinal coordinates at
// eq_index at which their equations balance while every other coordinate is held in its present
// motion (all free accelerations zero; a free chain held relative to its centre of mass). Newton
// on the holding forces of those rows, Jacobian by forward differences.
void solveLongitudinalEquilibrium(const Model& model, const std::vector<int>& eq_index, VecX& y) {
  // A tension-only tether has no stiffness at zero strain, where Newton starts; its equilibrium
  // (taut) is that of the same tether without the slack model.
  Model taut = model;
  for (LinkModel& lm : taut.links) lm.tether.tension_only = false;
  const int ne = static_cast<int>(eq_index.size());
  // A modal coordinate's rate sits at the same place in the link's modal_rate slice.
  std::vector<int> vel_index(ne);
  for (int i = 0; i < ne; ++i)
    for (const LinkModel& lm : taut.links) {
      const LinkLayout& L = lm.layout;
      if (eq_index[i] >= L.modal.start && eq_index[i] < L.modal.end())
        vel_index[i] = L.modal_rate.start + (eq_index[i] - L.modal.start) - taut.npos;
    }
  Workspace ws(taut);
  VecX holding(taut.nvel);
  auto residual = [&](const VecX& state, VecX& r) {
    holdingForces(taut, ws, 0.0, state.data(), holding);
    for (int i = 0; i < ne; ++i) r[i] = holding[vel_index[i]];
  };
  VecX r(ne), r2(ne);
  MatX Jac(ne, ne);
  double r0 = 0.0;
  for (int iter = 0; iter < 30; ++iter) {
    residual(y, r);
    for (int j = 0; j < ne; ++j) {
      const double h = 1e-6 * std::max(1e-3, std::abs(y[eq_index[j]]));
      VecX yp = y;
      yp[eq_index[j]] += h;
      placeFirstLink(taut, yp);
      residual(yp, r2);
      Jac.col(j) = (r2 - r) / h;
    }
    const VecX step = Jac.fullPivLu().solve(-r);
    for (int j = 0; j < ne; ++j) y[eq_index[j]] += step[j];
    placeFirstLink(taut, y);
    double scale = 0.0;
    for (int j = 0; j < ne; ++j) scale = std::max(scale, std::abs(y[eq_index[j]]));
    // Converged when the step is negligible or the residual has reached rounding (with many,
    // nearly collinear longitudinal shapes the step then wanders at 1e-15 m).
    if (iter == 0) r0 = r.cwiseAbs().maxCoeff();
    if (step.allFinite() && (step.cwiseAbs().maxCoeff() <= 1e-11 * std::max(scale, 1e-9) ||
                             r.cwiseAbs().maxCoeff() <= 1e-13 * r0))
      return;
  }
  // Named at the first tether that asked for it (the Newton iteration solves them together).
  for (const LinkModel& lm : model.links)
    if (lm.isTether() && lm.initial.longitudinal_equilibrium)
      throw SpecError("links." + lm.name + ".initial.longitudinal_m",
                      "static equilibrium stretch did not converge (residual " +
                          std::to_string(r.cwiseAbs().maxCoeff()) + " N after 30 Newton steps)");
  throw SpecError("initial.longitudinal_m", "static equilibrium stretch did not converge");
}

}  // namespace

VecX initialState(const Model& model) {
  VecX y = VecX::Zero(model.stateSize());
  const OrbitState o = model.orbit.at(0.0);
  const double orbit_rate = o.r.cross(o.v).norm() / o.r.squaredNorm();  // [rad/s] about z of P
  std::vector<int> eq_index;  // state indices of longitudinal modes to put at equilibrium
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkInitial& ic = lm.initial;
    const LinkLayout& L = lm.layout;
    if (lm.isTether()) {
      const ModalIntegrals& mi = lm.tether.modal();
      double* angles = L.attitude.of(y.data());
      double* angle_rates = L.angular_rate.of(y.data());
      double* delta = L.modal.of(y.data());
      double* deltadot = L.modal_rate.of(y.data());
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
      if (ic.longitudinal_equilibrium)
        for (int j = 0; j < mi.nx; ++j) eq_index.push_back(L.modal.start + mi.modeX(j));
    } else {
      const Mat3 T = rotation321(ic.pitch, ic.roll, ic.yaw);
      const Quat q(T);
      double* q_wxyz = L.attitude.of(y.data());
      q_wxyz[0] = q.w();
      q_wxyz[1] = q.x();
      q_wxyz[2] = q.y();
      q_wxyz[3] = q.z();
      const Vec3 w = T.transpose() * Vec3(0, 0, orbit_rate) +
                     bodyRates321(ic.roll, ic.yaw, ic.pitch_rate, ic.roll_rate, ic.yaw_rate);
      Vec3::Map(L.angular_rate.of(y.data())) = w;
    }
  }
  placeFirstLink(model, y);
  if (!eq_index.empty()) solveLongitudinalEquilibrium(model, eq_index, y);
  return y;
}

}  // namespace tethys
