// The sections of a scenario file (docs/scenario.md): orbit, links, simulation.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "scenario/yaml_reader.hpp"
#include "tethys/errors.hpp"
#include "tethys/geometry.hpp"
#include "tethys/limits.hpp"

namespace tethys::detail {

namespace {

// The keys of a profile of one quantity (docs/scenario.md, "Profiles"): its constant value, a
// ramp's ends, a table's values, and the quantity's name.
struct ProfileKeys {
  const char* value;
  const char* from;
  const char* to;
  const char* values;
  const char* what;
};
constexpr ProfileKeys kLengthKeys{"length_m", "from_m", "to_m", "lengths_m", "length"};
constexpr ProfileKeys kWrapsKeys{"wraps", "from", "to", "wraps", "wraps"};
constexpr ProfileKeys kThrustKeys{"thrust_n", "from_n", "to_n", "thrusts_n", "thrust"};

Profile readProfile(Reader& r, const YAML::Node& n, const std::string& path,
                    const ProfileKeys& keys) {
  if (n.IsScalar()) return Profile::constant(r.number(n, path));
  r.allowKeys(
      n, path,
      {"profile", keys.value, keys.from, keys.to, "duration_s", "start_s", "times_s", keys.values});
  const std::string kind = n["profile"] ? r.text(n["profile"], path + ".profile") : "constant";
  try {
    if (kind == "constant") return Profile::constant(r.requiredNumber(n, path, keys.value));
    if (kind == "table") {
      const std::vector<double> t = r.list(r.required(n, path, "times_s"), path + ".times_s");
      const std::vector<double> v =
          r.list(r.required(n, path, keys.values), path + "." + keys.values);
      return Profile::table(t, v);
    }
    const double from = r.requiredNumber(n, path, keys.from);
    const double to = r.requiredNumber(n, path, keys.to);
    const double duration = r.requiredNumber(n, path, "duration_s");
    const double start = r.number(n, path, "start_s", 0.0);
    if (kind == "linear") return Profile::linear(from, to, duration, start);
    if (kind == "exponential") return Profile::exponential(from, to, duration, start);
    if (kind == "smooth") return Profile::smooth(from, to, duration, start);
  } catch (const SpecError& e) {  // the profile's own check, located at its key
    r.fail(n, path, e.message());
  }
  r.fail(n["profile"], path + ".profile",
         "unknown " + std::string(keys.what) + " profile '" + kind +
             "' (constant, linear, exponential, smooth, table)");
}

Profile readLengthProfile(Reader& r, const YAML::Node& n, const std::string& path) {
  return readProfile(r, n, path, kLengthKeys);
}

// A reel law (docs/scenario.md, theory.md 5.3): its gains are required, none has a default.
ReelLawSpec readReelLaw(Reader& r, const YAML::Node& n, const std::string& path, ReelMode mode) {
  ReelLawSpec law;
  const std::string type = r.text(r.required(n, path, "type"), path + ".type");
  if (type == "exponential_rate") {
    if (mode != ReelMode::kRate)
      r.fail(n["type"], path + ".type", "the exponential_rate law drives a reel in mode: rate");
    r.allowKeys(n, path,
                {"type", "rate_constant", "final_length_m", "pitch_gain", "pitch_rate_gain",
                 "sample_period_s"});
    law.kind = ReelLawKind::kExponentialRate;
    ExponentialRateLaw& e = law.exponential;
    e.rate_constant = r.requiredNumber(n, path, "rate_constant");
    e.final_length = r.requiredNumber(n, path, "final_length_m");
    e.pitch_gain = r.requiredNumber(n, path, "pitch_gain");
    e.pitch_rate_gain = r.requiredNumber(n, path, "pitch_rate_gain");
  } else if (type == "linear_tension") {
    if (mode != ReelMode::kTension)
      r.fail(n["type"], path + ".type", "the linear_tension law drives a reel in mode: tension");
    r.allowKeys(n, path,
                {"type", "commanded_length", "mass_kg", "length_gain", "rate_gain", "pitch_gain",
                 "sample_period_s"});
    law.kind = ReelLawKind::kLinearTension;
    LinearTensionLaw& t = law.linear_tension;
    t.commanded_length =
        readLengthProfile(r, r.required(n, path, "commanded_length"), path + ".commanded_length");
    t.mass = r.number(n, path, "mass_kg", 0.0);
    t.length_gain = r.requiredNumber(n, path, "length_gain");
    t.rate_gain = r.requiredNumber(n, path, "rate_gain");
    t.pitch_gain = r.requiredNumber(n, path, "pitch_gain");
  } else if (type == "tracking") {
    const bool tension = mode == ReelMode::kTension;
    std::vector<std::string> keys{"type", "reference", "length_gain", "integral_gain",
                                  "sample_period_s"};
    if (tension) keys.insert(keys.end(), {"rate_gain", "mass_kg"});
    r.allowKeys(n, path, keys);
    law.kind = ReelLawKind::kTracking;
    TrackingLaw& t = law.tracking;
    t.reference = readLengthProfile(r, r.required(n, path, "reference"), path + ".reference");
    t.length_gain = r.requiredNumber(n, path, "length_gain");
    t.integral_gain = r.number(n, path, "integral_gain", 0.0);  // (T 78a)
    if (tension) {
      t.rate_gain = r.requiredNumber(n, path, "rate_gain");
      t.mass = r.number(n, path, "mass_kg", 0.0);
    }
  } else {
    r.fail(n["type"], path + ".type",
           "unknown reel law '" + type + "' (exponential_rate, linear_tension, tracking)");
  }
  law.sample_period = r.number(n, path, "sample_period_s", 0.0);  // (T 78b)
  return law;
}

// A stationary spool's capstan brake (theory.md 5.7): its tension's terms, the wraps (a number
// or a profile), and the rise as it empties from its winding's radii or a table.
CapstanBrake readCapstan(Reader& r, const YAML::Node& n, const std::string& path) {
  r.allowKeys(n, path,
              {"unwinding_tension_n", "inertia_coefficient", "friction_coefficient", "wraps",
               "max_wraps", "core_radius_m", "outer_radius_m", "rise"});
  CapstanBrake c;
  c.unwinding_tension = r.requiredNumber(n, path, "unwinding_tension_n");
  c.inertia_coefficient = r.number(n, path, "inertia_coefficient", 0.0);
  c.friction_coefficient = r.requiredNumber(n, path, "friction_coefficient");
  c.wraps = readProfile(r, r.required(n, path, "wraps"), path + ".wraps", kWrapsKeys);
  c.max_wraps = r.number(n, path, "max_wraps", c.max_wraps);
  const bool radii = n["core_radius_m"] || n["outer_radius_m"];
  if (radii) {
    c.core_radius = r.requiredNumber(n, path, "core_radius_m");
    c.outer_radius = r.requiredNumber(n, path, "outer_radius_m");
  }
  if (const YAML::Node rise = r.optional(n, path, "rise")) {
    const std::string rp = path + ".rise";
    if (radii) r.fail(rise, rp, "the rise comes from the radii or from a table, not both");
    r.allowKeys(rise, rp, {"lengths_m", "factors"});
    c.rise_lengths = r.list(r.required(rise, rp, "lengths_m"), rp + ".lengths_m");
    c.rise_factors = r.list(r.required(rise, rp, "factors"), rp + ".factors");
    if (c.rise_lengths.size() != c.rise_factors.size() || c.rise_lengths.empty())
      r.fail(rise, rp, "needs one factor per length (at least one)");
  }
  return c;
}

// A tension reel's motor (reel.motor: theory.md 5.9, T 82); its radius is required.
ReelMotor readMotor(Reader& r, const YAML::Node& n, const std::string& path) {
  r.allowKeys(n, path,
              {"spool_radius_m", "max_torque_n_m", "max_power_w", "inertia_kgm2",
               "gear_viscous_n_m_s_per_rad", "gear_coulomb_n_m", "no_load_speed_rpm"});
  ReelMotor m;
  m.enabled = true;
  m.spool_radius = r.requiredNumber(n, path, "spool_radius_m");
  m.max_torque = r.number(n, path, "max_torque_n_m", m.max_torque);
  m.max_power = r.number(n, path, "max_power_w", m.max_power);
  m.inertia = r.number(n, path, "inertia_kgm2", m.inertia);
  m.gear_viscous = r.number(n, path, "gear_viscous_n_m_s_per_rad", m.gear_viscous);
  m.gear_coulomb = r.number(n, path, "gear_coulomb_n_m", m.gear_coulomb);
  if (const YAML::Node w = r.optional(n, path, "no_load_speed_rpm"))  // (T 82a)
    m.no_load_speed = r.number(w, path + ".no_load_speed_rpm") * 2.0 * kPi / 60.0;
  return m;
}

// A controlled reel: its mode, range, servo or brake, and law (theory.md 5.1-5.3). The keys of
// the other mode are refused, so that a limit never silently does nothing.
ReelSpec readReel(Reader& r, const YAML::Node& n, const std::string& path) {
  ReelSpec reel;
  const std::string mode = r.text(r.required(n, path, "mode"), path + ".mode");
  const std::vector<std::string> common{"mode", "max_length_m",  "min_length_m", "initial_rate_m_s",
                                        "law",  "actuator_lag_s"};
  std::vector<std::string> keys = common;
  if (mode == "rate") {
    reel.mode = ReelMode::kRate;
    for (const char* k : {"servo_time_constant_s", "max_rate_m_s", "max_accel_m_s2", "one_way"})
      keys.push_back(k);
    r.allowKeys(n, path, keys);
    reel.servo_time_constant = r.number(n, path, "servo_time_constant_s", reel.servo_time_constant);
    reel.max_rate = r.number(n, path, "max_rate_m_s", reel.max_rate);
    reel.max_accel = r.number(n, path, "max_accel_m_s2", reel.max_accel);
  } else if (mode == "tension") {
    reel.mode = ReelMode::kTension;
    for (const char* k : {"min_tension_n", "max_tension_n", "spool_mass_kg", "viscous_n_s_per_m",
                          "coulomb_n", "coulomb_speed_m_s", "brake", "static_friction_n", "one_way",
                          "capstan", "end_stiffness_n_per_m", "end_damping_n_s_per_m", "motor"})
      keys.push_back(k);
    r.allowKeys(n, path, keys);
    if (const YAML::Node b = r.optional(n, path, "brake"))
      reel.brake = r.choice<ReelBrake>(b, path + ".brake",
                                       {{"active", ReelBrake::kActive},
                                        {"passive", ReelBrake::kPassive},
                                        {"capstan", ReelBrake::kCapstan}});
    const YAML::Node capstan = r.optional(n, path, "capstan");
    if (reel.brake == ReelBrake::kCapstan) {
      if (!capstan)
        r.fail(n["brake"], path + ".capstan", "a capstan brake needs its capstan: keys");
      reel.capstan = readCapstan(r, capstan, path + ".capstan");
      for (const char* k : {"min_tension_n", "max_tension_n", "spool_mass_kg"})
        if (n[k])
          r.fail(n[k], path + "." + k,
                 "a stationary spool's capstan brake sets the tension itself (T 77): it has no " +
                     std::string(k));
    } else if (capstan) {
      r.fail(capstan, path + ".capstan", "capstan: belongs to a reel with brake: capstan");
    }
    if (n["static_friction_n"]) {  // (negative would mean unset: refused here)
      reel.static_friction = r.requiredNumber(n, path, "static_friction_n");
      if (!(reel.static_friction >= 0.0))
        r.fail(n["static_friction_n"], path + ".static_friction_n", "must not be negative");
    }
    reel.min_tension = r.number(n, path, "min_tension_n", reel.min_tension);
    reel.max_tension = r.number(n, path, "max_tension_n", reel.max_tension);
    reel.spool_mass = r.number(n, path, "spool_mass_kg", reel.spool_mass);
    reel.viscous = r.number(n, path, "viscous_n_s_per_m", reel.viscous);
    reel.coulomb = r.number(n, path, "coulomb_n", reel.coulomb);
    reel.coulomb_speed = r.number(n, path, "coulomb_speed_m_s", reel.coulomb_speed);
    reel.end_stiffness = r.number(n, path, "end_stiffness_n_per_m", reel.end_stiffness);
    reel.end_damping = r.number(n, path, "end_damping_n_s_per_m", reel.end_damping);
    if (const YAML::Node m = r.optional(n, path, "motor")) {  // (theory.md 5.9)
      for (const char* k : {"min_tension_n", "max_tension_n"})
        if (n[k])
          r.fail(n[k], path + "." + k,
                 "a motor's limits are its torque and power (T 82): it has no " + std::string(k));
      reel.motor = readMotor(r, m, path + ".motor");
    }

  } else {
    r.fail(n["mode"], path + ".mode", "unknown reel mode '" + mode + "' (rate, tension)");
  }
  reel.max_length = r.requiredNumber(n, path, "max_length_m");
  reel.min_length = r.number(n, path, "min_length_m", reel.min_length);
  reel.initial_rate = r.number(n, path, "initial_rate_m_s", reel.initial_rate);
  reel.actuator_lag = r.number(n, path, "actuator_lag_s", reel.actuator_lag);  // (T 78c)
  if (const YAML::Node o = r.optional(n, path, "one_way"))
    reel.one_way = r.boolean(o, path + ".one_way");
  if (reel.latches() && n["coulomb_speed_m_s"])
    r.fail(n["coulomb_speed_m_s"], path + ".coulomb_speed_m_s",
           "a reel that sticks and slips (a passive brake, static_friction_n, one_way) has an "
           "exact Coulomb friction: coulomb_speed_m_s smooths the friction of one that does not");
  if (const YAML::Node law = r.optional(n, path, "law"))
    reel.law = readReelLaw(r, law, path + ".law", reel.mode);
  return reel;
}

// A controlled attachment (attachment.control: theory.md 5.4); the law's gains are required.
OffsetControlSpec readOffsetControl(Reader& r, const YAML::Node& n, const std::string& path) {
  OffsetControlSpec oc;
  oc.enabled = true;
  r.allowKeys(n, path,
              {"servo_time_constant_s", "max_rate_m_s", "max_accel_m_s2", "stroke_m", "law"});
  oc.servo_time_constant = r.number(n, path, "servo_time_constant_s", oc.servo_time_constant);
  oc.max_rate = r.number(n, path, "max_rate_m_s", oc.max_rate);
  oc.max_accel = r.number(n, path, "max_accel_m_s2", oc.max_accel);
  oc.stroke = r.vec3(r.required(n, path, "stroke_m"), path + ".stroke_m");
  if (const YAML::Node law = r.optional(n, path, "law")) {
    const std::string lp = path + ".law";
    const std::string type = r.text(r.required(law, lp, "type"), lp + ".type");
    if (type != "libration_pd")
      r.fail(law["type"], lp + ".type", "unknown offset law '" + type + "' (libration_pd)");
    r.allowKeys(law, lp,
                {"type", "pitch_gain_m", "pitch_rate_gain_m", "roll_gain_m", "roll_rate_gain_m"});
    oc.law.kind = OffsetLawKind::kLibrationPD;
    LibrationOffsetLaw& g = oc.law.libration;
    g.pitch_gain = r.requiredNumber(law, lp, "pitch_gain_m");
    g.pitch_rate_gain = r.requiredNumber(law, lp, "pitch_rate_gain_m");
    g.roll_gain = r.requiredNumber(law, lp, "roll_gain_m");
    g.roll_rate_gain = r.requiredNumber(law, lp, "roll_rate_gain_m");
  }
  return oc;
}

VectorProfile readAttachment(Reader& r, const YAML::Node& n, const std::string& path) {
  r.allowKeys(n, path,
              {"profile", "offset_m", "mean_m", "amplitude_m", "frequency_hz", "phase_deg",
               "times_s", "offsets_m", "control"});
  const std::string kind = n["profile"] ? r.text(n["profile"], path + ".profile") : "constant";
  if (kind == "constant") {
    const YAML::Node o = r.optional(n, path, "offset_m");
    return VectorProfile::constant(o ? r.vec3(o, path + ".offset_m") : Vec3::Zero());
  }
  if (kind == "sinusoidal") {
    const Vec3 mean = r.vec3(r.required(n, path, "mean_m"), path + ".mean_m");
    const Vec3 amp = r.vec3(r.required(n, path, "amplitude_m"), path + ".amplitude_m");
    const double f = r.requiredNumber(n, path, "frequency_hz");
    const double ph = r.number(n, path, "phase_deg", 0.0) * kDegToRad;
    if (!(f >= 0.0)) r.fail(n["frequency_hz"], path + ".frequency_hz", "must not be negative");
    VectorProfile p;
    p.x = Profile::sinusoidal(mean.x(), amp.x(), f, ph);
    p.y = Profile::sinusoidal(mean.y(), amp.y(), f, ph);
    p.z = Profile::sinusoidal(mean.z(), amp.z(), f, ph);
    return p;
  }
  if (kind == "table") {
    const std::vector<double> t = r.list(r.required(n, path, "times_s"), path + ".times_s");
    const YAML::Node rows = r.required(n, path, "offsets_m");
    if (!rows.IsSequence() || rows.size() != t.size())
      r.fail(rows, path + ".offsets_m", "needs one [x, y, z] row per time");
    std::vector<double> x, y, z;
    for (const auto& row : rows) {
      const Vec3 v = r.vec3(row, path + ".offsets_m");
      x.push_back(v.x());
      y.push_back(v.y());
      z.push_back(v.z());
    }
    try {
      VectorProfile p;
      p.x = Profile::table(t, x);
      p.y = Profile::table(t, y);
      p.z = Profile::table(t, z);
      return p;
    } catch (const SpecError& e) {  // the profile's own check, located at its key
      r.fail(n, path, e.message());
    }
  }
  r.fail(n["profile"], path + ".profile",
         "unknown offset profile '" + kind + "' (constant, sinusoidal, table)");
}

void readInitial(Reader& r, const YAML::Node& n, const std::string& path, LinkInitial& ic) {
  if (n.IsScalar()) {  // `initial: equilibrium`: solved from the orbital frame's axes
    if (n.Scalar() != "equilibrium")
      r.fail(n, path, "expected a mapping of initial values, or 'equilibrium'");
    ic.equilibrium = true;
    return;
  }
  r.allowKeys(
      n, path,
      {"pitch_deg", "roll_deg", "yaw_deg", "pitch_rate_deg_s", "roll_rate_deg_s", "yaw_rate_deg_s",
       "longitudinal_m", "in_plane_m", "out_of_plane_m", "longitudinal_rate_m_s",
       "in_plane_rate_m_s", "out_of_plane_rate_m_s", "equilibrium", "principal_axes"});
  if (const YAML::Node eq = r.optional(n, path, "equilibrium"))
    ic.equilibrium = r.boolean(eq, path + ".equilibrium");
  if (const YAML::Node pa = r.optional(n, path, "principal_axes"))
    ic.principal_axes = r.boolean(pa, path + ".principal_axes");
  ic.pitch = r.number(n, path, "pitch_deg", 0.0) * kDegToRad;
  ic.roll = r.number(n, path, "roll_deg", 0.0) * kDegToRad;
  ic.yaw = r.number(n, path, "yaw_deg", 0.0) * kDegToRad;
  ic.pitch_rate = r.number(n, path, "pitch_rate_deg_s", 0.0) * kDegToRad;
  ic.roll_rate = r.number(n, path, "roll_rate_deg_s", 0.0) * kDegToRad;
  ic.yaw_rate = r.number(n, path, "yaw_rate_deg_s", 0.0) * kDegToRad;
  auto modes = [&](const char* key, std::vector<double>& v) {
    const YAML::Node m = r.optional(n, path, key);
    if (m) v = r.list(m, path + "." + key);
  };
  if (const YAML::Node lm = r.optional(n, path, "longitudinal_m");
      lm && lm.IsScalar() && lm.Scalar() == "equilibrium")
    ic.longitudinal_equilibrium = true;
  else
    modes("longitudinal_m", ic.longitudinal);
  modes("in_plane_m", ic.in_plane);
  modes("out_of_plane_m", ic.out_of_plane);
  modes("longitudinal_rate_m_s", ic.longitudinal_rate);
  modes("in_plane_rate_m_s", ic.in_plane_rate);
  modes("out_of_plane_rate_m_s", ic.out_of_plane_rate);
}

}  // namespace

// A number for all three body axes, or [x, y, z].
Vec3 perAxis(Reader& r, const YAML::Node& n, const std::string& key) {
  return n.IsScalar() ? Vec3::Constant(r.number(n, key)) : r.vec3(n, key);
}

// A body's thrusters (rigid.thrusters: theory.md 5.8), each a mapping with its name.
std::vector<ThrusterSpec> readThrusters(Reader& r, const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence())
    r.fail(n, path, "expected a list of thrusters, each {name, point_m, direction, thrust}");
  std::vector<ThrusterSpec> out;
  std::set<std::string> names;
  for (const YAML::Node& t : n) {
    if (!t.IsMap()) r.fail(t, path, "each thruster is a mapping with a name");
    const std::string name = r.text(r.required(t, path, "name"), path + ".name");
    if (!isSafeName(name, false))
      r.fail(t["name"], path + ".name",
             "a thruster name is 1 to 64 letters, digits, '_' or '-', starting with a letter or "
             "digit");
    if (!names.insert(name).second)
      r.fail(t["name"], path + "." + name, "thruster name used twice");
    const std::string p = path + "." + name;
    r.record(p, t);
    r.allowKeys(t, p,
                {"name", "point_m", "direction", "thrust", "max_thrust_n", "pulse_period_s",
                 "min_on_time_s"});
    ThrusterSpec th;
    th.name = name;
    th.point_B = r.vec3(r.required(t, p, "point_m"), p + ".point_m");
    th.direction_B = r.vec3(r.required(t, p, "direction"), p + ".direction");
    if (const YAML::Node f = r.optional(t, p, "thrust"))
      th.thrust = readProfile(r, f, p + ".thrust", kThrustKeys);
    th.max_thrust = r.number(t, p, "max_thrust_n", th.max_thrust);
    if (const YAML::Node pulse = r.optional(t, p, "pulse_period_s")) {  // (an on/off one, T 80a)
      th.pulse_period = r.number(pulse, p + ".pulse_period_s");
      if (!t["max_thrust_n"])
        r.fail(pulse, p + ".pulse_period_s",
               "an on/off thruster fires at its max_thrust_n: give it");
    }
    if (const YAML::Node on = r.optional(t, p, "min_on_time_s")) {
      if (!t["pulse_period_s"])
        r.fail(on, p + ".min_on_time_s",
               "min_on_time_s belongs to an on/off thruster (pulse_period_s)");
      th.min_on_time = r.number(on, p + ".min_on_time_s");
    }
    out.push_back(th);
  }
  return out;
}

