// Coordinates relative to the local orbital frame and their rates (docs/theory.md 12, T 49-T 51):
// the one place the linearization and the relative equilibria map z to the state and back.
#include "analysis/relative_motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "compile/state_names.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/limits.hpp"
#include "tethys/modes.hpp"
#include "tethys/orbit.hpp"

namespace tethys::detail {

namespace {

// [v]x
Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// A modal coordinate's name and kind.
RelativeCoordinate modalKind(const ModalIntegrals& mi, int i) {
  for (int j = 0; j < mi.nx; ++j)
    if (mi.modeX(j) == i) return RelativeCoordinate::kLongitudinal;
  return RelativeCoordinate::kTransverse;
}

}  // namespace

OrbitalFrame orbitalFrameAt(const OrbitState& o) {
  OrbitalFrame f;
  f.L = orbitalFrame(o.r, o.v);
  const Vec3 h = o.r.cross(o.v);
  const double r2 = o.r.squaredNorm();
  f.w = h / r2;
  f.w_dot = -2.0 * o.r.dot(o.v) / (r2 * r2) * h;
  return f;
}

void requireDenseSize(const RelativeLayout& rl, const char* what) {
  const int nz = 2 * rl.nq + rl.na;
  if (nz > limits::kMaxDenseDimension)
    throw AnalysisLimitError(std::string(what) + " of this system is a dense problem of size " +
                             std::to_string(nz) + " (2 nq + na); at most " +
                             std::to_string(limits::kMaxDenseDimension) +
                             " (docs/scenario.md, \"Limits\")");
}

RelativeLayout relativeLayout(const Model& model, const VecX& y, double n) {
  RelativeLayout r;
  std::vector<std::string> qn, an;
  std::vector<int> ql, al;
  std::vector<double> qs, as;
  std::vector<RelativeCoordinate> qk;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkLayout& L = lm.layout;
    if (lm.isBeads())  // (theory.md 15.6)
      throw AnalysisLimitError("tether '" + lm.name +
                               "' is a bead tether: its relative coordinates (T 49) are not "
                               "written, so it has no linearization, modes or equilibria yet");
    // (T 49 counts a tether's pitch from P's x, about P's z: its chart must be P)
    if (L.chart.size == 3 && !Vec3(L.chart.of(y.data())).isZero(0.0))
      throw std::invalid_argument("tether '" + lm.name +
                                  "' counts its angles from a chart other than P (a state after a "
                                  "change of chart, theory.md 3.6): the relative coordinates "
                                  "(T 49) need them from P");
    r.q_start.push_back(static_cast<int>(qn.size()));
    const auto add = [&](const std::string& what, double scale, RelativeCoordinate kind) {
      qn.push_back(lm.name + "." + what);
      ql.push_back(k);
      qs.push_back(scale);
      qk.push_back(kind);
    };
    using C = RelativeCoordinate;
    // (the root's position is the orbit's radius plus the deviation: a step of a metre keeps
    // the rounding of that sum, 1e-9 m, a 1e-9 part of it; T 52)
    if (L.hasRootState())
      for (const char* c : {"hill_x", "hill_y", "hill_z"})
        add(c, 0.03 * model.orbit.semiMajorAxis(),
            c[5] == 'y' ? C::kRootAlongTrack : C::kRootPosition);
    if (lm.isTether()) {
      add("pitch", 1.0, C::kAngle);
      add("roll", 1.0, C::kAngle);
      const ModalIntegrals& mi = lm.tether.modal();
      const double* delta = L.modal.of(y.data());
      for (int i = 0; i < mi.nf(); ++i)
        add(modalName(mi, i), std::max(std::abs(delta[i]), 1e-3 * lm.tether.length0),
            modalKind(mi, i));
    } else {
      for (const char* c : {"rot_x", "rot_y", "rot_z"}) add(c, 1.0, C::kAngle);
    }
    const auto act = [&](const StateSlice& s, const std::string& what, double scale) {
      for (int i = 0; i < s.size; ++i) {
        r.act_y.push_back(s.start + i);
        std::string name = lm.name + "." + what;
        if (s.size > 1) {
          name += '_';
          name += "xyz"[i];
        }
        an.push_back(name);
        al.push_back(k);
        as.push_back(scale);
      }
    };
    act(L.reel_length, "reel_length", lm.isTether() ? lm.tether.length0 : 1.0);
    act(L.reel_rate, "reel_rate", (lm.isTether() ? lm.tether.length0 : 1.0) * n);
    act(L.reel_integral, "reel_integral", (lm.isTether() ? lm.tether.length0 : 1.0) / n);
    act(L.reel_held, "reel_held_command", 1.0);
    act(L.reel_lagged, "reel_lagged_command", 1.0);
    act(L.pulse_end, "pulse_end", 1.0);
    act(L.offset, "offset", 1.0);
    act(L.offset_rate, "offset_rate", n);
  }
  r.nq = static_cast<int>(qn.size());
  r.kind = qk;
  r.na = static_cast<int>(an.size());
  for (int i = 0; i < r.nq; ++i) {
    r.names.push_back(qn[i]);
    r.link.push_back(ql[i]);
    r.scale.push_back(qs[i]);
  }
  for (int i = 0; i < r.nq; ++i) {
    r.names.push_back(qn[i] + "_rate");
    r.link.push_back(ql[i]);
    r.scale.push_back(qs[i] * n);
  }
  for (int i = 0; i < r.na; ++i) {
    r.names.push_back(an[i]);
    r.link.push_back(al[i]);
    r.scale.push_back(as[i]);
  }
  return r;
}

