// Scenario specification: what a user (YAML file, C++ or Python) says about a system, in SI
// units and radians. compile() turns it into a validated Model (model.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tethys/environment.hpp"
#include "tethys/events.hpp"
#include "tethys/profile.hpp"
#include "tethys/types.hpp"

namespace tethys {

/// What a link is. A scenario's link is rigid or a tether (LinkSpec::kind, its role); a tether
/// of lumped masses (TetherSpec::beads > 0, docs/theory.md 15) compiles to the kind kBeads.
enum class LinkKind { kRigid, kTether, kBeads };

/// A thruster on a body (docs/theory.md 5.8): a force of magnitude F along a fixed direction in
/// body axes, at a point, F from its schedule or a ControlFunction's command, within [0, F_max].
struct ThrusterSpec {
  std::string name;                         // 1 to 64 letters, digits, '_' or '-'
  Vec3 point_B = Vec3::Zero();              // [m] point of application, body axes
  Vec3 direction_B = Vec3::UnitX();         // [-] unit direction of the force, body axes
  Profile thrust = Profile::constant(0.0);  // [N] its schedule F(t) (>= 0)
  double max_thrust =
      std::numeric_limits<double>::infinity();  // [N] F_max: a command is clipped to [0, F_max]
  /// [s] An on/off thruster (T 80a): at every k T_c it fires at F_max for T_c F_cmd / F_max of
  /// the period, none if that is shorter than min_on_time (its minimum impulse bit is
  /// F_max min_on_time). 0: a throttled thruster (T 80).
  double pulse_period = 0.0;
  double min_on_time = 0.0;  // [s]
  bool pulsed() const { return pulse_period > 0.0; }
};

/// The frame an attitude hold keeps a body in (docs/theory.md 5.8).
enum class AttitudeFrame {
  kOrbital,   // the local orbital frame of the reference orbit (x up, y along-track, z normal)
  kInertial,  // the simulation frame P
};

/// An attitude hold (docs/theory.md 5.8, T 81): a PD torque on the body's attitude error
/// relative to a target in a frame, with a deadband on the error and a saturation per axis:
///   tau_B = clip(-K_p e_db - K_d (omega_B - omega_frame_B), +-tau_max).
struct AttitudeHoldSpec {
  bool enabled = false;
  AttitudeFrame frame = AttitudeFrame::kOrbital;
  double pitch = 0.0, roll = 0.0, yaw = 0.0;  // [rad] the target's 3-2-1 angles in the frame
  Vec3 stiffness = Vec3::Zero();              // [N m/rad] K_p per body axis (>= 0)
  Vec3 damping = Vec3::Zero();                // [N m s/rad] K_d per body axis (>= 0)
  Vec3 max_torque =
      Vec3::Constant(std::numeric_limits<double>::infinity());  // [N m] tau_max per body axis (> 0)
  double deadband = 0.0;  // [rad] no stiffness within this error angle
};

struct RigidSpec {
  double mass = 0.0;                      // [kg] (for a deployer: including the stowed tether)
  Mat3 inertia_cm = Mat3::Zero();         // [kg m^2] about the centre of mass, body axes
  Vec3 center_of_mass = Vec3::Zero();     // [m] from the frame origin (the joint), body axes
  double drag_cd = 0.0, drag_area = 0.0;  // [-], [m^2] drag at the centre of mass (theory.md 11.4)
  std::vector<ThrusterSpec> thrusters;    // at most limits::kMaxThrusters (theory.md 5.8)
  AttitudeHoldSpec attitude_hold;         // (theory.md 5.8)
};

/// How a tether's length is set (docs/theory.md 5.1, 5.2).
enum class ReelMode {
  kPrescribed,  // l(t) is the `length` profile, a function of time
  kRate,        // l and ldot are states; the reel follows a commanded rate (ControlFunction)
                // through a first-order servo, lddot = (ldot_cmd - ldot) / tau
  kTension,     // l and ldot are states; the reel applies a commanded force and the l equation
                // (T 15) gives lddot
};

/// The built-in reel laws (docs/theory.md 5.3); each reel runs at most one, before the user's
/// ControlFunction (which may replace its command).
enum class ReelLawKind {
  kNone,             // the reel's default command: hold the present rate / pay out freely
  kExponentialRate,  // rate mode, T 25
  kLinearTension,    // tension mode, T 24
  kTracking,         // either mode (and a capstan's wraps), T 78
};

/// Exponential length-rate law with pitch feedback (T 25), n the orbit's mean motion:
///   ldot_cmd = n [ -c (l - l_f) + l (k_p (theta - theta_ref) + k_d theta' / n) ].
struct ExponentialRateLaw {
  double rate_constant = 0.0;    // c [-] (> 0 retrieves towards l_f, < 0 deploys)
  double final_length = 0.0;     // l_f [m]
  double pitch_gain = 0.0;       // k_p [-]
  double pitch_rate_gain = 0.0;  // k_d [-]
};

/// Linear tension law of the Rupp type (T 24), theta the tether's in-plane pitch:
///   F_cmd = m n^2 [ 3 l_c + k_l (l - l_c) + k_r ldot / n + k_p l_c theta ].
struct LinearTensionLaw {
  Profile commanded_length = Profile::constant(1.0);  // l_c(t) [m]
  double mass = 0.0;         // m [kg]: the law's reference mass (0: the body at the tip)
  double length_gain = 0.0;  // k_l [-]
  double rate_gain = 0.0;    // k_r [-]
  double pitch_gain = 0.0;   // k_p [-]
};

/// Reference tracking (T 78): the reel follows a reference length l_ref(t) (with its rate and
/// acceleration), above or below its deployer. Under tension control, with the libration's
/// pitch theta and roll phi (from the local vertical, up or down) and their rates measured,
///   F_cmd = (m + rho l / 2) l g - (m + rho l) [l_ref'' - n^2 (k_l e + k_r e' / n)] - rho ldot^2 /
///   2, e = l - l_ref,  g = (theta' + n)^2 cos^2 phi + phi'^2 - n^2 + 3 n^2 cos^2 theta cos^2 phi,
/// m l g the tension that holds a point mass's length still (its gravity gradient, centrifugal
/// and Coriolis terms), the deployed line's share at half its mass and its inertia at all of it,
/// so that the error obeys e'' + k_r n e' + k_l n^2 e = 0; a capstan brake takes the wraps that
/// give F_cmd. Under
/// rate control, through the servo of time constant tau,
///   ldot_cmd = ldot_ref + tau l_ref'' - k_l n (l - l_ref):  e'' + e' / tau + (k_l n / tau) e = 0.
struct TrackingLaw {
  Profile reference = Profile::constant(1.0);  // l_ref(t) [m]
  double mass = 0.0;         // m [kg]: the law's reference mass (0: the body at the tip)
  double length_gain = 0.0;  // k_l [-]
  double rate_gain = 0.0;    // k_r [-] (tension control only)
  /// k_i [-]: the integral of the error, chi = int e dt, fed back at k_i n^3 chi (tension; rate:
  /// k_i n^2 chi); not 0, chi is a state of the run (LinkLayout::reel_integral, T 78a).
  double integral_gain = 0.0;
};

struct ReelLawSpec {
  ReelLawKind kind = ReelLawKind::kNone;
  /// [s] T: the law runs at t = k T (k = 0, 1, ...) and its command is held in between, as a
  /// flight computer runs it (a zero-order hold: T 78b); 0: continuous.
  double sample_period = 0.0;
  ExponentialRateLaw exponential;
  LinearTensionLaw linear_tension;
  TrackingLaw tracking;
};

/// How a tension reel's commanded force acts (docs/theory.md 5.6, 5.7).
enum class ReelBrake {
  kActive,   // a force the reel applies on the tether, inward (a motor; a brake that may pull)
  kPassive,  // a friction: it opposes the tether's motion, and holds it still up to its size
  kCapstan,  // a stationary spool's barberpole brake (CapstanBrake): passive, pays out only
};

/// A stationary spool with a capstan (barberpole) brake, the SEDS deployer (docs/theory.md 5.7,
/// T 77): the tether unwinds off the end of a fixed spool and wraps n_w times around a post, so
/// that it leaves with the tension
///   F = (T_0 + k_i rho ldot^2) f(l) exp(2 pi mu n_w),
/// the unwinding tension T_0, the tether's inertia leaving the spool k_i rho ldot^2, the rise
/// f(l) as the spool empties and the capstan's friction. At rest it holds up to F(ldot = 0).
struct CapstanBrake {
  double unwinding_tension = 0.0;          // [N] T_0
  double inertia_coefficient = 0.0;        // [-] k_i
  double friction_coefficient = 0.0;       // [-] mu
  Profile wraps = Profile::constant(0.0);  // [-] n_w(t) (>= 0); a control law may replace it
  /// The most wraps a law may command (the post's length).
  double max_wraps = 10.0;
  /// [m] The winding's radii, its core's and its outside's with the whole tether (max_length)
  /// on it: f(l) = r_o / r(l), r(l)^2 = r_c^2 + (r_o^2 - r_c^2) (l_max - l) / l_max. 0: no rise
  /// from the geometry.
  double core_radius = 0.0, outer_radius = 0.0;
  /// Or f(l) as a table: at the lengths [m] (increasing), the factors (> 0); linear between,
  /// held outside. Empty: 1, or the geometry's.
  std::vector<double> rise_lengths, rise_factors;
};

/// A motor that drives the spool of a tension reel (the TSS deployer's kind; docs/theory.md 5.9,
/// T 82): the commanded force is its torque at the spool's radius, within its torque and power
/// limits, |F| <= min(tau_max / r, P_max / |ldot|); its inertia and gear friction are the spool's
/// (T 23's m_s, c, F_c gain J / r^2, c_g / r^2, tau_c / r).
struct ReelMotor {
  bool enabled = false;
  double spool_radius = 0.0;                                    // [m] r (> 0)
  double max_torque = std::numeric_limits<double>::infinity();  // [N m] tau_max (> 0)
  double max_power = std::numeric_limits<double>::infinity();   // [W] P_max (> 0)
  double inertia = 0.0;       // [kg m^2] J of the motor, gears and spool, at the spool
  double gear_viscous = 0.0;  // [N m s/rad] c_g
  double gear_coulomb = 0.0;  // [N m] tau_c
  /// [rad/s] omega_0, its no-load speed: driving the tether its own way, a DC motor's torque
  /// falls as tau_max (1 - |omega| / omega_0) and is none from omega_0 on (T 82a); braking, it
  /// has tau_max. Infinite: no speed limit.
  double no_load_speed = std::numeric_limits<double>::infinity();
  /// [N] The forces it can apply at the rate ldot [m/s] (positive holds the tether back, T 23):
  /// [lo, hi], each within its torque and power limits, the driving one within its speed's.
  struct Range {
    double lo, hi;
  };
  Range forceRange(double ldot) const {
    const double torque = max_torque / spool_radius, power = max_power / std::abs(ldot);
    const double braking = std::min(torque, power);
    const double speed = 1.0 - std::abs(ldot) / (no_load_speed * spool_radius);
    const double driving = std::min(braking, std::max(torque * speed, 0.0));
    // (paying out, the motor drives with a force below 0; reeling in, above)
    if (ldot > 0.0) return {-driving, braking};
    if (ldot < 0.0) return {-braking, driving};
    return {-torque, torque};
  }
};

/// A controlled reel (rate or tension mode): its servo or brake, and the limits a real deployer
/// has.
struct ReelSpec {
  ReelMode mode = ReelMode::kPrescribed;
  double initial_rate = 0.0;  // [m/s] ldot(0)
  /// [m] Longest length the reel can pay out (l(0) plus the tether on the spool); the deployer
  /// holds rho (max_length - l(0)) of stowed tether. At either end of [min_length, max_length]
  /// the reel stops the tether and holds it (theory.md 5.5: an event of the run).
  double max_length = 0.0;
  double min_length = 1.0;  // [m]
  // Rate mode (T 22):
  double servo_time_constant = 1.0;  // [s] tau (> 0)
  double max_rate = 10.0;            // [m/s] |ldot_cmd| is clipped to it
  double max_accel = 1.0;            // [m/s^2] |lddot| is clipped to it
  // Tension mode (T 23): the commanded force is clipped to [min_tension, max_tension]; the
  // spool adds its inertia and friction.
  double min_tension = 0.0;     // [N]
  double max_tension = 1e4;     // [N]
  double spool_mass = 0.0;      // [kg] J / r^2 of the spool and motor, at the tether's radius
  double viscous = 0.0;         // [N s/m] viscous friction of the spool
  double coulomb = 0.0;         // [N] Coulomb friction of the spool
  double coulomb_speed = 1e-3;  // [m/s] speed over which the Coulomb friction builds up (tanh)
  /// [N/m], [N s/m] An elastic end stop (theory.md 5.5, T 79): past max_length the tether's end
  /// is held by a tie of this stiffness and damping, pulling only, instead of the impulsive
  /// tie-off. 0: the tie-off. Tension reels that do not latch.
  double end_stiffness = 0.0, end_damping = 0.0;
  // Stick and slip (theory.md 5.6, T 76): a tension reel that latches is stuck (its length held)
  // or slips one way with its Coulomb friction exact (no tanh); it sticks where its rate passes
  // zero and slips where the force that holds it exceeds what the brake and spool can hold.
  ReelBrake brake = ReelBrake::kActive;
  /// [N] The spool's breakaway force (>= coulomb); unset (< 0): the Coulomb friction's size.
  /// Given, the reel latches.
  double static_friction = -1.0;
  /// The reel only pays out: a rate reel's command is clipped at 0, a tension reel sticks
  /// instead of reeling in (and latches).
  bool one_way = false;
  /// The tension reel sticks and slips (theory.md 5.6) rather than smoothing its friction.
  /// Its brake only resists the motion (passive, or a capstan's): it latches.
  bool resistsOnly() const { return mode == ReelMode::kTension && brake != ReelBrake::kActive; }
  bool latches() const {
    return resistsOnly() || (mode == ReelMode::kTension && (one_way || static_friction >= 0.0));
  }
  /// It never reels in: one-way, or a stationary spool.
  bool paysOutOnly() const { return one_way || brake == ReelBrake::kCapstan; }
  CapstanBrake capstan;  // brake: kCapstan
  /// A motor on the spool (tension mode, brake active): its limits replace [min_tension,
  /// max_tension] by forceRange(ldot), and its inertia and gear friction add to the spool's.
  ReelMotor motor;
  /// [N] The friction a stuck spool holds (the brake's own share aside).
  double breakaway() const { return static_friction >= 0.0 ? static_friction : coulomb; }
  ReelLawSpec law;
  /// [s] tau_a of the actuator's first-order lag (T 78c): the reel applies a state that follows
  /// its command (a rate, a force or a capstan's wraps) within its range. 0: none.
  double actuator_lag = 0.0;
};

/// The current a tether carries (docs/theory.md 11.5): positive from its root to its tip. It
/// feels I dR x B of the geomagnetic field.
enum class CurrentLaw {
  kNone,     // no current (an insulator, or no electrodynamics)
  kProfile,  // uniform I(t) from `current`; a ControlFunction may replace it (ActuatorCommand)
  kOhmic,    // uniform I = EMF / R, clipped to +-max_current: an insulated tether and a load
  kBare,     // I(x) collected from the ionosphere by a bare conductor (OML, T 87-T 90)
};

/// Where a bare tether's plasma contactor (a hollow cathode or an electron emitter) sits.
enum class ContactorEnd { kNone, kRoot, kTip };

/// A bare (uninsulated) conductor that collects its current from the ionosphere in the
/// orbital-motion-limited regime (docs/theory.md 11.9, T 87-T 90): a round wire (diameter) or
/// a tape (width and thickness), insulated over a stretch at either end, with an optional
/// contactor that emits electrons at one end through its voltage drop and a load.
struct BareConductor {
  double diameter = 0.0;                             // [m] a round wire (0: a tape)
  double width = 0.0;                                // [m] a tape's
  double thickness = 0.0;                            // [m] a tape's
  double conductivity = 0.0;                         // [S/m] sigma
  double insulated_root = 0.0, insulated_tip = 0.0;  // [m] of label length from either end
  ContactorEnd contactor = ContactorEnd::kNone;
  double contactor_drop = 0.0;  // [V] V_C: the plasma stands V_C above the contactor
  double load = 0.0;            // [ohm] R_L between the contactor and the tether's end
  double ion_mass = 0.0;        // [kg] m_i of the ions a negative stretch collects
  /// [m] collecting perimeter p and [m^2] conducting section A.
  double perimeter() const { return diameter > 0.0 ? kPi * diameter : 2.0 * (width + thickness); }
  double section() const {
    return diameter > 0.0 ? 0.25 * kPi * diameter * diameter : width * thickness;
  }
};

/// A current cut back by the tether's libration (docs/theory.md 11.5, T 83): the law's current
/// times s = clip((A_off - A) / (A_off - A_on), 0, 1), A the libration's amplitude from its
/// energy, sin^2 A = max(sin^2 theta + theta'^2 / (3 n^2), sin^2 phi + phi'^2 / (4 n^2)).
struct LibrationLimit {
  bool enabled = false;
  double on_below = 0.0;   // [rad] A_on: the whole current below it
  double off_above = 0.0;  // [rad] A_off: none above it
  /// A switch with hysteresis (T 83a) instead of the share between A_on and A_off: the current
  /// goes off where the amplitude rises through A_off and on again where it falls through A_on.
  bool switched = false;
};

struct TetherCurrentSpec {
  CurrentLaw law = CurrentLaw::kNone;
  Profile current = Profile::constant(0.0);  // [A] kProfile
  double resistance = 0.0;                   // [ohm] kOhmic: of the whole circuit (> 0)
  double max_current = 0.0;                  // [A] kOhmic: the clip (0: none)
  BareConductor bare;                        // kBare
  LibrationLimit libration_limit;            // either law's current, cut back by the libration
};

struct TetherSpec {
  double ea = 0.0;       // [N] axial stiffness E A
  double density = 0.0;  // [kg/m] linear density rho
  double damping = 0.0;  // [-] structural damping coefficient eta_d of eq. (20)
  int n_longitudinal = 1, n_in_plane = 1, n_out_of_plane = 1;  // modes per direction (>= 0)
  /// The bead model (docs/theory.md 15): the tether as this many point masses joined by
  /// tension-only axial springs, the last at its tip; 0 for the assumed modes (the default).
  int beads = 0;
  Profile length = Profile::constant(1.0);    // [m] l(t) (a reel: l(0))
  bool tension_only = false;                  // no compressive strain energy (slack tether model)
  ReelSpec reel;                              // prescribed length (default) or a controlled reel
  double drag_cd = 0.0, drag_diameter = 0.0;  // [-], [m] drag of the normal wind (theory.md 11.4)
  TetherCurrentSpec current;                  // electrodynamics (theory.md 11.5)
};

/// The built-in offset laws (docs/theory.md 5.4).
enum class OffsetLawKind {
  kNone,         // hold the nominal attachment
  kLibrationPD,  // T 30: along-track against the pitch, across-track against the roll
};

/// Libration feedback through the attachment point (T 30): theta and phi are the pitch and roll
/// of the line from the nominal attachment point d_0 to the tether's tip, in the local orbital
/// frame L, n the orbit's mean motion, T_p the parent's attitude:
///   d_cmd = d_0 + T_p^T L [0, -(g_p theta + g_pd theta' / n), g_r phi + g_rd phi' / n].
struct LibrationOffsetLaw {
  double pitch_gain = 0.0, pitch_rate_gain = 0.0;  // g_p, g_pd [m/rad]
  double roll_gain = 0.0, roll_rate_gain = 0.0;    // g_r, g_rd [m/rad]
};

struct OffsetLawSpec {
  OffsetLawKind kind = OffsetLawKind::kNone;
  LibrationOffsetLaw libration;
};

/// An attachment point moved by a drive on the rigid parent (docs/theory.md 5.4): its offset d
/// and rate are states; a commanded position d_cmd goes through a critically damped servo, a
/// position loop of gain 1/(4 tau) on a rate loop of time constant tau:
///   ddot_cmd = clip((clip(d_cmd, d_0 +- stroke) - d) / (4 tau), +-v_max),
///   dddot = clip((ddot_cmd - ddot) / tau, +-a_max)   (per axis of the parent's body frame).
struct OffsetControlSpec {
  bool enabled = false;
  double servo_time_constant = 10.0;  // [s] tau (> 0)
  double max_rate = 0.1;              // [m/s]
  double max_accel = 0.01;            // [m/s^2]
  Vec3 stroke = Vec3::Ones();         // [m] the largest |d - d_0| per axis (>= 0)
  OffsetLawSpec law;
};

/// Initial conditions of one link, relative to the local orbital frame (x local vertical,
/// y along-track, z orbit normal) as the paper gives them.
struct LinkInitial {
  double pitch = 0.0, roll = 0.0, yaw = 0.0;                                // [rad] 3-2-1 angles
  double pitch_rate = 0.0, roll_rate = 0.0, yaw_rate = 0.0;                 // [rad/s] angle rates
  std::vector<double> longitudinal, in_plane, out_of_plane;                 // [m] modal coordinates
  std::vector<double> longitudinal_rate, in_plane_rate, out_of_plane_rate;  // [m/s]
  bool longitudinal_equilibrium = false;  // solve the static stretch instead
  /// Solve this link's configuration for a relative equilibrium in the orbital frame, starting
  /// from the values above (docs/theory.md 12.4); the link starts at rest relative to L.
  bool equilibrium = false;
  /// A rigid body's attitude starts from its principal axes along the orbital frame's (the
  /// smallest moment along the local vertical, the largest along the orbit normal: the
  /// gravity-gradient-stable alignment), turned by the 3-2-1 angles above (theory.md 12.4).
  bool principal_axes = false;
};

struct LinkSpec {
  std::string name;
  LinkKind kind = LinkKind::kRigid;
  RigidSpec rigid;
  TetherSpec tether;
  /// Attachment of this link's origin (its joint) on the previous link, in the previous link's
  /// frame (eq. 26 d_i). Only a rigid parent may have a nonzero or time-varying offset.
  VectorProfile attachment = VectorProfile::constant(Vec3::Zero());
  OffsetControlSpec offset_control;  // the attachment moved by a controlled drive (theory.md 5.4)
  LinkInitial initial;
};

enum class FirstLinkMode { kFree, kPinned };

struct OrbitSpec {
  double semi_major_axis = kEarthRadius + 289e3;  // [m]
  double eccentricity = 0.0;
  double inclination = 0.0, raan = 0.0, arg_perigee = 0.0, true_anomaly = 0.0;  // [rad]
  double mu = kEarthMu;                                                         // [m^3/s^2]
  FirstLinkMode first_link = FirstLinkMode::kPinned;
};

struct SystemSpec {
  std::string name = "system";
  OrbitSpec orbit;
  EnvironmentSpec environment;  // off unless enabled (docs/theory.md 11)
  std::vector<LinkSpec> links;
};

/// kAuto: explicit, switched to implicit once the chain is found stiff (docs/theory.md 14.5).
enum class IntegratorMethod { kExplicit, kExplicitHigh, kImplicit, kAuto };
/// A method's name in a scenario (docs/scenario.md `integrator.method`) and in state.json.
inline const char* integratorMethodName(IntegratorMethod m) {
  switch (m) {
    case IntegratorMethod::kExplicit:
      return "explicit";
    case IntegratorMethod::kExplicitHigh:
      return "explicit8";
    case IntegratorMethod::kImplicit:
      return "implicit";
    case IntegratorMethod::kAuto:
      return "auto";
  }
  return "";
}

struct SimulationSpec {
  double duration = 0.0;  // [s] the end time, counted from t = 0
  /// [s] Where the run starts: 0, or the time of a saved state it starts a new phase from
  /// (docs/scenario.md "initial"); before duration. Outputs fall on the grid k output_interval
  /// after it, the first at start_time itself.
  double start_time = 0.0;
  double output_interval = 10.0;  // [s]
  /// The geometry file (docs/scenario.md, "Geometry"): points along each tether (0: no file),
  /// and a record every geometry_stride output times.
  int geometry_points = 17;
  long geometry_stride = 1;
  IntegratorMethod method = IntegratorMethod::kAuto;
  double rtol = 1e-9, atol = 1e-9;
  long max_steps = 50'000'000;
  /// [m] A free first link's reference orbit is re-based on the osculating orbit of the
  /// centre of mass when the centre of mass is this far from it (theory.md 11.6); 0: never.
  double rebase_distance = 1.0;
  /// [m] The run ends, as reentered, when the centre of mass's altitude falls below this (the
  /// crossing located on the dense output); 0: never.
  double reentry_altitude = 100e3;
  /// What happens when (docs/scenario.md "Events"; theory.md 7.1), in the order given.
  std::vector<EventSpec> events;
};

struct ScenarioSpec {
  SystemSpec system;
  SimulationSpec simulation;
};

}  // namespace tethys