// A body's attitude hold (rigid.attitude_hold: theory.md 5.8, T 81).
AttitudeHoldSpec readAttitudeHold(Reader& r, const YAML::Node& n, const std::string& path) {
  r.allowKeys(n, path,
              {"frame", "attitude_deg", "stiffness_n_m_per_rad", "damping_n_m_s_per_rad",
               "max_torque_n_m", "deadband_deg"});
  AttitudeHoldSpec h;
  h.enabled = true;
  if (const YAML::Node f = r.optional(n, path, "frame"))
    h.frame = r.choice<AttitudeFrame>(
        f, path + ".frame",
        {{"orbital", AttitudeFrame::kOrbital}, {"inertial", AttitudeFrame::kInertial}});
  if (const YAML::Node a = r.optional(n, path, "attitude_deg")) {
    const Vec3 deg = r.vec3(a, path + ".attitude_deg");  // (pitch, roll, yaw)
    h.pitch = deg[0] * kDegToRad;
    h.roll = deg[1] * kDegToRad;
    h.yaw = deg[2] * kDegToRad;
  }
  h.stiffness =
      perAxis(r, r.required(n, path, "stiffness_n_m_per_rad"), path + ".stiffness_n_m_per_rad");
  h.damping =
      perAxis(r, r.required(n, path, "damping_n_m_s_per_rad"), path + ".damping_n_m_s_per_rad");
  if (const YAML::Node m = r.optional(n, path, "max_torque_n_m"))
    h.max_torque = perAxis(r, m, path + ".max_torque_n_m");
  h.deadband = r.number(n, path, "deadband_deg", 0.0) * kDegToRad;
  return h;
}