// The state y at relative coordinates z about the point y0 (T 50).
VecX stateAt(const Model& model, const RelativeLayout& rl, const OrbitalFrame& F, const VecX& y0,
             const VecX& z) {
  VecX y = y0;
  const int nq = rl.nq;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkLayout& L = lm.layout;
    int q = rl.q_start[k];
    if (L.hasRootState()) {  // rho = L^T D, rhodot = L^T Ddot - w_L x rho (Hill's frame)
      const Vec3 wL = F.L.transpose() * F.w;
      const Vec3 D0(L.root_position.of(y0.data())), V0(L.root_velocity.of(y0.data()));
      const Vec3 rho = F.L.transpose() * D0 + z.segment<3>(q);
      const Vec3 rho_dot =
          F.L.transpose() * V0 - wL.cross(F.L.transpose() * D0) + z.segment<3>(nq + q);
      Eigen::Map<Vec3>(L.root_position.of(y.data())) = F.L * rho;
      Eigen::Map<Vec3>(L.root_velocity.of(y.data())) = F.L * (rho_dot + wL.cross(rho));
      q += 3;
    }
    if (lm.isTether()) {  // pitch, roll and modes about the point's; the rates likewise
      for (int i = 0; i < L.attitude.size; ++i) {
        y[L.attitude.start + i] += z[q + i];
        y[L.angular_rate.start + i] += z[nq + q + i];
      }
      q += L.attitude.size;
      for (int i = 0; i < L.modal.size; ++i) {
        y[L.modal.start + i] += z[q + i];
        y[L.modal_rate.start + i] += z[nq + q + i];
      }
      continue;
    }
    // A body: T = T0 exp([theta]), omega_rel = omega - T^T w_L moved by the rate coordinates.
    const double* q0 = L.attitude.of(y0.data());
    const Quat Q0(q0[0], q0[1], q0[2], q0[3]);
    const Vec3 theta = z.segment<3>(q);
    const double angle = theta.norm();
    const Quat dQ = angle > 0.0 ? Quat(Eigen::AngleAxisd(angle, theta / angle)) : Quat::Identity();
    const Quat Q = (Q0.normalized() * dQ).normalized();
    double* qy = L.attitude.of(y.data());
    qy[0] = Q.w(), qy[1] = Q.x(), qy[2] = Q.y(), qy[3] = Q.z();
    const Mat3 T0 = Q0.normalized().toRotationMatrix(), T = Q.toRotationMatrix();
    const Vec3 omega0(L.angular_rate.of(y0.data()));
    const Vec3 omega_rel = omega0 - T0.transpose() * F.w + z.segment<3>(nq + q);
    Eigen::Map<Vec3>(L.angular_rate.of(y.data())) = omega_rel + T.transpose() * F.w;
  }
  for (int i = 0; i < rl.na; ++i) y[rl.act_y[i]] += z[2 * nq + i];
  return y;
}

