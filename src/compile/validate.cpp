// Validation of a SystemSpec before it is compiled: every refusal names the key by its dotted
// path, as `--set` and the YAML reader address it (tethys::SpecError).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "compile/compile.hpp"
#include "tethys/errors.hpp"
#include "tethys/limits.hpp"
#include "tethys/model.hpp"

namespace tethys {

namespace {

std::string linkKey(const LinkSpec& l, const std::string& rest) {
  return "links." + l.name + "." + rest;
}

// Refuses v unless lo < v <= hi (open below: every bounded quantity must be positive).
void requireRange(double v, double lo, double hi, const std::string& key, const char* what) {
  if (!(v > lo && v <= hi)) {
    std::ostringstream msg;
    msg << what << " must be in (" << lo << ", " << hi << "], got " << v;
    throw SpecError(key, msg.str());
  }
}

void requireBounded(const Vec3& v, double bound, const std::string& key) {
  if (!v.allFinite() || v.cwiseAbs().maxCoeff() > bound) {
    std::ostringstream msg;
    msg << "must be finite and at most " << bound << " m in each component";
    throw SpecError(key, msg.str());
  }
}

// A drag coefficient and its area or diameter (theory.md 11.4): finite, not negative.
void requireDrag(double cd, double size, double bound, const std::string& size_key,
                 const LinkSpec& l, const char* kind) {
  if (!(cd >= 0.0 && cd <= 10.0))
    throw SpecError(linkKey(l, std::string(kind) + ".drag.cd"), "must be in [0, 10]");
  if (!(size >= 0.0 && size <= bound)) {
    std::ostringstream msg;
    msg << "must be in [0, " << bound << "], got " << size;
    throw SpecError(linkKey(l, std::string(kind) + ".drag." + size_key), msg.str());
  }
}

// A bare tether's conductor and contactor (theory.md 11.9).
void validateBareConductor(const LinkSpec& l) {
  const BareConductor& b = l.tether.current.bare;
  auto key = [&](const char* k) { return linkKey(l, std::string("tether.current.") + k); };
  if (b.diameter > 0.0) {
    requireRange(b.diameter, 0.0, 1.0, key("diameter_m"), "the wire's diameter [m]");
  } else {
    requireRange(b.width, 0.0, 1.0, key("width_m"), "the tape's width [m]");
    requireRange(b.thickness, 0.0, 1.0, key("thickness_m"), "the tape's thickness [m]");
  }
  requireRange(b.conductivity, 0.0, 1e9, key("conductivity_s_m"), "the conductivity [S/m]");
  for (const auto& [v, k] : {std::pair{b.insulated_root, "insulated_root_m"},
                             std::pair{b.insulated_tip, "insulated_tip_m"}})
    if (!(v >= 0.0 && v <= 1e9))
      throw SpecError(key(k), "must be in [0, 1e9] m of the tether's length from its end");
  requireRange(b.ion_mass / kAtomicMass, 0.9, 300.0, key("ion_mass_amu"), "the ions' mass [u]");
  if (b.contactor != ContactorEnd::kNone) {
    if (!(b.contactor_drop >= 0.0 && b.contactor_drop <= 1e5))
      throw SpecError(key("contactor.voltage_drop_v"), "must be in [0, 1e5] V");
    if (!(b.load >= 0.0 && b.load <= 1e12))
      throw SpecError(key("contactor.load_ohm"), "must be in [0, 1e12] ohm");
  }
}

// A tether's current (theory.md 11.5): finite amperes, a positive resistance.
void validateCurrent(const LinkSpec& l) {
  const TetherCurrentSpec& c = l.tether.current;
  if (c.law == CurrentLaw::kProfile &&
      !(std::abs(c.current.minValue()) <= 1e6 && std::abs(c.current.maxValue()) <= 1e6))
    throw SpecError(linkKey(l, "tether.current"), "the current must be finite, at most 1e6 A");
  if (const LibrationLimit& lim = c.libration_limit; lim.enabled)  // (T 83)
    if (!(lim.on_below >= 0.0 && lim.off_above > lim.on_below && lim.off_above <= 0.5 * kPi))
      throw SpecError(linkKey(l, "tether.current.libration_limit"),
                      "needs 0 <= on_below_deg < off_above_deg <= 90");
  if (c.law == CurrentLaw::kOhmic) {
    requireRange(c.resistance, 0.0, 1e12, linkKey(l, "tether.current.resistance_ohm"),
                 "the circuit's resistance [ohm]");
    if (!(c.max_current >= 0.0 && c.max_current <= 1e6))
      throw SpecError(linkKey(l, "tether.current.max_current_a"),
                      "must be in [0, 1e6] (0: no limit)");
  }
  if (c.law == CurrentLaw::kBare) validateBareConductor(l);
}

void validateRigid(const LinkSpec& l) {
  const RigidSpec& r = l.rigid;
  requireDrag(r.drag_cd, r.drag_area, 1e6, "area_m2", l, "rigid");
  requireRange(r.mass, 0.0, limits::kMaxMass, linkKey(l, "rigid.mass_kg"), "mass");
  const Mat3& I = r.inertia_cm;
  if (!I.allFinite() || I.cwiseAbs().maxCoeff() > limits::kMaxInertia)
    throw SpecError(linkKey(l, "rigid.inertia_kgm2"),
                    "inertia must be finite and at most 1e18 kg m^2");
  if ((I - I.transpose()).norm() > 1e-12 * I.norm())
    throw SpecError(linkKey(l, "rigid.inertia_kgm2"), "inertia tensor must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat3> es(I);
  const Vec3 p = es.eigenvalues();
  if (!(p.minCoeff() > 0.0))
    throw SpecError(linkKey(l, "rigid.inertia_kgm2"), "inertia tensor must be positive definite");
  const double tol = 1e-12 * p.maxCoeff();
  if (p[0] + p[1] < p[2] - tol || p[0] + p[2] < p[1] - tol || p[1] + p[2] < p[0] - tol)
    throw SpecError(linkKey(l, "rigid.inertia_kgm2"),
                    "principal moments violate the triangle inequality (no real body has them)");
  requireBounded(r.center_of_mass, limits::kMaxLengthScale, linkKey(l, "rigid.center_of_mass_m"));
}

// A body's thrusters and attitude hold (theory.md 5.8): at most kMaxThrusters, each named once,
// at a finite point along a nonzero direction, its schedule within [0, kMaxThrust]; the hold's
// gains finite and not negative, its torque limits positive.
void validateBodyActuators(const LinkSpec& l) {
  const RigidSpec& r = l.rigid;
  if (r.thrusters.size() > static_cast<size_t>(limits::kMaxThrusters))
    throw SpecError(linkKey(l, "rigid.thrusters"),
                    "a body has at most " + std::to_string(limits::kMaxThrusters) + " thrusters");
  std::set<std::string> names;
  for (const ThrusterSpec& th : r.thrusters) {
    const bool safe =
        !th.name.empty() && th.name.size() <= 64 &&
        std::all_of(th.name.begin(), th.name.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
        });
    if (!safe)
      throw SpecError(linkKey(l, "rigid.thrusters"),
                      "a thruster's name is 1 to 64 letters, digits, '_' or '-'");
    if (!names.insert(th.name).second)
      throw SpecError(linkKey(l, "rigid.thrusters." + th.name), "thruster name used twice");
    const std::string key = linkKey(l, "rigid.thrusters." + th.name);
    requireBounded(th.point_B, limits::kMaxLengthScale, key + ".point_m");
    if (!th.direction_B.allFinite() || !(th.direction_B.norm() > 1e-12))
      throw SpecError(key + ".direction", "the direction must be a finite, nonzero vector");
    if (!(th.thrust.minValue() >= 0.0 && th.thrust.maxValue() <= limits::kMaxThrust))
      throw SpecError(key + ".thrust", "the thrust must be in [0, 1e7] N at every time");
    if (!(th.max_thrust > 0.0 &&
          (th.max_thrust <= limits::kMaxThrust || std::isinf(th.max_thrust))))
      throw SpecError(key + ".max_thrust_n", "must be in (0, 1e7] N (or left out: no limit)");
    if (!(th.pulse_period >= 0.0 && th.pulse_period <= limits::kMaxReelTime))
      throw SpecError(key + ".pulse_period_s", "must be in [0, 1e6] s (0: a throttled thruster)");
    if (th.pulsed() && std::isinf(th.max_thrust))
      throw SpecError(key + ".max_thrust_n", "an on/off thruster fires at its F_max: give it");
    if (!(th.min_on_time >= 0.0 && th.min_on_time <= th.pulse_period))
      throw SpecError(key + ".min_on_time_s",
                      "must be in [0, pulse_period_s] (an on/off thruster's shortest pulse)");
  }
  const AttitudeHoldSpec& h = r.attitude_hold;
  if (!h.enabled) return;
  const std::string key = linkKey(l, "rigid.attitude_hold");
  for (const double a : {h.pitch, h.roll, h.yaw})
    if (!(std::abs(a) <= 2.0 * kPi))
      throw SpecError(key + ".attitude_deg", "must be within 360 deg");
  for (int i = 0; i < 3; ++i) {
    if (!(h.stiffness[i] >= 0.0 && h.stiffness[i] <= limits::kMaxAttitudeGain))
      throw SpecError(key + ".stiffness_n_m_per_rad", "must be in [0, 1e15] per axis");
    if (!(h.damping[i] >= 0.0 && h.damping[i] <= limits::kMaxAttitudeGain))
      throw SpecError(key + ".damping_n_m_s_per_rad", "must be in [0, 1e15] per axis");
    if (!(h.max_torque[i] > 0.0 &&
          (h.max_torque[i] <= limits::kMaxTorque || std::isinf(h.max_torque[i]))))
      throw SpecError(key + ".max_torque_n_m", "must be in (0, 1e12] N m per axis (or left out)");
  }
  if (!(h.deadband >= 0.0 && h.deadband < kPi))
    throw SpecError(key + ".deadband_deg", "must be in [0, 180) deg");
}

void requireFinite(double v, const std::string& key, const char* what) {
  if (!std::isfinite(v)) throw SpecError(key, std::string(what) + " must be finite");
}

// A built-in reel law (theory.md 5.3): it matches the reel's mode, and its gains and lengths are
// finite and meaningful.
void validateReelLaw(const LinkSpec& l) {
  const ReelSpec& r = l.tether.reel;
  const ReelLawSpec& law = r.law;
  const std::string key = linkKey(l, "tether.reel.law");
  if (!(law.sample_period >= 0.0 && law.sample_period <= 1e6))
    throw SpecError(key + ".sample_period_s",
                    "the sample period must be in [0, 1e6] s (0: continuous)");
  switch (law.kind) {
    case ReelLawKind::kNone:
      return;
    case ReelLawKind::kExponentialRate: {
      if (r.mode != ReelMode::kRate)
        throw SpecError(key + ".type", "the exponential_rate law drives a reel in mode: rate");
      const ExponentialRateLaw& e = law.exponential;
      requireFinite(e.rate_constant, key + ".rate_constant", "the rate constant");
      if (!(std::abs(e.rate_constant) <= 10.0))
        throw SpecError(key + ".rate_constant",
                        "the rate constant (ldot / l in units of the orbit rate) must be in "
                        "[-10, 10]");
      if (!(e.final_length >= r.min_length && e.final_length <= r.max_length))
        throw SpecError(key + ".final_length_m",
                        "the final length must be within the reel's range [min_length_m, "
                        "max_length_m]");
      requireFinite(e.pitch_gain, key + ".pitch_gain", "the pitch gain");
      requireFinite(e.pitch_rate_gain, key + ".pitch_rate_gain", "the pitch-rate gain");
      return;
    }
    case ReelLawKind::kLinearTension: {
      if (r.mode != ReelMode::kTension)
        throw SpecError(key + ".type", "the linear_tension law drives a reel in mode: tension");
      const LinearTensionLaw& t = law.linear_tension;
      if (!(t.commanded_length.minValue() >= r.min_length &&
            t.commanded_length.maxValue() <= r.max_length))
        throw SpecError(key + ".commanded_length",
                        "the commanded length must stay within the reel's range [min_length_m, "
                        "max_length_m]");
      if (!(t.mass >= 0.0 && t.mass <= limits::kMaxMass))
        throw SpecError(key + ".mass_kg", "the law's reference mass must be in [0, 1e12] kg");
      requireFinite(t.length_gain, key + ".length_gain", "the length gain");
      requireFinite(t.rate_gain, key + ".rate_gain", "the rate gain");
      requireFinite(t.pitch_gain, key + ".pitch_gain", "the pitch gain");
      return;
    }
    case ReelLawKind::kTracking: {
      const TrackingLaw& t = law.tracking;
      if (!(t.reference.minValue() >= r.min_length && t.reference.maxValue() <= r.max_length))
        throw SpecError(key + ".reference",
                        "the reference length must stay within the reel's range [min_length_m, "
                        "max_length_m]");
      if (!(t.mass >= 0.0 && t.mass <= limits::kMaxMass))
        throw SpecError(key + ".mass_kg", "the law's reference mass must be in [0, 1e12] kg");
      if (!(std::abs(t.length_gain) <= 1e6))
        throw SpecError(key + ".length_gain", "the length gain must be finite, at most 1e6");
      if (!(std::abs(t.rate_gain) <= 1e6))
        throw SpecError(key + ".rate_gain", "the rate gain must be finite, at most 1e6");
      if (!(std::abs(t.integral_gain) <= 1e6))
        throw SpecError(key + ".integral_gain", "the integral gain must be finite, at most 1e6");
      if (r.mode == ReelMode::kRate && t.rate_gain != 0.0)
        throw SpecError(key + ".rate_gain",
                        "a rate reel's tracking has no rate gain (its servo follows the rate)");
      return;
    }
  }
}

// A tension reel's stick and slip (theory.md 5.6): it holds at rest at least what it loses
// sliding (else it would stick and slip again at once), and a passive brake's force is a size.
void validateLatch(const LinkSpec& l) {
  const ReelSpec& r = l.tether.reel;
  // (a motor's gear friction is the spool's, T 82)
  const double coulomb =
      r.coulomb + (r.motor.enabled ? r.motor.gear_coulomb / r.motor.spool_radius : 0.0);
  if (!(r.static_friction < 0.0)) {  // (given; NaN refused)
    if (!(r.static_friction >= coulomb && r.static_friction <= limits::kMaxReelForce))
      throw SpecError(linkKey(l, "tether.reel.static_friction_n"),
                      "the breakaway force must be at least coulomb_n, with a motor plus its "
                      "gear_coulomb_n_m / spool_radius_m (a spool holds at rest at least what it "
                      "loses sliding), and at most 1e9 N");
  }
  if (r.resistsOnly() && !(r.min_tension >= 0.0))
    throw SpecError(linkKey(l, "tether.reel.min_tension_n"),
                    "a passive brake only resists the motion: its smallest force must not be "
                    "negative");
}

// A stationary spool's capstan brake (theory.md 5.7): its terms are sizes, its wraps never
// negative, its winding's radii ordered, its rise table increasing in length and positive, and
// its tension at rest within what a reel's force may be.
void validateCapstan(const LinkSpec& l) {
  const ReelSpec& r = l.tether.reel;
  const CapstanBrake& c = r.capstan;
  const auto key = [&](const char* k) {
    return linkKey(l, std::string("tether.reel.capstan.") + k);
  };
  if (r.law.kind != ReelLawKind::kNone && r.law.kind != ReelLawKind::kTracking)
    throw SpecError(linkKey(l, "tether.reel.law"),
                    "a capstan brake's command is its wraps: of its laws only tracking gives them");
  if (!(c.max_wraps >= c.wraps.maxValue() && c.max_wraps <= 1e3))
    throw SpecError(key("max_wraps"), "must be at least the wraps' schedule and at most 1000");
  if (!(c.unwinding_tension >= 0.0 && c.unwinding_tension <= limits::kMaxReelForce))
    throw SpecError(key("unwinding_tension_n"), "must be in [0, 1e9] N");
  if (!(c.inertia_coefficient >= 0.0 && c.inertia_coefficient <= 1e3))
    throw SpecError(key("inertia_coefficient"), "must be in [0, 1000]");
  if (!(c.friction_coefficient >= 0.0 && c.friction_coefficient <= 10.0))
    throw SpecError(key("friction_coefficient"), "must be in [0, 10]");
  if (!(c.wraps.minValue() >= 0.0) || !std::isfinite(c.wraps.maxValue()))
    throw SpecError(key("wraps"), "the wraps must be finite and never negative");
  double rise = 1.0;  // (the largest)
  if (c.core_radius != 0.0 || c.outer_radius != 0.0) {
    if (!(c.core_radius > 0.0 && c.outer_radius > c.core_radius && c.outer_radius <= 1e3))
      throw SpecError(key("outer_radius_m"),
                      "the winding's radii must satisfy 0 < core_radius_m < outer_radius_m <= "
                      "1000 m");
    rise = c.outer_radius / c.core_radius;
  }
  for (size_t i = 0; i < c.rise_lengths.size(); ++i) {
    if (!std::isfinite(c.rise_lengths[i]) ||
        (i > 0 && !(c.rise_lengths[i] > c.rise_lengths[i - 1])))
      throw SpecError(key("rise.lengths_m"), "the lengths must be finite and increasing");
    if (!(c.rise_factors[i] > 0.0 && c.rise_factors[i] <= 1e6))
      throw SpecError(key("rise.factors"), "the factors must be in (0, 1e6]");
    rise = std::max(rise, c.rise_factors[i]);
  }
  const double at_rest =
      c.unwinding_tension * rise * std::exp(2.0 * kPi * c.friction_coefficient * c.max_wraps);
  if (!(at_rest <= limits::kMaxReelForce))
    throw SpecError(key("max_wraps"),
                    "the capstan's tension at rest with max_wraps, T_0 f exp(2 pi mu n_w), would "
                    "exceed 1e9 N");
}

// A tension reel's motor (theory.md 5.9, T 82): an active reel's, its radius and limits positive,
// its inertia and gear friction sizes; the spool's own terms with it stay within their bounds.
void validateMotor(const LinkSpec& l) {
  const ReelSpec& r = l.tether.reel;
  const ReelMotor& m = r.motor;
  const auto key = [&](const char* k) { return linkKey(l, std::string("tether.reel.motor.") + k); };
  if (r.brake != ReelBrake::kActive)
    throw SpecError(linkKey(l, "tether.reel.motor"),
                    "a motor drives the spool both ways: it belongs to a reel with brake: active");
  requireRange(m.spool_radius, 0.0, 1e3, key("spool_radius_m"), "the spool's radius [m]");
  if (!(m.max_torque > 0.0 && (m.max_torque <= limits::kMaxTorque || std::isinf(m.max_torque))))
    throw SpecError(key("max_torque_n_m"), "must be in (0, 1e12] N m (or left out: no limit)");
  if (!(m.max_power > 0.0 && (m.max_power <= 1e12 || std::isinf(m.max_power))))
    throw SpecError(key("max_power_w"), "must be in (0, 1e12] W (or left out: no limit)");
  if (!(m.no_load_speed > 0.0 && (m.no_load_speed <= 1e6 || std::isinf(m.no_load_speed))))
    throw SpecError(key("no_load_speed_rpm"), "must be positive, at most 1e6 rad/s (or left out)");
  if (!(m.inertia >= 0.0 && m.inertia <= limits::kMaxInertia))
    throw SpecError(key("inertia_kgm2"), "must be in [0, 1e18] kg m^2");
  if (!(m.gear_viscous >= 0.0 && m.gear_viscous <= limits::kMaxTorque))
    throw SpecError(key("gear_viscous_n_m_s_per_rad"), "must be in [0, 1e12] N m s/rad");
  if (!(m.gear_coulomb >= 0.0 && m.gear_coulomb <= limits::kMaxTorque))
    throw SpecError(key("gear_coulomb_n_m"), "must be in [0, 1e12] N m");
  const double r2 = m.spool_radius * m.spool_radius;
  if (!(r.spool_mass + m.inertia / r2 <= limits::kMaxMass &&
        r.viscous + m.gear_viscous / r2 <= limits::kMaxReelForce &&
        r.coulomb + m.gear_coulomb / m.spool_radius <= limits::kMaxReelForce))
    throw SpecError(linkKey(l, "tether.reel.motor"),
                    "its inertia and gear friction at the spool's radius (J / r^2, c_g / r^2, "
                    "tau_c / r) exceed what a reel may have (1e12 kg, 1e9 N s/m, 1e9 N)");
}

// A controlled reel (theory.md 5.1, 5.2): its range, servo or brake, and law are consistent.
void validateReel(const LinkSpec& l, SpecPhase phase) {
  const TetherSpec& t = l.tether;
  const ReelSpec& r = t.reel;
  if (r.mode == ReelMode::kPrescribed) {
    if (r.law.kind != ReelLawKind::kNone)
      throw SpecError(linkKey(l, "tether.reel.law"), "a reel law needs a controlled reel");
    return;
  }
  if (!t.length.isConstant())
    throw SpecError(linkKey(l, "tether.length"),
                    "a controlled reel starts from a constant length_m (its l(0))");
  const double l0 = t.length(0.0).value;
  if (!(r.actuator_lag >= 0.0 && r.actuator_lag <= limits::kMaxReelTime))
    throw SpecError(linkKey(l, "tether.reel.actuator_lag_s"),
                    "the actuator's lag must be in [0, 1e6] s (0: none)");
  if (r.mode == ReelMode::kRate) {
    requireRange(r.servo_time_constant, 0.0, limits::kMaxReelTime,
                 linkKey(l, "tether.reel.servo_time_constant_s"), "the servo time constant");
    requireRange(r.max_rate, 0.0, limits::kMaxReelRate, linkKey(l, "tether.reel.max_rate_m_s"),
                 "the largest reel rate");
    requireRange(r.max_accel, 0.0, limits::kMaxReelAccel, linkKey(l, "tether.reel.max_accel_m_s2"),
                 "the largest reel acceleration");
    if (phase == SpecPhase::kStart && !(std::abs(r.initial_rate) <= r.max_rate))
      throw SpecError(linkKey(l, "tether.reel.initial_rate_m_s"),
                      "the initial rate must be within the largest rate");
  } else {
    if (!(std::abs(r.min_tension) <= limits::kMaxReelForce))
      throw SpecError(linkKey(l, "tether.reel.min_tension_n"),
                      "the smallest brake force must be finite, at most 1e9 N in size");
    if (!(r.max_tension >= r.min_tension && r.max_tension <= limits::kMaxReelForce))
      throw SpecError(linkKey(l, "tether.reel.max_tension_n"),
                      "the largest brake force must be at least min_tension_n and at most 1e9 N");
    if (!(r.spool_mass >= 0.0 && r.spool_mass <= limits::kMaxMass))
      throw SpecError(linkKey(l, "tether.reel.spool_mass_kg"),
                      "the spool's effective mass must be in [0, 1e12] kg");
    if (!(r.viscous >= 0.0 && r.viscous <= limits::kMaxReelForce))
      throw SpecError(linkKey(l, "tether.reel.viscous_n_s_per_m"),
                      "the viscous friction must be in [0, 1e9] N s/m");
    if (!(r.coulomb >= 0.0 && r.coulomb <= limits::kMaxReelForce))
      throw SpecError(linkKey(l, "tether.reel.coulomb_n"),
                      "the Coulomb friction must be in [0, 1e9] N");
    requireRange(r.coulomb_speed, 0.0, limits::kMaxReelRate,
                 linkKey(l, "tether.reel.coulomb_speed_m_s"), "the Coulomb friction's speed");
    if (!(std::abs(r.initial_rate) <= limits::kMaxReelRate))
      throw SpecError(linkKey(l, "tether.reel.initial_rate_m_s"),
                      "the initial rate must be at most 1e3 m/s in size");
    if (r.motor.enabled) validateMotor(l);
    validateLatch(l);
    if (r.brake == ReelBrake::kCapstan) validateCapstan(l);
    if (!(r.end_stiffness >= 0.0 && r.end_stiffness <= limits::kMaxStiffness))
      throw SpecError(linkKey(l, "tether.reel.end_stiffness_n_per_m"),
                      "the end stop's stiffness must be in [0, 1e12] N/m");
    if (!(r.end_damping >= 0.0 && r.end_damping <= limits::kMaxReelForce))
      throw SpecError(linkKey(l, "tether.reel.end_damping_n_s_per_m"),
                      "the end stop's damping must be in [0, 1e9] N s/m");
    if (r.end_damping > 0.0 && !(r.end_stiffness > 0.0))
      throw SpecError(linkKey(l, "tether.reel.end_damping_n_s_per_m"),
                      "an end stop's damping needs its stiffness (end_stiffness_n_per_m)");
    if (r.end_stiffness > 0.0 && r.latches())
      throw SpecError(linkKey(l, "tether.reel.end_stiffness_n_per_m"),
                      "a reel that sticks and slips ends at an impulsive tie-off: it takes no "
                      "elastic end stop");
  }
  if (r.paysOutOnly() && phase == SpecPhase::kStart && r.initial_rate < 0.0)
    throw SpecError(linkKey(l, "tether.reel.initial_rate_m_s"),
                    "a one-way reel (or a stationary spool) only pays out: its initial rate must "
                    "not be negative");
  if (phase == SpecPhase::kStart)
    requireRange(r.min_length, limits::kMinTetherLength, l0, linkKey(l, "tether.reel.min_length_m"),
                 "the shortest length (at most l(0))");
  else  // (a later phase: the length is no longer l(0))
    requireRange(r.min_length, limits::kMinTetherLength, r.max_length,
                 linkKey(l, "tether.reel.min_length_m"),
                 "the shortest length (at most max_length_m)");
  if (!(r.max_length >= l0 && r.max_length <= limits::kMaxLengthScale))
    throw SpecError(linkKey(l, "tether.reel.max_length_m"),
                    "the longest length must be at least l(0) and at most 1e8 m");
  validateReelLaw(l);
}

// A bead tether (theory.md 15): how many beads, and what its model does not hold yet (a
// deploying length, a current, the modes' initial values), refused
// at the key that asks for it.
void validateBeads(const LinkSpec& l) {
  const TetherSpec& t = l.tether;
  if (t.beads > limits::kMaxBeads)
    throw SpecError(linkKey(l, "tether.beads"),
                    "a bead tether has at most " + std::to_string(limits::kMaxBeads) + " beads");
  if (!t.length.isConstant() || t.reel.mode != ReelMode::kPrescribed)
    throw SpecError(
        linkKey(l, t.reel.mode != ReelMode::kPrescribed ? "tether.reel" : "tether.length"),
        "a bead tether's length is constant: its deployment (beads made and taken "
        "in at the exit) is not modelled; use the assumed modes to deploy");
  if (t.current.law != CurrentLaw::kNone)
    throw SpecError(linkKey(l, "tether.current"),
                    "a current along a bead tether is not modelled (its beads feel gravity and "
                    "drag)");
  const LinkInitial& ic = l.initial;
  for (const auto& [values, key] :
       {std::pair{&ic.longitudinal, "longitudinal_m"}, std::pair{&ic.in_plane, "in_plane_m"},
        std::pair{&ic.out_of_plane, "out_of_plane_m"},
        std::pair{&ic.longitudinal_rate, "longitudinal_rate_m_s"},
        std::pair{&ic.in_plane_rate, "in_plane_rate_m_s"},
        std::pair{&ic.out_of_plane_rate, "out_of_plane_rate_m_s"}})
    if (!values->empty())
      throw SpecError(linkKey(l, std::string("initial.") + key),
                      "a bead tether has no modal coordinates: it starts straight, at its pitch "
                      "and roll");
  if (ic.longitudinal_equilibrium || ic.equilibrium)
    throw SpecError(linkKey(l, "initial"),
                    "a bead tether starts unstretched: its static stretch is not solved for");
  if (ic.yaw_rate != 0.0)
    throw SpecError(linkKey(l, "initial.yaw_rate_deg_s"),
                    "a bead tether starts straight: it has no whirl to start with");
}

void validateTether(const LinkSpec& l, SpecPhase phase) {
  const TetherSpec& t = l.tether;
  if (t.beads > 0) validateBeads(l);
  requireDrag(t.drag_cd, t.drag_diameter, 10.0, "diameter_m", l, "tether");
  validateCurrent(l);
  requireRange(t.ea, 0.0, limits::kMaxStiffness, linkKey(l, "tether.ea_n"), "axial stiffness EA");
  requireRange(t.density, 0.0, limits::kMaxDensity, linkKey(l, "tether.density_kg_per_m"),
               "density");
  if (!(t.damping >= 0.0 && t.damping <= limits::kMaxDamping))
    throw SpecError(linkKey(l, "tether.damping"), "damping must be in [0, 10]");
  for (const auto& [count, key] :
       {std::pair{t.n_longitudinal, "longitudinal"}, std::pair{t.n_in_plane, "in_plane"},
        std::pair{t.n_out_of_plane, "out_of_plane"}})
    if (count < 0 || count > limits::kMaxModes)
      throw SpecError(linkKey(l, std::string("tether.modes.") + key),
                      "mode count must be in [0, " + std::to_string(limits::kMaxModes) + "], got " +
                          std::to_string(count));
  if (t.n_longitudinal == 0 && t.n_in_plane + t.n_out_of_plane > 0)
    throw SpecError(linkKey(l, "tether.modes.longitudinal"),
                    "transverse modes need at least one longitudinal mode: a tether's transverse "
                    "stiffness comes from its tension, which without longitudinal modes is a "
                    "constraint force that the assumed modes do not carry (docs/theory.md 3.2)");
  if (!(t.length.minValue() >= limits::kMinTetherLength))
    throw SpecError(linkKey(l, "tether.length"),
                    "length must stay at least 0.01 m (shorter, a tether is no longer a tether: "
                    "join the bodies directly)");
  if (!(t.length.maxValue() <= limits::kMaxLengthScale))
    throw SpecError(linkKey(l, "tether.length"), "length must stay at most 1e8 m");
  validateReel(l, phase);
  auto checkCount = [&](const std::vector<double>& v, int n, const char* key) {
    if (!v.empty() && static_cast<int>(v.size()) != n)
      throw SpecError(
          linkKey(l, std::string("initial.") + key),
          "needs one value per mode (" + std::to_string(n) + "), got " + std::to_string(v.size()));
  };
  checkCount(l.initial.longitudinal, t.n_longitudinal, "longitudinal_m");
  checkCount(l.initial.in_plane, t.n_in_plane, "in_plane_m");
  checkCount(l.initial.out_of_plane, t.n_out_of_plane, "out_of_plane_m");
  checkCount(l.initial.longitudinal_rate, t.n_longitudinal, "longitudinal_rate_m_s");
  checkCount(l.initial.in_plane_rate, t.n_in_plane, "in_plane_rate_m_s");
  checkCount(l.initial.out_of_plane_rate, t.n_out_of_plane, "out_of_plane_rate_m_s");
  if (l.initial.principal_axes)
    throw SpecError(linkKey(l, "initial.principal_axes"),
                    "a tether has no principal axes (only a rigid body's attitude starts there)");
  if (l.initial.yaw != 0.0)
    throw SpecError(
        linkKey(l, "initial.yaw_deg"),
        "a tether has no yaw coordinate (its spin is a gauge); give yaw_rate_deg_s for a whirl");
}

// A controlled attachment (theory.md 5.4): on a rigid parent, from a constant nominal offset,
// with a positive servo and limits, a finite stroke and finite gains.
void validateOffsetControl(const LinkSpec& l, bool rigid_parent) {
  const OffsetControlSpec& oc = l.offset_control;
  if (!oc.enabled) return;
  const std::string key = linkKey(l, "attachment.control");
  if (!rigid_parent)
    throw SpecError(key, "only an attachment on a rigid body can be moved by a drive");
  if (!l.attachment.isConstant())
    throw SpecError(linkKey(l, "attachment"),
                    "a controlled attachment starts from a constant offset_m (its nominal d_0)");
  requireRange(oc.servo_time_constant, 0.0, limits::kMaxReelTime, key + ".servo_time_constant_s",
               "the servo time constant");
  requireRange(oc.max_rate, 0.0, limits::kMaxReelRate, key + ".max_rate_m_s",
               "the largest offset rate");
  requireRange(oc.max_accel, 0.0, limits::kMaxReelAccel, key + ".max_accel_m_s2",
               "the largest offset acceleration");
  if (!(oc.stroke.allFinite() && oc.stroke.minCoeff() >= 0.0 &&
        oc.stroke.maxCoeff() <= limits::kMaxLengthScale))
    throw SpecError(key + ".stroke_m", "the stroke must be in [0, 1e8] m on each axis");
  const LibrationOffsetLaw& g = oc.law.libration;
  if (oc.law.kind == OffsetLawKind::kLibrationPD)
    for (const auto& [v, name] :
         {std::pair{g.pitch_gain, "pitch_gain_m"},
          std::pair{g.pitch_rate_gain, "pitch_rate_gain_m"}, std::pair{g.roll_gain, "roll_gain_m"},
          std::pair{g.roll_rate_gain, "roll_rate_gain_m"}})
      if (!(std::abs(v) <= limits::kMaxLengthScale))
        throw SpecError(key + ".law." + name, "the gain must be finite, at most 1e8 m/rad");
}

void validateChain(const SystemSpec& spec, SpecPhase phase) {
  if (spec.links.empty()) throw SpecError("links", "the chain needs at least one link");
  if (spec.links.size() > static_cast<size_t>(limits::kMaxLinks))
    throw SpecError("links", "a chain has at most " + std::to_string(limits::kMaxLinks) + " links");
  std::set<std::string> names;
  for (size_t k = 0; k < spec.links.size(); ++k) {
    const LinkSpec& l = spec.links[k];
    if (l.name.empty())
      throw SpecError("links[" + std::to_string(k) + "].name", "every link needs a name");
    if (!names.insert(l.name).second) throw SpecError("links." + l.name, "link name used twice");
    const LinkKind expected = (k % 2 == 0) ? LinkKind::kRigid : LinkKind::kTether;
    if (l.kind != expected)
      throw SpecError(
          "links." + l.name,
          k == 0 ? "the first link must be a rigid body"
                 : std::string(
                       "links alternate rigid body, tether, rigid body, ...: this one must be a ") +
                       (expected == LinkKind::kRigid ? "rigid body" : "tether"));
    if (l.kind == LinkKind::kRigid) {
      validateRigid(l);
      validateBodyActuators(l);
    } else {
      validateTether(l, phase);
    }
    const ReelLawSpec& law = l.tether.reel.law;
    if (l.kind == LinkKind::kTether && law.kind == ReelLawKind::kLinearTension &&
        law.linear_tension.mass == 0.0 && k + 1 == spec.links.size())
      throw SpecError(linkKey(l, "tether.reel.law.mass_kg"),
                      "the tether has no body at its tip: give the law's reference mass");
    validateOffsetControl(l, k > 0 && spec.links[k - 1].kind == LinkKind::kRigid);
    if (k == 0 && !(l.attachment.isConstant() && l.attachment.x.minValue() == 0.0 &&
                    l.attachment.y.minValue() == 0.0 && l.attachment.z.minValue() == 0.0))
      throw SpecError(linkKey(l, "attachment"), "the first link has no parent to attach to");
    for (const Profile* p : {&l.attachment.x, &l.attachment.y, &l.attachment.z})
      if (!(std::abs(p->minValue()) <= limits::kMaxLengthScale &&
            std::abs(p->maxValue()) <= limits::kMaxLengthScale))
        throw SpecError(linkKey(l, "attachment"), "offsets must be finite, at most 1e8 m");
    if (k > 0 && spec.links[k - 1].kind == LinkKind::kTether) {
      const VectorProfile& a = l.attachment;
      if (!a.isConstant() || a.x.minValue() != 0.0 || a.y.minValue() != 0.0 ||
          a.z.minValue() != 0.0)
        throw SpecError(linkKey(l, "attachment.offset_m"),
                        "a body hangs from the tether tip (offset 0); put the lever arm in its "
                        "rigid.center_of_mass_m instead");
    }
  }
}

void validateOrbit(const OrbitSpec& o) {
  requireRange(o.mu, 0.0, limits::kMaxMu, "orbit.mu_m3_s2", "the gravitational parameter");
  if (!(o.semi_major_axis > kEarthRadius * 0.5))
    throw SpecError("orbit.semi_major_axis_km", "orbit is too small");
  if (!(o.semi_major_axis <= limits::kMaxSemiMajorAxis))
    throw SpecError("orbit.semi_major_axis_km", "the semi-major axis must be at most 1e9 km");
  for (const auto& [angle, key] :
       {std::pair{o.inclination, "orbit.inclination_deg"}, std::pair{o.raan, "orbit.raan_deg"},
        std::pair{o.arg_perigee, "orbit.arg_perigee_deg"},
        std::pair{o.true_anomaly, "orbit.true_anomaly_deg"}})
    if (!(std::abs(angle) <= 4 * kPi)) throw SpecError(key, "must be in [-720, 720] deg");
  if (!(o.eccentricity >= 0.0 && o.eccentricity < 1.0))
    throw SpecError("orbit.eccentricity", "must be in [0, 1)");
  if (o.semi_major_axis * (1.0 - o.eccentricity) < kEarthRadius)
    throw SpecError("orbit", "perigee is below Earth's surface");
}

void validateEnvironment(const EnvironmentSpec& e) {
  if (!e.enabled) return;
  double jd = 0.0;
  if (!parseEpoch(e.epoch, jd))
    throw SpecError("environment.epoch",
                    "must be a UTC date and time YYYY-MM-DDThh:mm:ss[.fff]Z between 1900 and "
                    "2100, got '" +
                        e.epoch + "'");
  if (e.gravity == GravityModel::kZonal && !(e.zonal_degree >= 2 && e.zonal_degree <= 4))
    throw SpecError("environment.gravity.degree",
                    "the zonal model has the degrees 2, 3 or 4 (J2 to J4), got " +
                        std::to_string(e.zonal_degree));
  if (const IonosphereSpec& io = e.ionosphere; io.model != IonosphereModel::kNone) {
    const bool chapman = io.model == IonosphereModel::kChapman;
    requireRange(
        io.density, 0.0, 1e14,
        chapman ? "environment.ionosphere.peak_density_m3" : "environment.ionosphere.density_m3",
        "the electron density [1/m^3]");
    if (chapman) {
      requireRange(io.peak_altitude / 1e3, 50.0, 2000.0, "environment.ionosphere.peak_altitude_km",
                   "the peak's altitude [km]");
      requireRange(io.scale_height / 1e3, 1.0, 1000.0, "environment.ionosphere.scale_height_km",
                   "the scale height [km]");
      if (!(io.night_fraction >= 0.0 && io.night_fraction <= 1.0))
        throw SpecError("environment.ionosphere.night_fraction", "must be in [0, 1]");
    }
  }
  const AtmosphereSpec& a = e.atmosphere;
  if (a.model == AtmosphereModel::kExponential) {
    requireRange(a.reference_density, 0.0, 1e3, "environment.atmosphere.density_kg_m3",
                 "the reference density [kg/m^3]");
    requireRange(a.scale_height, 0.0, 1e7, "environment.atmosphere.scale_height_km",
                 "the scale height [m]");
    if (!(std::abs(a.reference_altitude) <= 1e8))
      throw SpecError("environment.atmosphere.altitude_km", "must be finite, at most 1e5 km");
  }
  if (a.model == AtmosphereModel::kHarrisPriester &&
      !(a.bulge_exponent >= 2.0 && a.bulge_exponent <= 6.0))
    throw SpecError("environment.atmosphere.bulge_exponent",
                    "must be in [2, 6] (2 for low inclinations, 6 for polar orbits)");
  if (a.model == AtmosphereModel::kNrlmsise00) {
    // (F10.7 has run from about 63 to 460 sfu since 1947; Ap is at most 400 by its definition)
    requireRange(a.f107, 0.0, 1000.0, "environment.atmosphere.f107",
                 "F10.7 [sfu, 1e-22 W m^-2 Hz^-1]");
    requireRange(a.f107a, 0.0, 1000.0, "environment.atmosphere.f107a",
                 "the 81-day mean of F10.7 [sfu]");
    if (!(a.ap >= 0.0 && a.ap <= 400.0))
      throw SpecError("environment.atmosphere.ap", "the daily Ap is between 0 and 400");
  }
  const MagneticFieldSpec& m = e.magnetic_field;
  if (m.model == MagneticFieldModel::kIgrf && !(m.degree >= 1 && m.degree <= kIgrfMaxDegree))
    throw SpecError(
        "environment.magnetic_field.degree",
        "IGRF-14 has the degrees 1 (the tilted dipole) to 13, got " + std::to_string(m.degree));
  if (m.model != MagneticFieldModel::kNone) {
    const double year = decimalYear(jd);
    if (!(year >= kIgrfFirstYear && year <= kIgrfLastYear)) {
      std::ostringstream msg;
      msg << "the magnetic field's IGRF-14 coefficients cover the epochs 1900.0 to 2030.0, got "
          << year;
      throw SpecError("environment.epoch", msg.str());
    }
  }
  if (!(e.tether_nodes == 0 ||
        (e.tether_nodes >= 2 && e.tether_nodes <= limits::kMaxEnvironmentNodes)))
    throw SpecError("environment.tether_nodes", "must be 0 (automatic) or 2 to " +
                                                    std::to_string(limits::kMaxEnvironmentNodes) +
                                                    ", got " + std::to_string(e.tether_nodes));
}

}  // namespace

void validateSpec(const SystemSpec& spec, SpecPhase phase) {
  validateChain(spec, phase);
  validateOrbit(spec.orbit);
  validateEnvironment(spec.environment);
  const bool field = spec.environment.enabled &&
                     spec.environment.magnetic_field.model != MagneticFieldModel::kNone;
  const bool air =
      spec.environment.enabled && spec.environment.atmosphere.model != AtmosphereModel::kNone;
  for (const LinkSpec& l : spec.links) {
    if (l.kind == LinkKind::kTether && l.tether.current.law != CurrentLaw::kNone && !field)
      throw SpecError(linkKey(l, "tether.current"),
                      "a current needs the geomagnetic field: environment.magnetic_field");
    if (l.kind == LinkKind::kTether && l.tether.current.law == CurrentLaw::kBare &&
        spec.environment.ionosphere.model == IonosphereModel::kNone)
      throw SpecError(linkKey(l, "tether.current.law"),
                      "a bare tether collects from the plasma: it needs environment.ionosphere");
    // (drag without air would be silently nothing)
    const bool rigid = l.kind == LinkKind::kRigid;
    const double cd = rigid ? l.rigid.drag_cd : l.tether.drag_cd;
    const double size = rigid ? l.rigid.drag_area : l.tether.drag_diameter;
    if ((cd > 0.0 || size > 0.0) && !air)
      throw SpecError(linkKey(l, rigid ? "rigid.drag" : "tether.drag"),
                      "drag needs an atmosphere: environment.atmosphere");
  }
}

}  // namespace tethys