LinkSpec readLink(Reader& r, const YAML::Node& n, size_t index, std::set<std::string>& names) {
  LinkSpec l;
  if (!n.IsMap())
    r.fail(n, "links", "each link is a mapping with a name and 'rigid:' or 'tether:'");
  const YAML::Node name = n["name"];
  if (!name) r.fail(n, "links[" + std::to_string(index) + "]", "missing required key 'name'");
  l.name = r.text(name, "links[" + std::to_string(index) + "].name");
  if (!isSafeName(l.name, false))
    r.fail(name, "links[" + std::to_string(index) + "].name",
           "a link name is 1 to 64 letters, digits, '_' or '-', starting with a letter or digit");
  if (!names.insert(l.name).second) r.fail(name, "links." + l.name, "link name used twice");
  const std::string path = "links." + l.name;
  r.allowKeys(n, path, {"name", "rigid", "tether", "attachment", "initial"});
  if (n["rigid"] && n["tether"])
    r.fail(n, path, "a link is either 'rigid:' or 'tether:', not both");
  if (const YAML::Node rg = r.optional(n, path, "rigid")) {
    l.kind = LinkKind::kRigid;
    const std::string p = path + ".rigid";
    r.allowKeys(
        rg, p,
        {"mass_kg", "inertia_kgm2", "center_of_mass_m", "drag", "thrusters", "attitude_hold"});
    l.rigid.mass = r.requiredNumber(rg, p, "mass_kg");
    l.rigid.inertia_cm = r.mat3(r.required(rg, p, "inertia_kgm2"), p + ".inertia_kgm2");
    if (const YAML::Node c = r.optional(rg, p, "center_of_mass_m"))
      l.rigid.center_of_mass = r.vec3(c, p + ".center_of_mass_m");
    if (const YAML::Node d = r.optional(rg, p, "drag")) {  // (theory.md 11.4)
      r.allowKeys(d, p + ".drag", {"cd", "area_m2"});
      l.rigid.drag_cd = r.requiredNumber(d, p + ".drag", "cd");
      l.rigid.drag_area = r.requiredNumber(d, p + ".drag", "area_m2");
    }
    if (const YAML::Node t = r.optional(rg, p, "thrusters"))  // (theory.md 5.8)
      l.rigid.thrusters = readThrusters(r, t, p + ".thrusters");
    if (const YAML::Node h = r.optional(rg, p, "attitude_hold"))
      l.rigid.attitude_hold = readAttitudeHold(r, h, p + ".attitude_hold");
  } else if (const YAML::Node tt = r.optional(n, path, "tether")) {
    l.kind = LinkKind::kTether;
    const std::string p = path + ".tether";
    r.allowKeys(tt, p,
                {"ea_n", "density_kg_per_m", "damping", "model", "beads", "modes", "length",
                 "tension_only", "reel", "drag", "current"});
    l.tether.ea = r.requiredNumber(tt, p, "ea_n");
    l.tether.density = r.requiredNumber(tt, p, "density_kg_per_m");
    l.tether.damping = r.number(tt, p, "damping", 0.0);
    // The tether's model (theory.md 15): its assumed modes (the default) or beads.
    const std::string model = tt["model"] ? r.text(tt["model"], p + ".model") : "modes";
    if (model != "modes" && model != "beads")
      r.fail(tt["model"], p + ".model", "unknown tether model '" + model + "' (modes, beads)");
    if (model == "beads") {
      l.tether.beads = r.integer(r.required(tt, p, "beads"), p + ".beads");
      if (l.tether.beads < 1)
        r.fail(tt["beads"], p + ".beads", "a bead tether has at least one bead");
      if (tt["modes"]) r.fail(tt["modes"], p + ".modes", "a bead tether has no assumed modes");
      l.tether.n_longitudinal = l.tether.n_in_plane = l.tether.n_out_of_plane = 0;
    } else if (tt["beads"]) {
      r.fail(tt["beads"], p + ".beads", "'beads' goes with 'model: beads'");
    }
    if (const YAML::Node m = r.optional(tt, p, "modes")) {
      r.allowKeys(m, p + ".modes", {"longitudinal", "in_plane", "out_of_plane"});
      auto count = [&](const char* key, int& dst) {
        if (const YAML::Node c = r.optional(m, p + ".modes", key))
          dst = r.integer(c, p + ".modes." + key);
      };
      count("longitudinal", l.tether.n_longitudinal);
      count("in_plane", l.tether.n_in_plane);
      count("out_of_plane", l.tether.n_out_of_plane);
    }
    l.tether.length = readLengthProfile(r, r.required(tt, p, "length"), p + ".length");
    if (const YAML::Node to = r.optional(tt, p, "tension_only"))
      l.tether.tension_only = r.boolean(to, p + ".tension_only");
    if (const YAML::Node reel = r.optional(tt, p, "reel"))
      l.tether.reel = readReel(r, reel, p + ".reel");
    if (const YAML::Node d = r.optional(tt, p, "drag")) {  // (theory.md 11.4)
      r.allowKeys(d, p + ".drag", {"cd", "diameter_m"});
      l.tether.drag_cd = r.requiredNumber(d, p + ".drag", "cd");
      l.tether.drag_diameter = r.requiredNumber(d, p + ".drag", "diameter_m");
    }
    if (const YAML::Node c = r.optional(tt, p, "current"))  // (theory.md 11.5)
      l.tether.current = readTetherCurrent(r, c, p + ".current");
  } else {
    r.fail(n, path, "missing 'rigid:' or 'tether:' (what kind of link is it?)");
  }
  if (const YAML::Node a = r.optional(n, path, "attachment")) {
    l.attachment = readAttachment(r, a, path + ".attachment");
    if (const YAML::Node c = r.optional(a, path + ".attachment", "control"))
      l.offset_control = readOffsetControl(r, c, path + ".attachment.control");
  }
  if (const YAML::Node ic = r.optional(n, path, "initial"))
    readInitial(r, ic, path + ".initial", l.initial);
  return l;
}