// zdot at z (T 50): the derivative at y = stateAt(z) in the relative coordinates.
VecX relativeRate(const Model& model, Workspace& ws, const RelativeLayout& rl,
                  const OrbitalFrame& F, double t, const VecX& y0, const VecX& z) {
  const VecX y = stateAt(model, rl, F, y0, z);
  VecX f(y.size());
  if (!evaluateDerivative(model, ws, t, y.data(), f.data()))
    throw std::invalid_argument("the state derivative is not finite at this state");
  const int nq = rl.nq;
  VecX zdot = VecX::Zero(z.size());
  const Mat3 Lt = F.L.transpose();
  const Vec3 wL = Lt * F.w, wL_dot = Lt * F.w_dot;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkLayout& L = lm.layout;
    int q = rl.q_start[k];
    if (L.hasRootState()) {
      const Vec3 D(L.root_position.of(y.data())), V(L.root_velocity.of(y.data()));
      const Vec3 A(L.root_velocity.of(f.data()));
      const Vec3 rho = Lt * D, LtV = Lt * V, rho_dot = LtV - wL.cross(rho);
      zdot.segment<3>(q) = rho_dot;
      zdot.segment<3>(nq + q) = Lt * A - wL.cross(LtV) - wL_dot.cross(rho) - wL.cross(rho_dot);
      q += 3;
    }
    if (lm.isTether()) {  // the pitch counts from L, which turns about P's z at w_z (T 49)
      const double* rate = L.angular_rate.of(y.data());
      const double* accel = L.angular_rate.of(f.data());
      zdot[q] = rate[0] - F.w.z();
      zdot[q + 1] = rate[1];
      zdot[nq + q] = accel[0] - F.w_dot.z();
      zdot[nq + q + 1] = accel[1];
      q += 2;
      for (int i = 0; i < L.modal.size; ++i) {
        zdot[q + i] = y[L.modal_rate.start + i];
        zdot[nq + q + i] = f[L.modal_rate.start + i];
      }
      continue;
    }
    const double* qy = L.attitude.of(y.data());
    const Mat3 T = Quat(qy[0], qy[1], qy[2], qy[3]).normalized().toRotationMatrix();
    const Vec3 omega(L.angular_rate.of(y.data())), omega_dot(L.angular_rate.of(f.data()));
    const Vec3 w_B = T.transpose() * F.w;
    const Vec3 omega_rel = omega - w_B;
    const Mat3 S = skew(z.segment<3>(q));  // J_r^-1(theta) to second order (T 50)
    zdot.segment<3>(q) = (Mat3::Identity() + 0.5 * S + S * S / 12.0) * omega_rel;
    zdot.segment<3>(nq + q) = omega_dot + omega.cross(w_B) - T.transpose() * F.w_dot;
  }
  for (int i = 0; i < rl.na; ++i) zdot[2 * nq + i] = f[rl.act_y[i]];
  return zdot;
}

VecX atRestInOrbitalFrame(const Model& model, const OrbitalFrame& F, const VecX& y,
                          const std::vector<bool>& links) {
  VecX out = y;
  for (int k = 0; k < model.numLinks(); ++k) {
    if (!links.empty() && !links[k]) continue;
    const LinkModel& lm = model.links[k];
    const LinkLayout& L = lm.layout;
    if (L.hasRootState())  // rhodot = 0: Ddot = L (w_L x L^T D) = w x D
      Eigen::Map<Vec3>(L.root_velocity.of(out.data())) =
          F.w.cross(Vec3(L.root_position.of(y.data())));
    if (lm.isTether()) {
      double* rate = L.angular_rate.of(out.data());
      rate[0] = F.w.z();  // (the pitch counts from P's x, L turns about P's z)
      rate[1] = 0.0;
      for (int i = 0; i < L.modal_rate.size; ++i) out[L.modal_rate.start + i] = 0.0;
      continue;
    }
    const double* q = L.attitude.of(y.data());
    const Mat3 T = Quat(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    Eigen::Map<Vec3>(L.angular_rate.of(out.data())) = T.transpose() * F.w;
  }
  return out;
}

VecX configurationOffset(const Model& model, const RelativeLayout& rl, const OrbitalFrame& F,
                         const VecX& y_from, const VecX& y_to) {
  VecX dz = VecX::Zero(rl.nq);
  const auto wrap = [](double a) { return std::remainder(a, 2.0 * kPi); };
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkLayout& L = lm.layout;
    int q = rl.q_start[k];
    if (L.hasRootState()) {
      dz.segment<3>(q) = F.L.transpose() * (Vec3(L.root_position.of(y_to.data())) -
                                            Vec3(L.root_position.of(y_from.data())));
      q += 3;
    }
    if (lm.isTether()) {
      for (int i = 0; i < L.attitude.size; ++i)
        dz[q + i] = wrap(y_to[L.attitude.start + i] - y_from[L.attitude.start + i]);
      q += L.attitude.size;
      for (int i = 0; i < L.modal.size; ++i)
        dz[q + i] = y_to[L.modal.start + i] - y_from[L.modal.start + i];
      continue;
    }
    const double *a = L.attitude.of(y_from.data()), *b = L.attitude.of(y_to.data());
    const Quat Qa = Quat(a[0], a[1], a[2], a[3]).normalized();
    const Quat Qb = Quat(b[0], b[1], b[2], b[3]).normalized();
    const Eigen::AngleAxisd rot(Qa.conjugate() * Qb);  // angle in [0, pi]
    dz.segment<3>(q) = rot.angle() * rot.axis();
  }
  return dz;
}

}  // namespace tethys::detail
