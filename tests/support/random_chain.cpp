#include "random_chain.hpp"

#include "chain/passes.hpp"
#include "tethys/dynamics.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace tethys::testing {

static double uniform(std::mt19937& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

Mat3 randomInertia(std::mt19937& rng, double scale) {
  // Principal moments from positive "second moments" sx, sy, sz: I1 = sy + sz etc. always obey
  // the triangle inequality.
  const double sx = uniform(rng, 0.1, 1.0), sy = uniform(rng, 0.1, 1.0),
               sz = uniform(rng, 0.1, 1.0);
  const Vec3 principal(sy + sz, sx + sz, sx + sy);
  const Quat q = Quat::UnitRandom();
  const Mat3 R = q.toRotationMatrix();
  return scale * R * principal.asDiagonal() * R.transpose();
}

BareConductor bareTape() {
  BareConductor c;
  c.width = 0.02;
  c.thickness = 50e-6;
  c.conductivity = 3.5e7;
  c.contactor = ContactorEnd::kTip;
  c.contactor_drop = 20.0;
  c.ion_mass = 16.0 * kAtomicMass;
  return c;
}

IonosphereSpec chapmanIonosphere() {
  return {IonosphereModel::kChapman, 1e12, 300e3, 60e3, 0.1};
}

void withEveryEnvironmentModel(SystemSpec& spec) {
  EnvironmentSpec& e = spec.environment;
  e.enabled = true;
  e.epoch = "2026-06-21T06:00:00Z";
  e.gravity = GravityModel::kZonal;
  e.zonal_degree = 4;
  e.atmosphere.model = AtmosphereModel::kHarrisPriester;
  e.magnetic_field.model = MagneticFieldModel::kIgrf;
  e.magnetic_field.degree = kIgrfMaxDegree;
  e.ionosphere = chapmanIonosphere();
  int tethers = 0;
  for (LinkSpec& l : spec.links) {
    if (l.kind == LinkKind::kRigid) {
      l.rigid.drag_cd = 2.2;
      l.rigid.drag_area = 3.0;
      continue;
    }
    l.tether.drag_cd = 2.2;
    l.tether.drag_diameter = 2e-3;
    if (l.tether.beads > 0) continue;  // (no current along a bead tether: theory.md 15.6)
    TetherCurrentSpec& c = l.tether.current;
    if (tethers % 3 == 0) {
      c.law = CurrentLaw::kProfile;
      c.current = Profile::sinusoidal(1.0, 0.5, 1e-3, 0.3);
    } else if (tethers % 3 == 1) {
      c.law = CurrentLaw::kOhmic;
      c.resistance = 300.0;
      c.max_current = 3.0;
    } else {  // a bare tape, its contactor at the tip (theory.md 11.9)
      c.law = CurrentLaw::kBare;
      c.bare = bareTape();
    }
    ++tethers;
  }
}

void withBenchmarkEnvironment(SystemSpec& spec, int level) {
  spec.orbit.inclination = 0.9;
  EnvironmentSpec& e = spec.environment;
  if (level >= 1) {
    e.enabled = true;
    e.gravity = GravityModel::kZonal;
    e.zonal_degree = 4;
  }
  const bool msis = level == 6;  // (level 2 in NRLMSISE-00, no field)
  if (level >= 2) {
    e.atmosphere.model = msis ? AtmosphereModel::kNrlmsise00 : AtmosphereModel::kHarrisPriester;
    for (LinkSpec& l : spec.links) {
      l.rigid.drag_cd = l.tether.drag_cd = 2.2;
      l.rigid.drag_area = 2.0;
      l.tether.drag_diameter = 1e-3;
    }
  }
  if (level >= 3 && !msis) {
    e.epoch = "2026-06-21T06:00:00Z";
    e.magnetic_field.model = MagneticFieldModel::kIgrf;
    e.magnetic_field.degree = level == 4 ? kIgrfMaxDegree : 1;
    for (LinkSpec& l : spec.links) {
      l.tether.current.law = CurrentLaw::kProfile;
      l.tether.current.current = Profile::constant(1.0);
      if (level == 5) l.tether.current.libration_limit = {true, 0.3, 0.5};  // [rad] (T 83)
    }
  }
  if (level == 7) {  // bare tapes collecting from a Chapman ionosphere (theory.md 11.9)
    e.ionosphere = chapmanIonosphere();
    for (LinkSpec& l : spec.links) {
      TetherCurrentSpec& c = l.tether.current;
      c.law = CurrentLaw::kBare;
      c.bare = bareTape();
    }
  }
}

SystemSpec randomChain(std::mt19937& rng, const RandomChainOptions& opt) {
  SystemSpec s;
  s.name = "random";
  s.orbit.first_link = opt.pinned ? FirstLinkMode::kPinned : FirstLinkMode::kFree;
  s.orbit.semi_major_axis = kEarthRadius + 400e3;
  s.orbit.eccentricity = 0.05;
  for (int k = 0; k < opt.links; ++k) {
    LinkSpec l;
    l.name = "link" + std::to_string(k);
    if (k % 2 == 0) {
      l.kind = LinkKind::kRigid;
      l.rigid.mass = uniform(rng, 50.0, 2000.0);
      l.rigid.inertia_cm = randomInertia(rng, l.rigid.mass * uniform(rng, 0.5, 5.0));
      l.rigid.center_of_mass = drawVec3([&] { return uniform(rng, -2, 2); });
      if (k > 0) l.attachment = VectorProfile::constant(Vec3::Zero());
    } else {
      l.kind = LinkKind::kTether;
      TetherSpec& t = l.tether;
      t.ea = uniform(rng, 1e4, 1e5);
      t.density = uniform(rng, 0.005, 0.05);
      t.damping = uniform(rng, 0.0, 0.02);
      std::uniform_int_distribution<int> modes(0, opt.max_modes);
      t.n_longitudinal = modes(rng);
      t.n_in_plane = modes(rng);
      t.n_out_of_plane = modes(rng);
      if (opt.modes_each > 0) t.n_longitudinal = t.n_in_plane = t.n_out_of_plane = opt.modes_each;
      // Transverse modes need a longitudinal one (compile refuses the combination).
      if (t.n_in_plane + t.n_out_of_plane > 0) t.n_longitudinal = std::max(t.n_longitudinal, 1);
      const double l0 = uniform(rng, 50.0, 500.0);
      t.length = opt.time_varying ? Profile::smooth(l0, l0 * uniform(rng, 1.5, 3.0), 1000.0)
                                  : Profile::constant(l0);
      const Vec3 d = drawVec3([&] { return uniform(rng, -1, 1); });
      if (opt.time_varying) {
        l.attachment.x = Profile::sinusoidal(d.x(), 0.3, 0.01, 0.2);
        l.attachment.y = Profile::sinusoidal(d.y(), 0.2, 0.02, 1.0);
        l.attachment.z = Profile::constant(d.z());
      } else {
        l.attachment = VectorProfile::constant(d);
      }
    }
    s.links.push_back(l);
  }
  return s;
}

void withBeadTethers(SystemSpec& spec, std::mt19937& rng) {
  int tethers = 0;
  for (LinkSpec& l : spec.links) {
    if (l.kind != LinkKind::kTether || tethers++ % 2 != 0) continue;
    TetherSpec& t = l.tether;
    t.beads = std::uniform_int_distribution<int>(1, 8)(rng);
    t.n_longitudinal = t.n_in_plane = t.n_out_of_plane = 0;
    t.length = Profile::constant(t.length(0.0).value);
    t.tension_only = true;
  }
}

SystemSpec constantChain(std::mt19937& rng, int links, int modes) {
  RandomChainOptions opt;
  opt.links = links;
  opt.modes_each = modes;
  opt.time_varying = false;
  return randomChain(rng, opt);
}

SystemSpec benchmarkChain(int links, int modes) {
  std::mt19937 rng(42);
  RandomChainOptions opt;
  opt.links = links;
  opt.max_modes = 0;
  opt.modes_each = modes;
  return randomChain(rng, opt);
}

SystemSpec stiffChain(int links, int modes) {
  SystemSpec s;
  s.name = "stiff-chain";
  s.orbit.semi_major_axis = kEarthRadius + 400e3;
  s.orbit.first_link = FirstLinkMode::kPinned;
  for (int k = 0; k < links; ++k) {
    LinkSpec l;
    l.initial.roll = 0.5 * kDegToRad;
    if (k % 2 == 0) {
      l.name = "body" + std::to_string(k / 2);
      l.rigid.mass = 100.0;
      l.rigid.inertia_cm = Vec3(20.0, 30.0, 40.0).asDiagonal();
      l.initial.pitch = (1.0 + 0.1 * (k % 7)) * kDegToRad;
    } else {
      l.name = "tether" + std::to_string(k / 2);
      l.kind = LinkKind::kTether;
      TetherSpec& t = l.tether;
      t.ea = 20000.0;
      t.density = 0.005;
      t.damping = 0.01;
      t.n_longitudinal = t.n_in_plane = t.n_out_of_plane = modes;
      t.length = Profile::constant(1000.0);
      l.initial.pitch = (2.0 + 0.3 * (k % 5)) * kDegToRad;
      l.initial.in_plane.assign(modes, 0.0);
      l.initial.out_of_plane.assign(modes, 0.0);
      l.initial.in_plane[0] = 0.5 * (1 + k % 3);  // 5e-4 l (1 + k mod 3) [m]
      l.initial.out_of_plane[0] = -0.3;           // -3e-4 l [m]
      l.initial.longitudinal_equilibrium = true;
    }
    s.links.push_back(l);
  }
  return s;
}

SystemSpec oneReelChain(int links, int reel_mode) {
  SystemSpec spec = benchmarkChain(links, 1);
  TetherSpec& t = spec.links[1].tether;
  const double l0 = t.length(0.0).value;
  if (reel_mode == 0) {
    t.length = Profile::linear(l0, l0 + 1.0, 10.0);  // 0.1 m/s
    return spec;
  }
  t.length = Profile::constant(l0);
  t.reel.mode = reel_mode == 1 ? ReelMode::kRate : ReelMode::kTension;
  t.reel.initial_rate = 0.1;
  t.reel.max_length = l0 + 1.0;
  t.reel.min_length = 0.5 * l0;
  if (reel_mode == 2 || reel_mode == 6) {
    t.reel.law.kind = ReelLawKind::kLinearTension;
    t.reel.law.linear_tension = {Profile::constant(l0), 0.0, 4.0, 3.0, 1.0};
  }
  if (reel_mode >= 3 && reel_mode <= 5) {
    t.reel.law.kind = ReelLawKind::kTracking;
    t.reel.law.tracking.reference = Profile::constant(l0);
    t.reel.law.tracking.length_gain = 2.0;
    t.reel.law.tracking.rate_gain = 1.0;
  }
  if (reel_mode == 4) {  // (a stationary spool, T 77)
    t.reel.brake = ReelBrake::kCapstan;
    t.reel.min_tension = t.reel.max_tension = 0.0;
    t.reel.capstan.unwinding_tension = 0.05;
    t.reel.capstan.inertia_coefficient = 1.0;
    t.reel.capstan.friction_coefficient = 0.18;
    t.reel.capstan.core_radius = 0.05;
    t.reel.capstan.outer_radius = 0.2;
  }
  if (reel_mode == 5) {
    t.reel.law.tracking.integral_gain = 0.5;
    t.reel.actuator_lag = 5.0;
  }
  if (reel_mode == 6) {  // (T 82)
    t.reel.motor.enabled = true;
    t.reel.motor.spool_radius = 0.1;
    t.reel.motor.max_torque = 2.0;
    t.reel.motor.max_power = 50.0;
    t.reel.motor.inertia = 0.01;
  }
  return spec;
}

void withBodyActuators(SystemSpec& spec, int level) {
  for (LinkSpec& l : spec.links) {
    if (l.kind != LinkKind::kRigid || level < 1) continue;
    ThrusterSpec th;
    th.name = "throttled";
    th.point_B = Vec3(0.3, 0.2, 0.1);
    th.direction_B = Vec3(0.0, 1.0, 0.0);
    th.thrust = Profile::constant(0.1);
    th.max_thrust = 1.0;
    l.rigid.thrusters = {th};
    if (level >= 2) {
      AttitudeHoldSpec& h = l.rigid.attitude_hold;
      h.enabled = true;
      h.stiffness = Vec3::Constant(1.0);
      h.damping = Vec3::Constant(50.0);
      h.max_torque = Vec3::Constant(0.1);
    }
    if (level >= 3) {
      th.name = "pulsed";
      th.pulse_period = 10.0;
      th.min_on_time = 0.1;
      l.rigid.thrusters.push_back(th);
    }
  }
}

VecX randomState(const Model& model, std::mt19937& rng) {
  VecX y = VecX::Zero(model.stateSize());
  detail::writeInitialReference(model, y.data());  // (theory.md 11.6)
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& lm = model.links[k];
    const LinkLayout& L = lm.layout;
    double* p_root = L.root_position.of(y.data());
    double* v_root = L.root_velocity.of(y.data());
    for (int i = 0; i < L.root_position.size; ++i) {
      p_root[i] = uniform(rng, -10, 10);  // deviation from the reference orbit (Encke)
      v_root[i] = uniform(rng, -1, 1);
    }
    if (!L.reel_length.empty()) {  // a reel under rate control: at l(0), its initial rate
      *L.reel_length.of(y.data()) = lm.tether.length0;
      *L.reel_rate.of(y.data()) = lm.tether.reel.initial_rate;
    }
    double* p = L.coordinates().of(y.data());
    double* v = L.rates().of(y.data());
    if (lm.isBeads()) {  // along a random line, within 5 % of unstretched, some taut, some not
      const Vec3 e = drawVec3([&] { return uniform(rng, -1, 1); }).normalized();
      const double segment = lm.tether.length0 / lm.tether.beads;
      for (int j = 0; j < lm.tether.beads; ++j) {
        const Vec3 jitter = drawVec3([&] { return uniform(rng, -0.05, 0.05); });
        Vec3::Map(p + 3 * j) = ((j + 1) * e + jitter) * segment;
        Vec3::Map(v + 3 * j) = drawVec3([&] { return uniform(rng, -0.1, 0.1); });
      }
    } else if (lm.isTether()) {
      p[0] = uniform(rng, -kPi, kPi);
      p[1] = uniform(rng, -1.0, 1.0);
      v[0] = uniform(rng, -0.01, 0.01);
      v[1] = uniform(rng, -0.01, 0.01);
      for (int i = 2; i < L.coordinates().size; ++i) {
        p[i] = uniform(rng, -2.0, 2.0);
        v[i] = uniform(rng, -0.1, 0.1);
      }
    } else {
      const Quat q = Quat::UnitRandom();
      p[0] = q.w();
      p[1] = q.x();
      p[2] = q.y();
      p[3] = q.z();
      for (int i = 0; i < 3; ++i) v[i] = uniform(rng, -0.05, 0.05);
    }
  }
  return y;
}

}  // namespace tethys::testing