OrbitSpec readOrbit(Reader& r, const YAML::Node& n) {
  OrbitSpec o;
  r.allowKeys(n, "orbit",
              {"altitude_km", "semi_major_axis_km", "eccentricity", "inclination_deg", "raan_deg",
               "arg_perigee_deg", "true_anomaly_deg", "first_link", "mu_m3_s2"});
  if (n["altitude_km"] && n["semi_major_axis_km"])
    r.fail(n, "orbit", "give either altitude_km (circular) or semi_major_axis_km, not both");
  if (const YAML::Node a = r.optional(n, "orbit", "altitude_km")) {
    o.semi_major_axis = kEarthRadius + 1e3 * r.number(a, "orbit.altitude_km");
    if (n["eccentricity"])
      r.fail(n["eccentricity"], "orbit.eccentricity",
             "altitude_km describes a circular orbit; use semi_major_axis_km with an eccentricity");
    r.record("orbit.semi_major_axis_km", a);
  } else {
    o.semi_major_axis = 1e3 * r.requiredNumber(n, "orbit", "semi_major_axis_km");
  }
  o.eccentricity = r.number(n, "orbit", "eccentricity", 0.0);
  o.inclination = r.number(n, "orbit", "inclination_deg", 0.0) * kDegToRad;
  o.raan = r.number(n, "orbit", "raan_deg", 0.0) * kDegToRad;
  o.arg_perigee = r.number(n, "orbit", "arg_perigee_deg", 0.0) * kDegToRad;
  o.true_anomaly = r.number(n, "orbit", "true_anomaly_deg", 0.0) * kDegToRad;
  o.mu = r.number(n, "orbit", "mu_m3_s2", kEarthMu);
  if (const YAML::Node f = r.optional(n, "orbit", "first_link"))
    o.first_link = r.choice<FirstLinkMode>(
        f, "orbit.first_link",
        {{"pinned", FirstLinkMode::kPinned}, {"free", FirstLinkMode::kFree}});
  return o;
}

