// SystemSpec -> Model: validation (validate.cpp), then units, frames, the links with their
// shared modal integrals, the deployers and the state layout.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "compile/compile.hpp"
#include "compile/link_kind.hpp"
#include "tethys/errors.hpp"
#include "tethys/model.hpp"

namespace tethys {

namespace {

RigidModel buildRigid(const RigidSpec& r) {
  RigidModel rm;
  rm.mass = r.mass;
  rm.first_moment_B = r.mass * r.center_of_mass;
  const Vec3& c = r.center_of_mass;
  rm.inertia_origin_B =
      r.inertia_cm + r.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  rm.drag_area_cd = r.drag_cd * r.drag_area;
  rm.thrusters = r.thrusters;
  for (ThrusterSpec& th : rm.thrusters) th.direction_B.normalize();  // (validated nonzero)
  rm.attitude_hold = r.attitude_hold;
  return rm;
}

// Modal integrals depend on the mode counts only: one copy per distinct count.
using ModalCache = std::map<std::array<int, 3>, std::shared_ptr<const ModalIntegrals>>;

TetherModel buildTether(const TetherSpec& t, double tip_mass, int environment_nodes,
                        ModalCache& modal_by_modes) {
  TetherModel tm;
  tm.ea = t.ea;
  tm.density = t.density;
  tm.damping = t.damping;
  tm.tension_only = t.tension_only;
  tm.length = t.length;
  tm.length0 = t.length(0.0).value;
  tm.tip_mass = tip_mass;
  tm.drag_diameter_cd = t.drag_cd * t.drag_diameter;
  tm.current = t.current;
  tm.reel = t.reel;
  if (const ReelMotor& motor = t.reel.motor; motor.enabled) {  // the spool's share (T 82)
    const double r = motor.spool_radius;
    tm.reel.spool_mass += motor.inertia / (r * r);
    tm.reel.viscous += motor.gear_viscous / (r * r);
    tm.reel.coulomb += motor.gear_coulomb / r;
  }
  // A latching reel starts stuck from rest, else slipping its way (theory.md 5.6).
  tm.latchAt(t.reel.initial_rate);
  const double law_mass = t.reel.law.kind == ReelLawKind::kTracking
                              ? t.reel.law.tracking.mass
                              : t.reel.law.linear_tension.mass;
  tm.law_mass = law_mass > 0.0 ? law_mass : tip_mass;  // T 24, T 78: the tip body by default
  if (t.beads > 0) {  // point masses, not modes: no modal integrals (theory.md 15)
    tm.beads = t.beads;
    tm.tension_only = true;
    return tm;
  }
  const std::array<int, 3> modes{t.n_longitudinal, t.n_in_plane, t.n_out_of_plane};
  auto& shared = modal_by_modes[modes];
  if (!shared)
    shared = std::make_shared<const ModalIntegrals>(
        computeModalIntegrals(modes[0], modes[1], modes[2], environment_nodes));
  tm.modal_integrals = shared;
  return tm;
}

// P: x along the reference orbit's position at t = 0, z along its normal (theory.md 1).
Mat3 eciFromP(const OrbitSpec& o) {
  Vec3 r_eci, v_eci;
  keplerToCartesian(o.mu, o.semi_major_axis, o.eccentricity, o.inclination, o.raan, o.arg_perigee,
                    o.true_anomaly, r_eci, v_eci);
  const Vec3 ex = r_eci.normalized(), ez = r_eci.cross(v_eci).normalized();
  Mat3 R;
  R.col(0) = ex;
  R.col(1) = ez.cross(ex);
  R.col(2) = ez;
  return R;
}

// The environment (theory.md 11.1): the epoch's sidereal angle, the Earth's pole in P.
EnvironmentModel buildEnvironment(const EnvironmentSpec& e, const OrbitSpec& o,
                                  const Mat3& eci_from_P) {
  EnvironmentModel env;
  env.enabled = e.enabled;
  env.mu = o.mu;
  if (!e.enabled) return env;
  parseEpoch(e.epoch, env.epoch_jd);  // (validated)
  env.gmst0 = greenwichMeanSiderealAngle(env.epoch_jd);
  env.pole_P = eci_from_P.transpose() * Vec3::UnitZ();
  env.zonal_degree = e.gravity == GravityModel::kZonal ? e.zonal_degree : 0;
  env.atmosphere = e.atmosphere;
  env.ionosphere = e.ionosphere;
  const MagneticFieldSpec& mf = e.magnetic_field;
  if (mf.model != MagneticFieldModel::kNone)
    env.magnetic = igrfField(decimalYear(env.epoch_jd), mf.degree,
                             mf.model == MagneticFieldModel::kAxialDipole);
  return env;
}

// Deployers: a tether whose length varies is reeled from the rigid body above it, which
// carries the stowed tether (docs/theory.md section 5).
void attachDeployers(const SystemSpec& spec, Model& model) {
  for (int k = 1; k < model.numLinks(); k += 2) {
    const TetherModel& tm = model.links[k].tether;
    if (tm.length.isConstant() && !tm.controlledReel()) continue;
    RigidModel& body = model.links[k - 1].rigid;
    Vec3 p, pd, pdd;
    model.links[k].attachment.evaluate(0.0, p, pd, pdd);
    body.deploys_tether = k;
    body.stow_point_B = p;
    const double l_max = tm.controlledReel() ? tm.reel.max_length : tm.length.maxValue();
    const double m_min = body.mass - tm.density * (l_max - tm.length0);
    if (!(m_min > 0.0))
      throw SpecError("links." + spec.links[k - 1].name + ".rigid.mass_kg",
                      "the deployer must hold the stowed tether: its mass would become " +
                          std::to_string(m_min) + " kg");
  }
}

// Whether the environment moves a pinned first link's root off the Kepler orbit: its forces on
// link 0 beyond the point mass's gravity (theory.md 11.7).
bool environmentPerturbsFirstLink(const Model& model) {
  return model.environment.hasZonal() || model.links[0].feelsDragOrLorentz(model.environment);
}

}  // namespace

namespace {

// A link kind's coordinates in the state (theory.md 1): attitude, angular rates, modal.
template <LinkKind>
struct LayoutKind;
template <>
struct LayoutKind<LinkKind::kRigid> {  // a quaternion and the body rates omega_B
  static int attitude(const LinkModel&) { return 4; }
  static int angularRates(const LinkModel&) { return 3; }
  static int modal(const LinkModel&) { return 0; }
  static int beads(const LinkModel&) { return 0; }
  static int chart(const LinkModel&) { return 0; }
};
template <>
struct LayoutKind<LinkKind::kTether> {  // pitch and roll, their rates, the assumed modes
  static int attitude(const LinkModel&) { return 2; }
  static int angularRates(const LinkModel&) { return 2; }
  static int modal(const LinkModel& lm) { return lm.tether.modal().nf(); }
  static int beads(const LinkModel&) { return 0; }
  static int chart(const LinkModel&) { return 3; }  // its chart's rotation vector (3.6)
};
template <>
struct LayoutKind<LinkKind::kBeads> {  // the beads' positions and velocities (theory.md 15)
  static int attitude(const LinkModel&) { return 0; }
  static int angularRates(const LinkModel&) { return 0; }
  static int modal(const LinkModel&) { return 0; }
  static int beads(const LinkModel& lm) { return 3 * lm.tether.beads; }
  static int chart(const LinkModel&) { return 0; }  // (no angles: no chart)
};

}  // namespace

void layOutState(Model& model) {
  // Positions of every link first, then velocities, link by link in chain order (theory.md 1).
  int next = 0;
  auto take = [&next](int size) {
    const StateSlice s{next, size};
    next += size;
    return s;
  };
  std::vector<int> rate_sizes(model.links.size());
  for (int k = 0; k < model.numLinks(); ++k) {
    LinkModel& lm = model.links[k];
    LinkLayout& L = lm.layout;
    const int start = next;
    // (a free root's position: link 0 of a free chain, a released body; theory.md 1, 7.4)
    L.root_position = take(lm.parent < 0 && !(k == 0 && model.pinned()) ? 3 : 0);
    detail::forKind<LayoutKind>(lm.kind, [&](auto kind) {
      L.attitude = take(kind.attitude(lm));
      L.modal = take(kind.modal(lm));
      L.bead_offset = take(kind.beads(lm));
      rate_sizes[k] = kind.angularRates(lm);
    });
    L.positions = {start, next - start};
    L.nv = 3 + rate_sizes[k] + L.modal.size + L.bead_offset.size;  // Ddot, then the rates
  }
  model.npos = next;
  for (int k = 0; k < model.numLinks(); ++k) {  // (the structure: theory.md 4.2, 7.4)
    LinkLayout& L = model.links[k].layout;
    const int parent = model.links[k].parent;
    L.has_child = k + 1 < model.numLinks() && model.links[k + 1].parent == k;
    L.coupled_to_parent =
        parent >= 0 && !model.links[parent].layout.hasRootState() && !L.hasRootState();
  }
  for (int k = 0; k < model.numLinks(); ++k) {
    LinkLayout& L = model.links[k].layout;
    const int start = next;
    L.root_velocity = take(L.root_position.size);
    L.angular_rate = take(rate_sizes[k]);
    L.modal_rate = take(L.modal.size);
    L.bead_velocity = take(L.bead_offset.size);
    L.velocities = {start, next - start};
  }
  model.nvel = next - model.npos;
  // Actuator states, link by link: a controlled reel's l and ldot, a controlled offset's d and
  // ddot.
  for (LinkModel& lm : model.links) {
    const bool reel = lm.controlledReel();
    lm.layout.reel_length = take(reel ? 1 : 0);
    lm.layout.reel_rate = take(reel ? 1 : 0);
    lm.layout.reel_integral = take(lm.tether.integratesError() ? 1 : 0);         // (T 78a)
    lm.layout.reel_held = take(lm.tether.sampledLaw() ? 1 : 0);                  // (T 78b)
    lm.layout.reel_lagged = take(lm.tether.lagsCommand() ? 1 : 0);               // (T 78c)
    lm.layout.pulse_end = take(lm.isTether() ? 0 : lm.rigid.pulsedThrusters());  // (T 80a)
    const int offset = lm.controlledOffset() ? 3 : 0;
    lm.layout.offset = take(offset);
    lm.layout.offset_rate = take(offset);
  }
  model.nact = next - model.npos - model.nvel;
  const bool perturbed_pin = model.pinned() && environmentPerturbsFirstLink(model);
  model.pinned_orbit.position = take(perturbed_pin ? 3 : 0);  // (theory.md 11.7)
  model.pinned_orbit.velocity = take(perturbed_pin ? 3 : 0);
  if (!model.pinned() || perturbed_pin) {  // the reference orbit's block (theory.md 11.6)
    ReferenceLayout& R = model.reference;
    R.position = take(3);
    R.velocity = take(3);
    R.epoch = take(1);
    R.energy_offset = take(1);
    R.angular_momentum_offset = take(3);
  }
  // Each part an event made: its own reference orbit (theory.md 7.4), without offsets.
  model.separated_roots.clear();
  const int part_references_start = next;
  for (int k = 1; k < model.numLinks(); ++k) {
    ReferenceLayout& R = model.links[k].layout.part_reference;
    R = ReferenceLayout{};
    if (model.links[k].parent >= 0) continue;
    model.separated_roots.push_back(k);
    R.position = take(3);
    R.velocity = take(3);
    R.epoch = take(1);
  }
  model.npart_references = next - part_references_start;
  // The tethers' charts (theory.md 3.6), last: constant between changes of chart.
  const int charts_start = next;
  for (LinkModel& lm : model.links)
    detail::forKind<LayoutKind>(lm.kind,
                                [&](auto kind) { lm.layout.chart = take(kind.chart(lm)); });
  model.ncharts = next - charts_start;
}

ProfileSample tetherLength(const LinkModel& lm, double t, const double* y, ProfileSide side) {
  const TetherModel& tm = lm.tether;
  if (!tm.controlledReel()) return tm.length(t, side);
  ProfileSample s;
  s.value = *lm.layout.reel_length.of(y);
  s.rate = *lm.layout.reel_rate.of(y);
  return s;
}

void attachmentAt(const LinkModel& lm, double t, const double* y, ProfileSide side, Vec3& d,
                  Vec3& ddot, Vec3& dddot) {
  if (!lm.controlledOffset()) return lm.attachment.evaluate(t, d, ddot, dddot, side);
  d = Vec3::Map(lm.layout.offset.of(y));
  ddot = Vec3::Map(lm.layout.offset_rate.of(y));
  dddot.setZero();
}

double tetherDampingFrequency(const TetherModel& t, double length) {
  if (t.tip_mass > 0.0) return std::sqrt(t.ea / (length * (t.tip_mass + t.density * length / 3.0)));
  return 0.5 * kPi * std::sqrt(t.ea / t.density) / length;
}

std::vector<double> Model::breakpoints() const {
  std::vector<double> all;
  for (const LinkModel& l : links) {
    for (double b : l.attachment.breakpoints()) all.push_back(b);
    if (!l.isTether()) {
      for (const ThrusterSpec& th : l.rigid.thrusters)  // (a schedule's steps, T 80)
        for (double b : th.thrust.breakpoints()) all.push_back(b);
      continue;
    }
    for (double b : l.tether.length.breakpoints()) all.push_back(b);
    if (l.tether.reel.law.kind == ReelLawKind::kTracking)  // (its reference's, T 78)
      for (double b : l.tether.reel.law.tracking.reference.breakpoints()) all.push_back(b);
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}

namespace {

Model compileAfter(const SystemSpec& spec, SpecPhase phase) {
  validateSpec(spec, phase);
  const OrbitSpec& o = spec.orbit;
  Model model;
  model.spec = std::make_shared<const SystemSpec>(spec);
  model.name = spec.name;
  model.first_link = o.first_link;
  model.orbit = KeplerOrbit(o.mu, o.semi_major_axis, o.eccentricity, o.true_anomaly);
  model.eci_from_P = eciFromP(o);
  model.environment = buildEnvironment(spec.environment, o, model.eci_from_P);
  const int n = static_cast<int>(spec.links.size());
  ModalCache modal_by_modes;
  for (int k = 0; k < n; ++k) {
    const LinkSpec& ls = spec.links[k];
    LinkModel lm;
    lm.name = ls.name;
    lm.kind = ls.kind;
    lm.parent = k - 1;
    lm.attachment = ls.attachment;
    lm.offset_control = ls.offset_control;
    lm.initial = ls.initial;
    if (ls.kind == LinkKind::kRigid) {
      lm.rigid = buildRigid(ls.rigid);
    } else {
      const double tip_mass = k + 1 < n ? spec.links[k + 1].rigid.mass : 0.0;
      lm.tether = buildTether(ls.tether, tip_mass, spec.environment.tether_nodes, modal_by_modes);
      if (ls.tether.beads > 0) lm.kind = LinkKind::kBeads;
    }
    model.links.push_back(std::move(lm));
  }
  attachDeployers(spec, model);
  layOutState(model);
  return model;
}

}  // namespace

Model compile(const SystemSpec& spec) {
  return compileAfter(spec, SpecPhase::kStart);
}

Model compileLaterPhase(const SystemSpec& spec) {
  return compileAfter(spec, SpecPhase::kLater);
}

MassesAround massesAround(const Model& model, int k) {
  MassesAround m;
  for (int j = 0; j < model.numLinks(); ++j)
    if (j != k) (j < k ? m.above : m.below) += model.links[j].initialMass();
  return m;
}

}  // namespace tethys
