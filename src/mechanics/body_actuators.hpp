// A body's own actuators (private to the library; docs/theory.md 5.8): its thrusters and its
// attitude hold, as a force and a torque on the body for the link's terms (T 80, T 81).
#pragma once

#include <array>

#include "tethys/limits.hpp"
#include "tethys/model.hpp"

namespace tethys::detail {

/// What a body's actuators apply at one instant.
struct BodyActuation {
  Vec3 force = Vec3::Zero();          // [N] resultant of the thrusts, P axes
  Vec3 torque_B = Vec3::Zero();       // [N m] about the body's origin: the thrusts' and the hold's
  Vec3 hold_torque_B = Vec3::Zero();  // [N m] the attitude hold's alone, body axes
  double attitude_error = 0.0;        // [rad] the hold's error angle |e|
  std::array<double, limits::kMaxThrusters> thrust{};  // [N] each thruster's, as applied
  bool finite = true;                                  // every command was finite
};

/// The frame an attitude hold reads its target in: its axes (columns, P) and rate (P axes).
struct HoldFrame {
  Mat3 axes = Mat3::Identity();
  Vec3 rate = Vec3::Zero();  // [rad/s]
};
HoldFrame holdFrame(AttitudeFrame frame, const OrbitState& reference_orbit);

/// The actuation of a body with attitude T (body to P) and angular velocity omega_B under the
/// thrusters' commands thrust [N] (one per thruster, clipped to [0, F_max], T 80) and the hold's
/// target attitude (pitch, roll, yaw [rad] in `frame`: its torque, T 81).
BodyActuation bodyActuation(const RigidModel& rm, const double* thrust, const Vec3& attitude,
                            const Mat3& T, const Vec3& omega_B, const HoldFrame& frame);

/// An on/off thruster's pulse (T 80a): the on-time [s] of the pulse that a command F [N] at a
/// sample asks for, T_c min(F / F_max, 1), or 0 if that is under the minimum on-time; and the
/// thrust [N] at t of a pulse that ends at pulse_end [s] (F_max before it; at it, the side's).
double pulseOnTime(const ThrusterSpec& th, double command);
inline double pulseThrust(const ThrusterSpec& th, double pulse_end, double t, ProfileSide side) {
  return t < pulse_end || (t == pulse_end && side == ProfileSide::kBefore) ? th.max_thrust : 0.0;
}

/// Its power on a body whose origin moves at Ddot (P) [W]: F . Ddot + tau_B . omega_B.
inline double bodyActuationPower(const BodyActuation& a, const Vec3& Ddot, const Vec3& omega_B) {
  return a.force.dot(Ddot) + a.torque_B.dot(omega_B);
}

}  // namespace tethys::detail
