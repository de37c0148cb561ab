// A body's thrusters and attitude hold (docs/theory.md 5.8, T 80, T 81).
#include "mechanics/body_actuators.hpp"

#include <algorithm>
#include <cmath>

#include "tethys/orbit.hpp"

namespace tethys::detail {

HoldFrame holdFrame(AttitudeFrame frame, const OrbitState& orbit) {
  HoldFrame f;
  if (frame == AttitudeFrame::kOrbital) {
    f.axes = orbitalFrame(orbit.r, orbit.v);
    f.rate = orbit.r.cross(orbit.v) / orbit.r.squaredNorm();  // h / r^2 (T 67)
  }
  return f;
}

namespace {

// The rotation vector e of R (axis times angle, angle in [0, pi]).
Vec3 rotationVector(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

double pulseOnTime(const ThrusterSpec& th, double command) {
  const double on = th.pulse_period * std::clamp(command / th.max_thrust, 0.0, 1.0);
  return on >= th.min_on_time && on > 0.0 ? on : 0.0;  // (NaN: 0, the command is flagged)
}

BodyActuation bodyActuation(const RigidModel& rm, const double* thrust, const Vec3& attitude,
                            const Mat3& T, const Vec3& omega_B, const HoldFrame& frame) {
  BodyActuation out;
  // Thrusters (T 80): F_i d_i at p_i.
  for (size_t i = 0; i < rm.thrusters.size(); ++i) {
    const ThrusterSpec& th = rm.thrusters[i];
    const double cmd = thrust[i];
    if (!std::isfinite(cmd)) out.finite = false;
    const double F = std::clamp(cmd, 0.0, th.max_thrust);  // (NaN clamps to NaN: the run fails)
    out.thrust[i] = F;
    const Vec3 f_B = F * th.direction_B;
    out.force.noalias() += T * f_B;
    out.torque_B.noalias() += th.point_B.cross(f_B);
  }
  // The attitude hold (T 81): PD on the error of the body's axes from the target's.
  const AttitudeHoldSpec& hold = rm.attitude_hold;
  if (hold.enabled) {
    if (!attitude.allFinite()) out.finite = false;
    const Mat3 target = frame.axes * rotation321(attitude[0], attitude[1], attitude[2]);
    const Vec3 e = rotationVector(target.transpose() * T);  // body relative to target
    const double angle = e.norm();
    out.attitude_error = angle;
    const Vec3 e_db =
        angle > hold.deadband ? Vec3(e * (1.0 - hold.deadband / angle)) : Vec3::Zero();
    const Vec3 rate_error = omega_B - T.transpose() * frame.rate;
    Vec3 tau = -(hold.stiffness.cwiseProduct(e_db) + hold.damping.cwiseProduct(rate_error));
    for (int a = 0; a < 3; ++a)
      tau[a] = std::clamp(tau[a], -hold.max_torque[a], hold.max_torque[a]);
    out.hold_torque_B = tau;
    out.torque_B += tau;
  }
  return out;
}

}  // namespace tethys::detail
