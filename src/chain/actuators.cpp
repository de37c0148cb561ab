// Controlled actuators (docs/theory.md 5.1-5.4): the built-in laws and the user's control law
// give each reel and each controlled attachment its command; a rate reel's servo turns it into
// lddot (T 22); a tension reel's lddot comes from its l equation (T 15) with the brake force and
// the spool (T 23), solved by superposition over the chain (the accelerations are affine in the
// reels' lddot); an attachment's servo turns its position command into dddot (T 29).
#include <algorithm>
#include <cmath>

#include "chain/length_equation.hpp"
#include "chain/passes.hpp"
#include "mechanics/links.hpp"

namespace tethys {

namespace {

// The angles of a unit direction e_P and their rates from its rate of change edot_P (inertial,
// P axes), relative to the local orbital frame of the reference orbit.
Libration directionAngles(const Vec3& e_P, const Vec3& edot_P, const OrbitState& orbit) {
  const Mat3 L = orbitalFrame(orbit.r, orbit.v);
  const double nu_dot = orbit.r.cross(orbit.v).norm() / orbit.r.squaredNorm();  // L's rate
  // e and its rate relative to L (which turns at nu_dot about z), in L axes.
  const Vec3 e = L.transpose() * e_P;
  const Vec3 edot = L.transpose() * (edot_P - nu_dot * L.col(2).cross(e_P));
  // e = (cos(pitch) cos(roll), sin(pitch) cos(roll), -sin(roll)) (the 3-2-1 angles, T 1).
  Libration out;
  const double rho2 = e.x() * e.x() + e.y() * e.y();
  out.pitch = std::atan2(e.y(), e.x());
  out.pitch_rate = (e.x() * edot.y() - e.y() * edot.x()) / rho2;
  out.roll = std::asin(std::clamp(-e.z(), -1.0, 1.0));
  out.roll_rate = -edot.z() / std::sqrt(rho2);
  return out;
}

// The pitch from the nearest local vertical, remainder(pitch, pi), and which vertical it is: +1
// for a line whose tip lies above its root, -1 below (T 24a: the laws' planar dynamics, T 27 and
// T 31, are pi-periodic in the pitch but the along-track offset's lever on it changes sign).
struct VerticalPitch {
  double deviation = 0.0;  // [rad]
  double side = 1.0;       // [-]
};
VerticalPitch fromVertical(const Libration& lib) {
  return {std::remainder(lib.pitch, kPi), std::cos(lib.pitch) >= 0.0 ? 1.0 : -1.0};
}

}  // namespace

Libration libration(const LinkView& link, const OrbitState& orbit) {
  const Vec3 e_P = link.attitude.col(0);
  const Vec3 omega_P = link.attitude * link.angular_velocity_B;
  return directionAngles(e_P, omega_P.cross(e_P), orbit);
}

Libration libration(const Vec3& from, const Vec3& from_velocity, const Vec3& to,
                    const Vec3& to_velocity, const OrbitState& orbit) {
  const Vec3 r = to - from, v = to_velocity - from_velocity;
  const double len = r.norm();
  const Vec3 e = r / len;
  return directionAngles(e, (v - e * e.dot(v)) / len, orbit);
}

namespace detail {

double librationAmplitude(const Libration& lib, double n) {
  const double sp = std::sin(lib.pitch), sr = std::sin(lib.roll);
  const double in_plane = sp * sp + lib.pitch_rate * lib.pitch_rate / (3.0 * n * n);
  const double out_of_plane = sr * sr + lib.roll_rate * lib.roll_rate / (4.0 * n * n);
  return std::asin(std::sqrt(std::min(1.0, std::max(in_plane, out_of_plane))));
}

namespace {

// The tracking law's command for the reel of tether k (T 78): a rate through the servo, or a
// tension (a capstan: the wraps that give it, within its post).
void trackingCommand(const Model& model, const Workspace& ws, int k, ActuatorCommand& command) {
  const TetherModel& tm = model.links[k].tether;
  const TrackingLaw& law = tm.reel.law.tracking;
  const TetherCache& tc = ws.data().links[k].tether;
  const double n = model.orbit.meanMotion();
  const ProfileSample ref = law.reference(ws.data().t, ws.data().side);
  const double error = tc.l - ref.value, rate_error = tc.ldot - ref.rate;
  const double integral = law.integral_gain * n * tc.reel_integral;  // [m] k_i n chi (T 78a)
  if (tm.rateControlled()) {
    command.reel_rate = ref.rate + tm.reel.servo_time_constant * ref.accel -
                        n * (law.length_gain * error + integral);
    return;
  }
  // The brake force that gives the tip and the deployed line (a rigid line: its tidal and
  // libration terms at half its mass, its inertia at all of it) the acceleration the loop asks
  // for, less the flux rho ldot^2 / 2 by which the exit tension exceeds the brake force (T 15),
  // with the libration measured: the same form above and below the deployer (cos^2 of the
  // angles).
  const Libration lib = libration(ws.link(k), ws.data().orbit_state);
  const double cp = std::cos(lib.pitch), cr = std::cos(lib.roll), w = lib.pitch_rate + n;
  const double g =
      w * w * cr * cr + lib.roll_rate * lib.roll_rate - n * n + 3.0 * n * n * cp * cp * cr * cr;
  const double line = tm.density * tc.l;  // [kg]
  const double wanted =
      ref.accel - n * n * (law.length_gain * error + law.rate_gain * rate_error / n + integral);
  const double force = (tm.law_mass + 0.5 * line) * tc.l * g - (tm.law_mass + line) * wanted -
                       0.5 * tm.density * tc.ldot * tc.ldot;
  command.reel_force = force;
  if (tm.reel.brake == ReelBrake::kCapstan)  // (the wraps that give it, T 77)
    command.reel_wraps = capstanWraps(tm.reel, tm.density, tc.l, tc.ldot, force);
}

// chi' of a tracking law's integral (T 78a): the error, but 0 while the reel holds its length
// or its command is clipped at a limit (conditional integration: no wind-up).
double integralRate(const Model& model, const Workspace& ws, int k) {
  const TetherModel& tm = model.links[k].tether;
  const LinkCache& c = ws.data().links[k];
  const ActuatorLimits& lim = c.limits;
  const bool capstan_at_end =  // (its wraps within [0, max_wraps], T 77)
      tm.reel.brake == ReelBrake::kCapstan &&
      (c.tether.reel_wraps <= 0.0 || c.tether.reel_wraps >= tm.reel.capstan.max_wraps);
  if (tm.holdsLength() || lim.reel_rate != 0 || lim.reel_accel != 0 || lim.reel_force != 0 ||
      capstan_at_end)
    return 0.0;
  return c.tether.l - tm.reel.law.tracking.reference(ws.data().t, ws.data().side).value;
}

// The built-in law's command for the reel of tether k (T 24, T 25, T 78), or the default
// command.
void builtInCommand(const Model& model, const Workspace& ws, int k, ActuatorCommand& command) {
  const TetherModel& tm = model.links[k].tether;
  const ReelLawSpec& law = tm.reel.law;
  const TetherCache& tc = ws.data().links[k].tether;
  const double n = model.orbit.meanMotion();
  const double l = tc.l, ldot = tc.ldot;
  if (tm.reel.brake == ReelBrake::kCapstan)  // its schedule's wraps (T 77)
    command.reel_wraps = tm.reel.capstan.wraps(ws.data().t, ws.data().side).value;
  switch (law.kind) {
    case ReelLawKind::kNone:
      command.reel_rate = ldot;  // keep the present rate
      command.reel_force = 0.0;  // pay out freely
      return;
    case ReelLawKind::kExponentialRate: {
      const ExponentialRateLaw& e = law.exponential;
      const Libration lib = libration(ws.link(k), ws.data().orbit_state);
      // The pitch from the vertical at which the nominal rate ldot/l = n eps0 holds the tether
      // still (T 26), above or below the deployer alike (T 24a).
      const double eps0 = -e.rate_constant * (l - e.final_length) / l;
      const double pitch_ref = 0.5 * std::asin(std::clamp(-4.0 * eps0 / 3.0, -1.0, 1.0));
      const double pitch = fromVertical(lib).deviation;
      command.reel_rate =
          n * (-e.rate_constant * (l - e.final_length) +
               l * (e.pitch_gain * (pitch - pitch_ref) + e.pitch_rate_gain * lib.pitch_rate / n));
      return;
    }
    case ReelLawKind::kLinearTension: {
      const LinearTensionLaw& r = law.linear_tension;
      const Libration lib = libration(ws.link(k), ws.data().orbit_state);
      const double lc = r.commanded_length(ws.data().t, ws.data().side).value;
      command.reel_force = tm.law_mass * n * n *
                           (3.0 * lc + r.length_gain * (l - lc) + r.rate_gain * ldot / n +
                            r.pitch_gain * lc * fromVertical(lib).deviation);  // (T 24a)
      return;
    }
    case ReelLawKind::kTracking:
      trackingCommand(model, ws, k, command);
      return;
  }
}

// The built-in offset law's command for link k's attachment (T 30), or its nominal offset.
Vec3 builtInOffset(const Model& model, const Workspace& ws, int k) {
  const LinkModel& lm = model.links[k];
  Vec3 d0, rate, accel;
  lm.attachment.evaluate(0.0, d0, rate, accel);
  const OffsetLawSpec& law = lm.offset_control.law;
  if (law.kind == OffsetLawKind::kNone) return d0;
  const LibrationOffsetLaw& g = law.libration;
  const double n = model.orbit.meanMotion();
  // The line from the nominal attachment point to the tether's tip, which the drive's own
  // motion does not turn (the tether's chord does: feeding its rate back would close an
  // algebraic loop through the servo, T 31).
  const LinkCache& parent = ws.data().links[k - 1];
  const LinkCache& tether = ws.data().links[k];
  const Vec3 root = parent.D + parent.T * d0;
  const Vec3 root_velocity = parent.Ddot + parent.T * parent.omega_B.cross(d0);
  const Vec3 tip = tether.D + tether.T * tether.p_B;
  const Vec3 tip_velocity =
      tether.Ddot + tether.T * (tether.omega_B.cross(tether.p_B) + tether.pdot_B);
  const Libration lib = libration(root, root_velocity, tip, tip_velocity, ws.data().orbit_state);
  const Mat3 L = orbitalFrame(ws.data().orbit_state.r, ws.data().orbit_state.v);
  // The along-track shift's sign follows the side of the vertical the tip is on (T 31a).
  const VerticalPitch pitch = fromVertical(lib);
  const Vec3 shift_L(
      0.0, -pitch.side * (g.pitch_gain * pitch.deviation + g.pitch_rate_gain * lib.pitch_rate / n),
      g.roll_gain * lib.roll + g.roll_rate_gain * lib.roll_rate / n);
  return d0 + parent.T.transpose() * (L * shift_L);
}

// The attachment servo of link k (T 29): the command within the stroke, a position loop of gain
// 1 / (4 tau) on a rate loop of time constant tau, each clipped; writes the parent's dddot.
void applyOffsetServo(const Model& model, Workspace& ws, int k) {
  const OffsetControlSpec& oc = model.links[k].offset_control;
  LinkCache& parent = ws.data().links[k - 1];
  Vec3 d0, rate, accel;
  model.links[k].attachment.evaluate(0.0, d0, rate, accel);
  const Vec3& cmd = ws.data().commands[k].offset_B;
  if (!cmd.allFinite()) ws.data().bad_command_link = k;
  const double tau = oc.servo_time_constant;
  ActuatorLimits& limits = ws.data().links[k].limits;
  for (int i = 0; i < 3; ++i) {
    const double target =
        clip(cmd[i], d0[i] - oc.stroke[i], d0[i] + oc.stroke[i], limits.offset_stroke[i]);
    ws.data().links[k].offset_command_B[i] = target;
    const double v_cmd = clip((target - parent.p_B[i]) / (4.0 * tau), -oc.max_rate, oc.max_rate,
                              limits.offset_rate[i]);
    parent.pddot_presc_B[i] =
        clip((v_cmd - parent.pdot_B[i]) / tau, -oc.max_accel, oc.max_accel, limits.offset_accel[i]);
  }
}

// The factor s of tether k's libration limit (T 83): the current's share between A_on and A_off,
// or a switch's state (T 83a, which its events change: no libration to measure here).
double librationScale(const Model& model, const Workspace& ws, int k) {
  const TetherModel& tm = model.links[k].tether;
  const LibrationLimit& limit = tm.current.libration_limit;
  if (limit.switched) return tm.current_off ? 0.0 : 1.0;
  const double amplitude =
      librationAmplitude(libration(ws.link(k), ws.data().orbit_state), model.orbit.meanMotion());
  return std::clamp((limit.off_above - amplitude) / (limit.off_above - limit.on_below), 0.0, 1.0);
}

// The command a sampled law holds (T 78b): a rate reel's rate, a capstan's wraps, a tension
// reel's force.
double& heldCommand(const TetherModel& tm, ActuatorCommand& command) {
  if (tm.rateControlled()) return command.reel_rate;
  if (tm.reel.brake == ReelBrake::kCapstan) return command.reel_wraps;
  return command.reel_force;
}

// The range of a reel's command (T 22, T 77, T 82): a rate within +-ldot_max (none below 0 for
// a one-way reel), a capstan's wraps within [0, max_wraps], a force within a motor's limits at
// ldot or the reel's tension range.
struct CommandRange {
  double lo, hi;
};
CommandRange reelCommandRange(const TetherModel& tm, double ldot) {
  const ReelSpec& reel = tm.reel;
  if (tm.rateControlled()) return {reel.one_way ? 0.0 : -reel.max_rate, reel.max_rate};
  if (reel.brake == ReelBrake::kCapstan) return {0.0, reel.capstan.max_wraps};
  if (reel.motor.enabled) {
    const ReelMotor::Range f = reel.motor.forceRange(ldot);
    return {f.lo, f.hi};
  }
  return {reel.min_tension, reel.max_tension};
}

// A reel's command before the control law: its sampled law's held one (T 78b), or its built-in
// law's or the default.
void reelLawCommand(const Model& model, const Workspace& ws, int k, ActuatorCommand& command) {
  const TetherModel& tm = model.links[k].tether;
  if (tm.sampledLaw())
    heldCommand(tm, command) = ws.data().links[k].tether.reel_held;
  else
    builtInCommand(model, ws, k, command);
}

// A body's default commands: its thrusters' schedules and its hold's own target (T 80, T 81).
void bodyDefaults(const RigidModel& rm, const Workspace& ws, ActuatorCommand& command) {
  for (size_t i = 0; i < rm.thrusters.size(); ++i)
    command.thrust[i] = rm.thrusters[i].thrust(ws.data().t, ws.data().side).value;
  const AttitudeHoldSpec& hold = rm.attitude_hold;
  command.attitude = Vec3(hold.pitch, hold.roll, hold.yaw);
}

}  // namespace

void applyControl(const Model& model, Workspace& ws) {
  if (!ws.data().has_actuators) return;
  for (int k = 0; k < model.numLinks(); ++k) {
    ws.data().commands[k] = ActuatorCommand();
    const LinkModel& lm = model.links[k];
    if (lm.controlledReel()) reelLawCommand(model, ws, k, ws.data().commands[k]);
    if (lm.controlledOffset()) ws.data().commands[k].offset_B = builtInOffset(model, ws, k);
    if (lm.commandableCurrent())
      ws.data().commands[k].current = lm.tether.current.current(ws.data().t, ws.data().side).value;
    if (lm.actuatedBody()) bodyDefaults(lm.rigid, ws, ws.data().commands[k]);
  }
  if (ws.controlFunction()) ws.controlFunction()(ws.data().t, model, ws, ws.data().commands);
  ws.data().bad_command_link = -1;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    if (lm.controlledOffset()) applyOffsetServo(model, ws, k);
    if (lm.actuatedBody()) {  // (theory.md 5.8)
      LinkCache& c = ws.data().links[k];
      const ActuatorCommand& cmd = ws.data().commands[k];
      // An on/off thruster fires its pulse of the last sample, whatever is commanded now (T 80a).
      std::array<double, limits::kMaxThrusters> thrust = cmd.thrust;
      for (size_t i = 0, j = 0; i < lm.rigid.thrusters.size(); ++i)
        if (lm.rigid.thrusters[i].pulsed())
          thrust[i] =
              pulseThrust(lm.rigid.thrusters[i], c.pulse_end[j++], ws.data().t, ws.data().side);
      c.actuation = bodyActuation(lm.rigid, thrust.data(), cmd.attitude, c.T, c.omega_B,
                                  holdFrame(lm.rigid.attitude_hold.frame, ws.data().orbit_state));
      if (!c.actuation.finite) ws.data().bad_command_link = k;
    }
    if (lm.librationLimitedCurrent())  // (T 83)
      ws.data().links[k].tether.current_scale = librationScale(model, ws, k);
    if (lm.commandableCurrent()) {
      if (!std::isfinite(ws.data().commands[k].current)) ws.data().bad_command_link = k;
      ws.data().links[k].tether.current_command =
          ws.data().commands[k].current;  // (theory.md 11.5)
    }
    if (!lm.controlledReel()) continue;
    const ReelSpec& reel = lm.tether.reel;
    LinkCache& c = ws.data().links[k];
    // The command the reel's actuator applies: the law's, or through its lag the lag's state,
    // which follows the law's command within the range (T 78c: no wind-up). A command that is
    // not finite makes the derivative so (the integrator then fails); the run names the law.
    double command = heldCommand(lm.tether, ws.data().commands[k]);
    if (!std::isfinite(command)) ws.data().bad_command_link = k;
    const CommandRange range = reelCommandRange(lm.tether, c.tether.ldot);
    if (lm.tether.lagsCommand()) {
      c.tether.reel_lag_rate =
          (std::clamp(command, range.lo, range.hi) - c.tether.reel_lagged) / reel.actuator_lag;
      command = c.tether.reel_lagged;
    }
    if (lm.tether.reel_locked) {  // it holds its length, whatever is commanded (theory.md 7.3)
      c.tether.reel_command = 0.0;
      c.tether.reel_force_command = 0.0;
      continue;
    }
    if (reel.brake == ReelBrake::kCapstan) {
      // The capstan's brake force at the wraps commanded, within [0, max_wraps] (T 77).
      c.tether.reel_wraps = clip(command, range.lo, range.hi, c.limits.reel_force);
      c.tether.reel_force_command = capstanBrakeForce(reel, lm.tether.density, c.tether.l,
                                                      c.tether.ldot, c.tether.reel_wraps);
      continue;
    }
    if (lm.tether.tensionControlled()) {
      // The brake force, clipped to what the reel can apply (a motor's torque and power limits,
      // T 82, or the reel's range); lddot follows from the solve (a stuck reel holds its
      // length: its command sets what it can hold, theory.md 5.6).
      c.tether.reel_force_command = clip(command, range.lo, range.hi, c.limits.reel_force);
      continue;
    }
    // The reel's servo (theory.md 5.1): the command clipped to the largest rate (a one-way
    // reel's at 0: its rate then never falls below 0, T 22), the acceleration
    // (ldot_cmd - ldot) / tau clipped to the largest acceleration.
    const double cmd = clip(command, range.lo, range.hi, c.limits.reel_rate);
    const double lddot = clip((cmd - c.tether.ldot) / reel.servo_time_constant, -reel.max_accel,
                              reel.max_accel, c.limits.reel_accel);
    c.tether.reel_command = cmd;
    addReelAcceleration(lm.tether, lddot, c, c.tether);
  }
  for (int k = 0; k < model.numLinks(); ++k)  // (after the clips: T 78a)
    if (model.links[k].tether.integratesError() && model.links[k].isTether())
      ws.data().links[k].tether.reel_integral_rate = integralRate(model, ws, k);
}

bool sampleReelLaws(const Model& model, Workspace& ws, double t, double* y) {
  bool any = false;
  for (int k = 0; k < model.numLinks(); ++k) {
    const TetherModel& tm = model.links[k].tether;
    if (!model.links[k].isTether() || !tm.sampledLaw()) continue;
    const double T = tm.reel.law.sample_period;
    if (!isSampleTime(t, T)) continue;
    if (!any) {  // (the kinematics at (t, y), once)
      computePositions(model, ws, t, y);
      computeVelocities(model, ws, y);
      any = true;
    }
    ActuatorCommand command;
    builtInCommand(model, ws, k, command);
    *model.links[k].layout.reel_held.of(y) = heldCommand(tm, command);
  }
  return any;
}

void startActuatorLags(const Model& model, Workspace& ws, double t, double* y) {
  bool kinematics = false;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    if (!lm.isTether() || !lm.tether.lagsCommand()) continue;
    if (!kinematics) {  // (the kinematics at (t, y), once)
      computePositions(model, ws, t, y);
      computeVelocities(model, ws, y);
      kinematics = true;
    }
    ActuatorCommand command;
    reelLawCommand(model, ws, k, command);
    const CommandRange range = reelCommandRange(lm.tether, ws.data().links[k].tether.ldot);
    *lm.layout.reel_lagged.of(y) = std::clamp(heldCommand(lm.tether, command), range.lo, range.hi);
  }
}

