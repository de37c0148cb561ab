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
  if (model.pinned()) return;
  // The first link's state is its deviation from the reference orbit (Encke): put the centre
  // of mass on the reference orbit.
  const OrbitState o = model.orbit.at(0.0);
  Workspace ws(model);
  for (int i = 0; i < 3; ++i) {
    y[i] = 0.0;
    y[model.npos + i] = 0.0;
  }
  computePositions(model, ws, 0.0, y.data());
  computeVelocities(model, ws, y.data());
  const Invariants inv = computeInvariants(model, ws);
  for (int i = 0; i < 3; ++i) {
    y[i] = -(inv.r_cm[i] - o.r[i]);
    y[model.npos + i] = -(inv.v_cm[i] - o.v[i]);
  }
}

}  // namespace

void holdingForces(const Model& model, Workspace& ws, double t, const double* y, VecX& holding) {
  computePositions(model, ws, t, y);
  computeVelocities(model, ws, y);
  computeLinkTerms(model, ws);
  const int n = model.numLinks();
  // Link accelerations with every free acceleration zero: only the joint biases remain.
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.links[k];
    c.vdot.setZero();
    if (k == 0) {
      c.vdot.head<3>() = ws.orbit_state.a;  // pinned orbit, or a free link held on the reference
    } else {
      const LinkCache& p = ws.links[k - 1];
      c.vdot.head<3>() = c.gamma;
      c.vdot.head<3>().noalias() += p.B * p.vdot;
    }
  }
  // Backward sweep: joint forces from the D rows, holding forces in the other rows.
  for (int k = n - 1; k >= 0; --k) {
    LinkCache& c = ws.links[k];
    VecX res = c.M * c.vdot - c.h;
    if (k + 1 < n) res += c.B.transpose() * ws.links[k + 1].lambda;
    const bool joint = k > 0 || model.pinned();
    c.lambda = joint ? Vec3(res.head<3>()) : Vec3::Zero();
    res.head<3>() -= c.lambda;
    const LinkModel& lm = model.links[k];
    const int skip = (k == 0 && !model.pinned()) ? 0 : 3;
    for (int i = skip; i < lm.nv; ++i) holding[lm.vel_offset + i - skip] = res[i];
  }
}

VecX initialState(const Model& model) {
  VecX y = VecX::Zero(model.stateSize());
  const OrbitState o = model.orbit.at(0.0);
  const double orbit_rate = o.r.cross(o.v).norm() / o.r.squaredNorm();  // [rad/s] about z of P
  std::vector<int> eq_index;  // state indices of longitudinal modes to put at equilibrium
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkInitial& ic = lm.initial;
    double* pos = y.data() + lm.pos_offset;
    double* vel = y.data() + model.npos + lm.vel_offset;
    if (k == 0 && !model.pinned()) {
      pos += 3;
      vel += 3;
    }
    if (lm.isTether()) {
      const ModalIntegrals& mi = lm.tether.modal();
      pos[0] = ic.pitch;
      pos[1] = ic.roll;
      vel[0] = ic.pitch_rate + orbit_rate;
      vel[1] = ic.roll_rate;
      auto put = [&](const std::vector<double>& v, const std::vector<double>& vd, int offset,
                     int n) {
        for (int j = 0; j < n; ++j) {
          if (!v.empty()) pos[2 + offset + j] = v[j];
          if (!vd.empty()) vel[2 + offset + j] = vd[j];
        }
      };
      put(ic.longitudinal, ic.longitudinal_rate, 0, mi.nx);
      put(ic.in_plane, ic.in_plane_rate, mi.nx, mi.ny);
      put(ic.out_of_plane, ic.out_of_plane_rate, mi.nx + mi.ny, mi.nz);
      // Spin about the tether line is a whirl of the transverse modes (DESIGN.md point 3).
      const double spin = ic.yaw_rate;
      for (int j = 0; j < std::min(mi.ny, mi.nz); ++j) {
        const double dy = pos[2 + mi.nx + j], dz = pos[2 + mi.nx + mi.ny + j];
        vel[2 + mi.nx + j] += -spin * dz;
        vel[2 + mi.nx + mi.ny + j] += spin * dy;
      }
      if (ic.longitudinal_equilibrium)
        for (int j = 0; j < mi.nx; ++j)
          eq_index.push_back(static_cast<int>(pos - y.data()) + 2 + j);
    } else {
      const Mat3 T = rotation321(ic.pitch, ic.roll, ic.yaw);
      const Quat q(T);
      pos[0] = q.w();
      pos[1] = q.x();
      pos[2] = q.y();
      pos[3] = q.z();
      const Vec3 w = T.transpose() * Vec3(0, 0, orbit_rate) +
                     bodyRates321(ic.roll, ic.yaw, ic.pitch_rate, ic.roll_rate, ic.yaw_rate);
      for (int i = 0; i < 3; ++i) vel[i] = w[i];
    }
  }
  placeFirstLink(model, y);
  if (!eq_index.empty()) {
    // Partial static equilibrium: the stretch at which the longitudinal equations balance while
    // every other coordinate is held in its present motion (all free accelerations zero). The
    // holding forces come from an O(N) inverse-dynamics sweep; Newton on the longitudinal rows.
    const int ne = static_cast<int>(eq_index.size());
    std::vector<int> vel_index(ne);
    for (int i = 0; i < ne; ++i)
      for (const LinkModel& lm : model.links)
        if (eq_index[i] >= lm.pos_offset && eq_index[i] < lm.pos_offset + lm.npos)
          vel_index[i] = lm.vel_offset + (eq_index[i] - lm.pos_offset);
    Workspace ws(model);
    VecX holding(model.nvel);
    auto residual = [&](const VecX& state, VecX& r) {
      holdingForces(model, ws, 0.0, state.data(), holding);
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
        placeFirstLink(model, yp);
        residual(yp, r2);
        Jac.col(j) = (r2 - r) / h;
      }
      const VecX step = Jac.fullPivLu().solve(-r);
      for (int j = 0; j < ne; ++j) y[eq_index[j]] += step[j];
      placeFirstLink(model, y);
      double scale = 0.0;
      for (int j = 0; j < ne; ++j) scale = std::max(scale, std::abs(y[eq_index[j]]));
      // Converged when the step is negligible or the residual has reached rounding (with many,
      // nearly collinear longitudinal shapes the step then wanders at 1e-15 m).
      if (iter == 0) r0 = r.cwiseAbs().maxCoeff();
      if (step.cwiseAbs().maxCoeff() <= 1e-11 * std::max(scale, 1e-9) ||
          r.cwiseAbs().maxCoeff() <= 1e-13 * r0)
        break;
      if (iter == 29)
        throw SpecError("initial.longitudinal_m", "static equilibrium stretch did not converge");
    }
  }
  return y;
}

}  // namespace tethys