namespace {

// The geometry file's points per tether and spacing (docs/scenario.md, "Geometry"), refused if
// it would exceed limits::kMaxGeometryBytes.
void readGeometryOutput(Reader& r, const YAML::Node& n, const SystemSpec& system,
                        SimulationSpec& s) {
  if (const YAML::Node p = r.optional(n, "simulation", "geometry_points")) {
    const double v = r.number(p, "simulation.geometry_points");
    if (!(v == 0.0 || (v >= 2.0 && v <= 65.0 && v == std::floor(v))))
      r.fail(p, "simulation.geometry_points",
             "must be a whole number from 2 to 65 (points along each tether), or 0 for no "
             "geometry file");
    s.geometry_points = static_cast<int>(v);
  }
  const YAML::Node gi = r.optional(n, "simulation", "geometry_interval_s");
  if (gi) {
    const double v = r.number(gi, "simulation.geometry_interval_s");
    const double ratio = v / s.output_interval;
    if (!(ratio >= 1.0 && ratio <= static_cast<double>(limits::kMaxOutputRows) &&
          std::abs(ratio - std::round(ratio)) <= 1e-9 * ratio))
      r.fail(gi, "simulation.geometry_interval_s",
             "must be a whole multiple of output_interval_s (the geometry is recorded at output "
             "times)");
    s.geometry_stride = static_cast<long>(std::round(ratio));
  }
  if (s.geometry_points == 0) return;
  long bodies = 0, tethers = 0;
  for (const LinkSpec& l : system.links) ++(l.kind == LinkKind::kTether ? tethers : bodies);
  const double record_bytes =
      8.0 * static_cast<double>(GeometryLayout::recordSize(bodies, tethers, s.geometry_points));
  const double rows = std::floor(s.duration / s.output_interval) + 1;
  auto bytes = [&](long stride) { return (std::floor((rows - 1) / stride) + 1) * record_bytes; };
  if (!gi) {  // the default: every output time, or every k-th that keeps the file within 1 GiB
    while (bytes(s.geometry_stride) > static_cast<double>(limits::kDefaultGeometryBytes))
      s.geometry_stride *= 2;
    return;
  }
  if (bytes(s.geometry_stride) > static_cast<double>(limits::kMaxGeometryBytes)) {
    std::ostringstream msg;
    msg << "the geometry file would take " << bytes(s.geometry_stride) / (1 << 30)
        << " GiB; at most " << limits::kMaxGeometryBytes / (1 << 30)
        << " (raise geometry_interval_s, lower geometry_points, or 0 for none)";
    r.fail(gi, "simulation.geometry_interval_s", msg.str());
  }
}

}  // namespace