void solveTensionReels(const Model& model, Workspace& ws) {
  const int m = static_cast<int>(ws.data().tension_reels.size());
  const int n = model.numLinks();
  if (m == 0) return;
  // The chain was solved with every tension reel at lddot = 0 (a failed factor left NaN there,
  // and so in the responses). Its accelerations, joint forces
  // and the reels' f_l are affine in the reels' lddot: the response to each reel's unit lddot
  // comes from the same factors (chainResponse), and f_l's from its part linear in the
  // accelerations (lengthForceResponse).
  for (int p = 0; p < m; ++p) chainResponse(model, ws.data(), ws.data().tension_reels[p], p);
  for (int i = 0; i < m; ++i) {
    const int k = ws.data().tension_reels[i];
    ws.data().reel_force0[i] = lengthForceOnLengthField(model, ws, k);  // s from the link terms
    for (int p = 0; p < m; ++p) {
      const Vec3 dlambda_tip =
          model.hasChild(k) ? Vec3(ws.data().links[k + 1].lambda_response.col(p)) : Vec3::Zero();
      ws.data().reel_matrix(i, p) =
          lengthForceResponse(model, ws, k, ws.data().links[k].vdot_response.col(p).data(),
                              dlambda_tip, ws.data().tension_reels[p] == k ? 1.0 : 0.0);
    }
  }
  // The l equations f_l(lddot) + m_s lddot = the reel's own force (T 23, T 76).
  for (int i = 0; i < m; ++i) {
    const int k = ws.data().tension_reels[i];
    const TetherModel& tm = model.links[k].tether;
    const TetherCache& tc = ws.data().links[k].tether;
    ws.data().reel_matrix(i, i) += tm.reel.spool_mass;
    ws.data().reel_rhs[i] =
        reelForce(tm, tc.l, tc.ldot, tc.reel_force_command) - ws.data().reel_force0[i];
  }
  if (m == 1) {
    ws.data().reel_solution[0] = ws.data().reel_rhs[0] / ws.data().reel_matrix(0, 0);
  } else {  // m x m, a few reels (factor and solution preallocated)
    ws.data().reel_lu.compute(ws.data().reel_matrix);
    ws.data().reel_solution = ws.data().reel_lu.solve(ws.data().reel_rhs);
  }
  // Superpose, and leave each reel's fields (and h) at its solved lddot.
  for (int k = 0; k < n; ++k) {
    LinkCache& c = ws.data().links[k];
    // (Column by column: m is a few, where a general matrix-vector product costs more.)
    for (int p = 0; p < m; ++p) {
      c.vdot.noalias() += ws.data().reel_solution[p] * c.vdot_response.col(p);
      c.lambda.noalias() += ws.data().reel_solution[p] * c.lambda_response.col(p);
    }
  }
  for (int i = 0; i < m; ++i) {
    const int k = ws.data().tension_reels[i];
    LinkCache& c = ws.data().links[k];
    const double lddot = ws.data().reel_solution[i];
    addReelAcceleration(model.links[k].tether, lddot, c, c.tether);
    c.h.noalias() += lddot * c.extra_rhs;
    if (model.hasChild(k)) ws.data().links[k + 1].gamma.noalias() += lddot * c.T.col(0);
  }
}

}  // namespace detail

}  // namespace tethys