SimulationSpec readSimulation(Reader& r, const YAML::Node& n, const SystemSpec& system) {
  SimulationSpec s;
  const OrbitSpec& orbit = system.orbit;
  r.allowKeys(
      n, "simulation",
      {"duration_s", "duration_orbits", "output_interval_s", "integrator", "rebase_distance_m",
       "reentry_altitude_km", "geometry_points", "geometry_interval_s"});
  if (n["duration_s"] && n["duration_orbits"])
    r.fail(n, "simulation", "give duration_s or duration_orbits, not both");
  const double period = 2.0 * kPi * std::sqrt(std::pow(orbit.semi_major_axis, 3) / orbit.mu);
  // (yaml-cpp's Node::operator= assigns values, it does not rebind: keep one node per key.)
  const YAML::Node orbits = r.optional(n, "simulation", "duration_orbits");
  const YAML::Node seconds = r.optional(n, "simulation", "duration_s");
  YAML::Node dnode;
  if (orbits) {
    s.duration = r.number(orbits, "simulation.duration_orbits") * period;
    dnode.reset(orbits);
  } else if (seconds) {
    s.duration = r.number(seconds, "simulation.duration_s");
    dnode.reset(seconds);
  } else {
    r.fail(n, "simulation", "missing required key 'duration_s' or 'duration_orbits'");
  }
  if (!(s.duration > 0.0))
    r.fail(dnode, "simulation.duration", "the end time must be after the start (duration > 0)");
  if (!(s.duration <= limits::kMaxDuration))
    r.fail(dnode, "simulation.duration", "the duration is at most 1e10 s (317 years)");
  s.output_interval = r.number(n, "simulation", "output_interval_s", 10.0);
  if (!(s.output_interval > 0.0))
    r.fail(n["output_interval_s"], "simulation.output_interval_s", "must be positive");
  if (s.duration / s.output_interval > static_cast<double>(limits::kMaxOutputRows)) {
    std::ostringstream msg;
    msg << "the run would write " << s.duration / s.output_interval << " rows; at most "
        << limits::kMaxOutputRows << " (raise output_interval_s)";
    r.fail(n["output_interval_s"] ? n["output_interval_s"] : dnode, "simulation.output_interval_s",
           msg.str());
  }
  const auto samples = [&](const std::string& what, double T, const char* key) {
    if (!(T > 0.0 && s.duration / T > static_cast<double>(limits::kMaxOutputRows))) return;
    std::ostringstream msg;
    msg << what << " would be sampled " << s.duration / T << " times; at most "
        << limits::kMaxOutputRows << " (raise its " << key << ")";
    r.fail(dnode, "simulation.duration", msg.str());
  };
  for (const LinkSpec& l : system.links) {  // (the samples are stops: T 78b, T 80a)
    if (l.kind == LinkKind::kTether)
      samples("the reel law of '" + l.name + "'", l.tether.reel.law.sample_period,
              "sample_period_s");
    else
      for (const ThrusterSpec& th : l.rigid.thrusters)
        samples("thruster '" + th.name + "' of '" + l.name + "'", th.pulse_period,
                "pulse_period_s");
  }
  readGeometryOutput(r, n, system, s);
  // A free first link's reference orbit (theory.md 11.6): 0 never re-bases it.
  if (const YAML::Node rb = r.optional(n, "simulation", "rebase_distance_m")) {
    s.rebase_distance = r.number(rb, "simulation.rebase_distance_m");
    if (!(s.rebase_distance >= 0.0 && s.rebase_distance <= limits::kMaxLengthScale))
      r.fail(rb, "simulation.rebase_distance_m", "must be in [0, 1e8] m (0: never)");
  }
  // The altitude of the centre of mass at which the run ends as reentered: 0 never.
  if (const YAML::Node re = r.optional(n, "simulation", "reentry_altitude_km")) {
    s.reentry_altitude = r.number(re, "simulation.reentry_altitude_km") * 1e3;
    if (!(s.reentry_altitude >= 0.0 && s.reentry_altitude <= 1e7))
      r.fail(re, "simulation.reentry_altitude_km", "must be in [0, 10000] km (0: never)");
  }
  if (const YAML::Node ig = r.optional(n, "simulation", "integrator")) {
    r.allowKeys(ig, "simulation.integrator", {"method", "rtol", "atol", "max_steps"});
    if (const YAML::Node m = r.optional(ig, "simulation.integrator", "method"))
      s.method = r.choice<IntegratorMethod>(
          m, "simulation.integrator.method",
          {{integratorMethodName(IntegratorMethod::kExplicit), IntegratorMethod::kExplicit},
           {integratorMethodName(IntegratorMethod::kExplicitHigh), IntegratorMethod::kExplicitHigh},
           {integratorMethodName(IntegratorMethod::kImplicit), IntegratorMethod::kImplicit},
           {integratorMethodName(IntegratorMethod::kAuto), IntegratorMethod::kAuto}});
    s.rtol = r.number(ig, "simulation.integrator", "rtol", s.rtol);
    s.atol = r.number(ig, "simulation.integrator", "atol", s.atol);
    if (!(s.rtol >= limits::kMinTolerance && s.rtol < 1.0))
      r.fail(ig["rtol"], "simulation.integrator.rtol", "tolerance must be in [1e-15, 1)");
    if (!(s.atol >= limits::kMinTolerance && s.atol < 1.0))
      r.fail(ig["atol"], "simulation.integrator.atol", "tolerance must be in [1e-15, 1)");
    if (const YAML::Node ms = r.optional(ig, "simulation.integrator", "max_steps")) {
      const double v = r.number(ms, "simulation.integrator.max_steps");
      if (!(v >= 1.0 && v <= static_cast<double>(limits::kMaxSteps) && v == std::floor(v)))
        r.fail(ms, "simulation.integrator.max_steps", "must be a whole number in [1, 1e10]");
      s.max_steps = static_cast<long>(v);
    }
  }
  return s;
}

}  // namespace tethys::detail
