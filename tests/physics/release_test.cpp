// A body released from its tether (docs/theory.md 7.4): the release moves nothing, so every
// invariant of the whole is kept and the parts' add up to it; the released body then flies the
// two-body orbit of its state at release, with the momentum exchange of the rotation it left
// (its velocity less the system's is omega x r); a run split across a release equals the
// unsplit run to the bit; releases that cannot be are refused before the run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "chain/workspace.hpp"
#include "integrate/events.hpp"
#include "integrate/model_changes.hpp"
#include "integrate/separation.hpp"
#include "tethys/environment.hpp"
#include "tethys/errors.hpp"
#include "tethys/invariants.hpp"
#include "tethys/modal_integrals.hpp"
#include "tethys/model.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

constexpr double kPitch = 10.0 * kPi / 180.0, kSpin = 0.5 * kPi / 180.0;  // [rad], [rad/s]

LinkSpec body(const std::string& name, double mass, double inertia) {
  LinkSpec b;
  b.name = name;
  b.rigid.mass = mass;
  b.rigid.inertia_cm = Vec3(inertia, 1.2 * inertia, 1.4 * inertia).asDiagonal();
  b.initial.pitch = kPitch;
  b.initial.pitch_rate = kSpin;
  return b;
}

LinkSpec tether(const std::string& name, double length, int modes) {
  LinkSpec t;
  t.name = name;
  t.kind = LinkKind::kTether;
  t.tether.ea = 1e5;
  t.tether.density = 2e-3;
  t.tether.n_longitudinal = t.tether.n_in_plane = t.tether.n_out_of_plane = modes;
  t.tether.length = Profile::constant(length);
  t.tether.tension_only = true;  // (a tether let go recoils: its stretch runs out, it goes slack)
  t.initial.pitch = kPitch;
  t.initial.pitch_rate = kSpin;
  t.initial.longitudinal_equilibrium = modes > 0;
  return t;
}

// A free hub with a tether spinning in the orbit plane at 0.5 deg/s relative to the orbital
// frame, 400 km up: a payload at the tip (two bodies), or a middle body and a tip below it.
SystemSpec spinning(int modes, bool three_bodies) {
  SystemSpec s;
  s.name = "spinning";
  s.orbit.first_link = FirstLinkMode::kFree;
  s.orbit.semi_major_axis = kEarthRadius + 400e3;
  s.links = {body("hub", 500.0, 100.0), tether("tether", 2000.0, modes),
             body("payload", 50.0, 2.0)};
  if (three_bodies) {
    s.links.push_back(tether("tail", 1000.0, modes));
    s.links.push_back(body("tip", 20.0, 1.0));
  }
  return s;
}

EventSpec releaseAt(const std::string& name, double t, const std::string& body_name) {
  EventSpec e;
  e.name = name;
  e.time = t;
  e.actions = {EventAction::release(body_name)};
  return e;
}

SimulationSpec settings(double duration, std::vector<EventSpec> events) {
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = 10.0;
  sim.rtol = sim.atol = 1e-11;
  sim.method = IntegratorMethod::kExplicit;
  sim.events = std::move(events);
  return sim;
}

struct Evaluated {
  explicit Evaluated(const Model& model, double t, const VecX& y) : ws(model) {
    computePositions(model, ws, t, y.data());
    computeVelocities(model, ws, y.data());
    inv = computeInvariants(model, ws);
  }
  Workspace ws;
  Invariants inv;
};

// The state a run reaches at t (its checkpoint's, at its end).
VecX stateAt(const Model& model, double t, double tolerance = 1e-11) {
  SimulationSpec sim = settings(t, {});
  sim.rtol = sim.atol = tolerance;
  const SimulationResult r = simulate(model, sim, initialState(model), {});
  EXPECT_TRUE(r.ok && r.checkpoint) << r.error;
  return r.checkpoint->y;
}

double relative(const Vec3& a, const Vec3& b) {
  return (a - b).norm() / b.norm();
}

// The middle body of three let go mid-swing: where everything is and how it moves stay as they
// were (the tethers flexible, stretched), so the whole's mass, momentum, angular momentum and
// energy are kept to rounding, and the two parts' add up to them.
TEST(Release, KeepsTheInvariantsAndTheyAddUpOverTheParts) {
  const Model before = compile(spinning(2, true));
  const double t = 240.0;
  const VecX y = stateAt(before, t);
  const Model after = detail::changedModel(before, EventAction::release("payload"), t);
  ASSERT_EQ(after.links[2].parent, -1);
  // (the payload's root, 3 + 3, and its part's reference orbit: r, v, epoch)
  ASSERT_EQ(after.stateSize(), before.stateSize() + 6 + 7);
  const VecX carried = detail::carriedState(before, after, t, y.data());
  const Evaluated b(before, t, y), a(after, t, carried);
  for (int k = 0; k < before.numLinks(); ++k) {
    const LinkCache &cb = b.ws.data().links[k], &ca = a.ws.data().links[k];
    EXPECT_LE((ca.D_rel - cb.D_rel).norm(), 1e-12 * cb.D_rel.norm() + 1e-15) << k;
    EXPECT_LE((ca.Ddot_rel - cb.Ddot_rel).norm(), 1e-12 * cb.Ddot_rel.norm() + 1e-15) << k;
    EXPECT_LE((ca.T - cb.T).norm(), 1e-15) << k;
  }
  EXPECT_EQ(a.inv.mass, b.inv.mass);
  EXPECT_LE(relative(a.inv.momentum, b.inv.momentum), 1e-15);
  EXPECT_LE(relative(a.inv.angular_momentum_deviation, b.inv.angular_momentum_deviation), 1e-12);
  const double scale = energyScale(b.inv.kinetic_relative, b.inv.energy_relative);
  EXPECT_LE(std::abs(a.inv.energy_deviation - b.inv.energy_deviation), 1e-12 * scale);
  // The parts: the hub with the tether (free end), the payload with the tail and the tip.
  const Invariants upper = partInvariants(after, a.ws, 0), lower = partInvariants(after, a.ws, 2);
  EXPECT_EQ(after.partEnd(0), 2);
  EXPECT_EQ(after.partEnd(2), 5);
  EXPECT_NEAR(upper.mass + lower.mass, a.inv.mass, 1e-12 * a.inv.mass);
  EXPECT_LE(relative(upper.momentum + lower.momentum, a.inv.momentum), 1e-14);
  EXPECT_LE(relative(upper.angular_momentum_deviation + lower.angular_momentum_deviation,
                     a.inv.angular_momentum_deviation),
            1e-12);
  EXPECT_LE(std::abs(upper.energy_deviation + lower.energy_deviation - a.inv.energy_deviation),
            1e-12 * scale);
  std::printf("release: energy kept to %.1e of its scale, angular momentum to %.1e\n",
              std::abs(a.inv.energy_deviation - b.inv.energy_deviation) / scale,
              relative(a.inv.angular_momentum_deviation, b.inv.angular_momentum_deviation));
}

// A rigid dumbbell's payload let go at 300 s: its momentum exchange is that of the rotation, its
// velocity less the system's omega x (r - r_cm) with omega the tether's inertial angular
// velocity (an inextensible line through the centre of mass), and from then on it flies the
// Kepler orbit of its position and velocity at release (a body of 2 kg m^2 feels its moments'
// force at 1e-15 of its weight).
TEST(Release, TheReleasedBodyFliesTheTwoBodyOrbitOfItsReleaseState) {
  const Model model = compile(spinning(0, false));
  const double t_e = 300.0, t_end = 2300.0;
  const SimulationSpec sim = settings(t_end, {releaseAt("let-go", t_e, "payload")});
  const SimulationResult r = simulate(model, sim, initialState(model), {});
  ASSERT_TRUE(r.ok && r.checkpoint) << r.error;
  ASSERT_EQ(r.events.size(), 1u);
  const FiredEvent& f = r.events[0];
  ASSERT_EQ(f.parts.size(), 2u);
  EXPECT_EQ(f.parts[1].root, "payload");
  EXPECT_EQ(f.parts[1].mass, 50.0);
  // The state at release, as the run had it: the state before, carried (the run's own
  // integration up to t_e, from the same start).
  const VecX y_e = stateAt(model, t_e);
  const Model released = detail::changedModel(model, EventAction::release("payload"), t_e);
  const Evaluated at_release(released, t_e, detail::carriedState(model, released, t_e, y_e.data()));
  const LinkCache& line = at_release.ws.data().links[1];
  const LinkCache& payload = at_release.ws.data().links[2];
  const Vec3 omega = line.T * line.omega_B;  // [rad/s] P axes
  const Vec3 dv = payload.Ddot - at_release.inv.v_cm;
  const Vec3 omega_cross_r = omega.cross(payload.D - at_release.inv.r_cm);
  EXPECT_LE(relative(dv, omega_cross_r), 1e-9)
      << dv.transpose() << " vs " << omega_cross_r.transpose();
  EXPECT_LE(relative(f.parts[1].velocity_change, omega_cross_r), 1e-9);
  // 2000 m x 504/554 from the centre of mass at n + 0.5 deg/s: about 18 m/s.
  EXPECT_GT(dv.norm(), 15.0);
  const KeplerOrbit orbit = KeplerOrbit::fromState(model.orbit.mu(), payload.D, payload.Ddot, t_e);
  const double a = orbit.semiMajorAxis(), e = orbit.eccentricity();
  EXPECT_NEAR(f.parts[1].perigee_radius, a * (1.0 - e), 1e-9 * a);
  EXPECT_NEAR(f.parts[1].apogee_radius, a * (1.0 + e), 1e-9 * a);
  EXPECT_NEAR(f.parts[1].period, orbit.period(), 1e-9 * orbit.period());
  // Where it is 2000 s later.
  const Model after = detail::replayChanges(model, r.checkpoint->changes);
  const Evaluated at_end(after, t_end, r.checkpoint->y);
  const OrbitState kepler = orbit.at(t_end);
  const LinkCache& flown = at_end.ws.data().links[2];
  EXPECT_LE((flown.D - kepler.r).norm(), 1e-9 * kepler.r.norm())
      << (flown.D - kepler.r).norm() << " m";
  EXPECT_LE((flown.Ddot - kepler.v).norm(), 1e-9 * kepler.v.norm());
  std::printf(
      "release from a %.2f m/s swing: delta-v %.4f m/s, omega x r to %.1e; 2000 s later %.2e m "
      "from its Kepler orbit (%.1e of r)\n",
      omega_cross_r.norm(), dv.norm(), relative(dv, omega_cross_r), (flown.D - kepler.r).norm(),
      (flown.D - kepler.r).norm() / kepler.r.norm());
}

// The same payload flown on for ten orbits, and a lone body of its kind flown as long from its
// own orbit: each strays from the Kepler orbit of its start by the integrator's error alone (the
// payload's moments' force is 1e-15 of its weight). A separated part has its own reference
// orbit, re-based on its centre of mass (theory.md 7.4, T 74), so the payload's Encke deviation
// stays within the re-basing distance, as the lone body's does, while its distance from the
// hub's part grows to 10^3 km: the error is relative to the deviation, not to that distance.
// Measured with this test before the parts had their own references (one reference, re-based on
// the whole's centre of mass): the payload was 1.35e-4 m off (now 4.9e-8 m; the lone body
// 5.3e-7 m), and the same run taken to thirty orbits stopped at 21.7 at a false reentry, the
// whole's centre of mass (a point between parts thousands of km apart) below 100 km; reentry is
// now each part's.
TEST(Release, TheReleasedBodyKeepsToItsOrbitAsALoneBodyDoes) {
  const Model model = compile(spinning(0, false));
  const double t_e = 300.0, t_end = t_e + 10.0 * model.orbit.period();
  const double tolerance = 1e-9;  // (the default rtol and atol)
  SimulationSpec sim = settings(t_end, {releaseAt("let-go", t_e, "payload")});
  sim.rtol = sim.atol = tolerance;
  const SimulationResult r = simulate(model, sim, initialState(model), {});
  ASSERT_TRUE(r.ok && r.checkpoint && !r.reentered) << r.error;
  const VecX y_e = stateAt(model, t_e, tolerance);
  const Model released = detail::changedModel(model, EventAction::release("payload"), t_e);
  const Evaluated at_release(released, t_e, detail::carriedState(model, released, t_e, y_e.data()));
  const LinkCache& start = at_release.ws.data().links[2];
  const KeplerOrbit orbit = KeplerOrbit::fromState(model.orbit.mu(), start.D, start.Ddot, t_e);
  const Model after = detail::replayChanges(model, r.checkpoint->changes);
  const Evaluated at_end(after, t_end, r.checkpoint->y);
  const double released_error = (at_end.ws.data().links[2].D - orbit.at(t_end).r).norm();
  const double apart = (at_end.ws.data().links[2].D - at_end.ws.data().links[0].D).norm();
  // The lone body: the payload alone on the system's orbit, flown as long.
  SystemSpec lone_spec = spinning(0, false);
  lone_spec.links = {body("payload", 50.0, 2.0)};
  const Model lone = compile(lone_spec);
  SimulationSpec lone_sim = settings(t_end - t_e, {});
  lone_sim.rtol = lone_sim.atol = tolerance;
  const SimulationResult lr = simulate(lone, lone_sim, initialState(lone), {});
  ASSERT_TRUE(lr.ok && lr.checkpoint) << lr.error;
  const Evaluated lone_end(lone, t_end - t_e, lr.checkpoint->y);
  const double lone_error = (lone_end.ws.data().links[0].D - lone.orbit.at(t_end - t_e).r).norm();
  std::printf(
      "ten orbits after the release, %.0f km from the hub: the payload %.2e m from its Kepler "
      "orbit, a lone body %.2e m; %ld re-basings\n",
      apart / 1e3, released_error, lone_error, r.rebases);
  EXPECT_GT(apart, 1000e3);
  EXPECT_LE(released_error, lone_error);
}

// The time after t0 at which a Kepler orbit's radius first falls to r on its way to perigee
// (Kepler's equation from the true anomaly; the orbit's elements from its state at t0).
double descendsTo(double mu, const Vec3& r0, const Vec3& v0, double t0, double r) {
  const KeplerOrbit o = KeplerOrbit::fromState(mu, r0, v0, t0);
  const double a = o.semiMajorAxis(), e = o.eccentricity(), n = o.meanMotion();
  const auto meanAnomaly = [e](double nu) {
    const double E = 2.0 * std::atan(std::sqrt((1.0 - e) / (1.0 + e)) * std::tan(0.5 * nu));
    return E - e * std::sin(E);
  };
  const double nu_r = 2.0 * kPi - std::acos((a * (1.0 - e * e) / r - 1.0) / e);  // (descending)
  double dM = meanAnomaly(nu_r) - meanAnomaly(o.trueAnomaly0());
  while (dM < 0.0) dM += 2.0 * kPi;
  return t0 + dM / n;
}

// Reentry is each part's (theory.md 7.4): the payload let go lowers its perigee, and a reentry
// altitude between the two parts' perigees ends the run when the payload's orbit comes down to
// it, at the time Kepler's equation gives for its release state (to the integrator's error: the
// crossing is located to 1e-9 s on the dense output), with the payload named.
TEST(Release, AReentryIsThePartsThatComesDown) {
  const Model model = compile(spinning(0, false));
  const double t_e = 300.0;
  const VecX y_e = stateAt(model, t_e, 1e-11);
  const Model released = detail::changedModel(model, EventAction::release("payload"), t_e);
  const VecX carried = detail::carriedState(model, released, t_e, y_e.data());
  const std::vector<FiredEvent::PartOrbit> parts =
      detail::partOrbits(released, t_e, carried.data());
  ASSERT_EQ(parts.size(), 2u);
  const double h = 0.5 * (parts[0].perigee_radius + parts[1].perigee_radius) - kEarthRadius;
  ASSERT_LT(parts[1].perigee_radius, parts[0].perigee_radius - 10e3);  // (the payload's lower)
  SimulationSpec sim = settings(2.0 * model.orbit.period(), {releaseAt("let-go", t_e, "payload")});
  sim.reentry_altitude = h;
  const SimulationResult r = simulate(model, sim, initialState(model), {});
  ASSERT_TRUE(r.ok && r.reentered) << r.error;
  EXPECT_EQ(r.reentry_part, "payload");
  EXPECT_NEAR(r.reentry_altitude, h, 1e-6);
  const Evaluated at_release(released, t_e, carried);
  const LinkCache& payload = at_release.ws.data().links[2];
  const double t_kepler =
      descendsTo(model.orbit.mu(), payload.D, payload.Ddot, t_e, kEarthRadius + h);
  std::printf(
      "perigees %.1f km (hub's part), %.1f km (payload); the payload comes down to %.1f km at "
      "%.6f s, Kepler's equation %.6f s (%.1e s)\n",
      (parts[0].perigee_radius - kEarthRadius) / 1e3,
      (parts[1].perigee_radius - kEarthRadius) / 1e3, h / 1e3, r.reentry_time, t_kepler,
      r.reentry_time - t_kepler);
  EXPECT_NEAR(r.reentry_time, t_kepler, 1e-6);
}

// The rows of a run, as the command line writes them (the table planned with the events).
std::vector<double> rowsOf(const Model& model, const SimulationSpec& sim, const RunCheckpoint* from,
                           SimulationResult* result = nullptr) {
  const OutputTable table(model, sim.events);
  auto current = std::make_shared<const Model>(model);
  if (from) current = std::make_shared<const Model>(detail::replayChanges(model, from->changes));
  auto ws = std::make_shared<Workspace>(*current);
  std::vector<double> rows, row;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    table.row(*current, *ws, t, y, row);
    rows.insert(rows.end(), row.begin(), row.end());
    return true;
  };
  cb.model_changed = [&](const ModelChange& change) {
    current = std::make_shared<const Model>(*change.model);
    ws = std::make_shared<Workspace>(*current);
  };
  SimulationResult r =
      from ? simulate(model, sim, *from, cb) : simulate(model, sim, initialState(model), cb);
  EXPECT_TRUE(r.ok) << r.error;
  if (result) *result = std::move(r);
  return rows;
}

// A run split at 500 s, 200 s after a release, and one split before it, equal the unsplit run
// to the bit (theory.md 7.2: the saved changes are replayed, the state is of the released model).
// (At the default tolerances: the bits do not depend on them, and the sanitizers' build runs it.)
TEST(Release, ARunSplitAcrossAReleaseEqualsTheUnsplitRun) {
  const Model model = compile(spinning(1, false));
  const std::vector<EventSpec> events = {releaseAt("let-go", 300.0, "payload")};
  auto at = [&](double duration) {
    SimulationSpec sim = settings(duration, events);
    sim.rtol = sim.atol = 1e-9;
    return sim;
  };
  const std::vector<double> whole = rowsOf(model, at(800.0), nullptr);
  for (double split : {500.0, 250.0}) {
    const SimulationSpec first = at(split);
    const SimulationResult r = simulate(model, first, initialState(model), {});
    ASSERT_TRUE(r.ok && r.checkpoint) << r.error;
    std::vector<double> rows = rowsOf(model, first, nullptr);
    const std::vector<double> rest = rowsOf(model, at(800.0), &*r.checkpoint);
    const size_t ncol = OutputTable(model, events).columns().size();
    rows.insert(rows.end(), rest.begin() + ncol, rest.end());  // (its first row: the saved end's)
    ASSERT_EQ(rows.size(), whole.size()) << split;
    for (size_t i = 0; i < rows.size(); ++i)
      if (!(std::isnan(rows[i]) && std::isnan(whole[i])))
        ASSERT_EQ(rows[i], whole[i]) << "split at " << split << ", entry " << i;
  }
}

// A free hub deploying a heavy tether (0.1 kg/m) at 1 m/s from 100 m, a 100 kg body at its tip;
// its modes: none, or one longitudinal.
Model deploying(int longitudinal) {
  SystemSpec s = spinning(0, false);
  for (LinkSpec& l : s.links) l.initial = {};
  LinkSpec& t = s.links[1];
  t.tether.density = 0.1;
  t.tether.n_longitudinal = longitudinal;
  t.tether.length = Profile::linear(100.0, 1100.0, 1000.0);
  t.initial.longitudinal_equilibrium = longitudinal > 0;
  s.links[2].rigid.mass = 100.0;
  return compile(s);
}

// A deploying tether cut at its root (theory.md 7.4): the length stops, and the piece (the tether
// and its tip body) keeps the model's momentum and angular momentum, its free root's motion among
// its coordinates. Its material moves at ldot along the line (T 3: s = i with no modes, and
// linear in xi with one longitudinal mode, U_1 = xi): its coordinates hold that flow exactly, so
// nothing is lost, the tip body flies on as it moved, and the cut end moves as the material left
// the deployer, D' = Ddot + ldot T i.
TEST(Cut, AtTheRootKeepsTheMomentaAndTheFlowOfTheLine) {
  for (int longitudinal : {0, 1}) {
    const Model before = deploying(longitudinal);
    const double t = 300.0, ldot = 1.0;
    const VecX y = stateAt(before, t);
    const Model after = detail::changedModel(before, EventAction::cut("tether", 0.0), t);
    ASSERT_EQ(after.links[1].parent, -1);
    EXPECT_FALSE(after.hasChild(0));
    double lost = 0.0;
    Vec3 turned;
    const VecX y_after = detail::separatedState(before, after, t, y.data(), lost, turned);
    EXPECT_EQ(turned, Vec3::Zero());
    const Evaluated b(before, t, y), a(after, t, y_after);
    EXPECT_EQ(a.ws.data().links[1].tether.ldot, 0.0);
    EXPECT_EQ(a.inv.mass, b.inv.mass);
    EXPECT_LE(relative(a.inv.momentum, b.inv.momentum), 1e-14) << longitudinal;
    // (H about Earth's centre moves 40 kg m/s of the flow's momentum at 6.7e6 m: its rounding)
    const double rod = before.links[1].tether.density * 400.0, body_mass = 100.0;
    const double moved = b.inv.r_cm.norm() * rod * ldot;  // [kg m^2/s]
    EXPECT_LE((a.inv.angular_momentum_deviation - b.inv.angular_momentum_deviation).norm(),
              1e-15 * moved)
        << longitudinal;
    const double flow_energy = 0.5 * (rod + body_mass) * ldot * ldot;
    EXPECT_LE(std::abs(lost), 1e-9 * flow_energy) << longitudinal;
    const LinkCache &root_b = b.ws.data().links[1], &root_a = a.ws.data().links[1];
    EXPECT_EQ(a.ws.data().links[0].Ddot, b.ws.data().links[0].Ddot);  // (the hub: untouched)
    EXPECT_LE((a.ws.data().links[2].Ddot - b.ws.data().links[2].Ddot).norm(), 1e-12 * ldot);
    if (longitudinal == 0)  // (with the mode the exit's flow is 1 + delta / l times ldot)
      EXPECT_LE((root_a.Ddot - (root_b.Ddot + ldot * root_b.T.col(0))).norm(), 1e-12 * ldot);
    std::printf(
        "cut at the root of a line paid out at 1 m/s (%d longitudinal modes): energy %.3g J "
        "of the flow's %.3g J\n",
        longitudinal, lost, flow_energy);
  }
  // And the run goes on, both parts in flight.
  const Model model = deploying(1);
  SimulationSpec sim = settings(900.0, {});
  EventSpec cut;
  cut.name = "break";
  cut.time = 300.0;
  cut.actions = {EventAction::cut("tether", 0.0)};
  sim.events = {cut};
  const SimulationResult r = simulate(model, sim, initialState(model), {});
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].parts.size(), 2u);
  EXPECT_EQ(r.events[0].parts[1].root, "tether");
}

// A cut at the tip is the release of the body there. A tether cut already (or a piece of one)
// cannot be cut again, locked or unlocked, and a piece's name may not be taken.
TEST(Cut, AtTheTipIsAReleaseAndACutTetherStaysCut) {
  const Model model = compile(spinning(0, true));
  const Model tip = detail::changedModel(model, EventAction::cut("tether", 1.0), 0.0);
  const Model released = detail::changedModel(model, EventAction::release("payload"), 0.0);
  for (int k = 0; k < model.numLinks(); ++k)
    EXPECT_EQ(tip.links[k].parent, released.links[k].parent);
  EXPECT_EQ(tip.stateSize(), released.stateSize());
  const Model cut = detail::changedModel(model, EventAction::cut("tail", 0.0), 0.0);
  EXPECT_THROW(detail::changedModel(cut, EventAction::cut("tail", 0.0), 1.0), SpecError);
  EXPECT_THROW(detail::changedModel(cut, EventAction::unlock("tail"), 1.0), SpecError);
  EXPECT_THROW(detail::changedModel(model, EventAction::cut("payload", 0.0), 0.0), SpecError);
  const Model within = detail::changedModel(model, EventAction::cut("tether", 0.5), 0.0);
  for (const char* again : {"tether", "tether_tip_piece"})
    EXPECT_THROW(detail::changedModel(within, EventAction::cut(again, 0.25), 1.0), SpecError);
  EXPECT_THROW(detail::changedModel(within, EventAction::lock("tether"), 1.0), SpecError);
  // A `set` after the cut: the model is compiled again with the separations made again; the cut
  // tether has no reel or current left to set.
  SystemSpec with_current = spinning(0, true);
  for (LinkSpec& l : with_current.links) l.tether.current.law = CurrentLaw::kProfile;
  with_current.environment.enabled = true;
  with_current.environment.magnetic_field.model = MagneticFieldModel::kAxialDipole;
  const Model current = compile(with_current);
  const Model cut_current = detail::changedModel(current, EventAction::cut("tether", 0.5), 0.0);
  ParameterAssignment amps{"tail", "tether.current.current_a", {}};
  amps.value.number = 2.0;
  const Model set = detail::changedModel(cut_current, EventAction::assign({amps}), 1.0);
  ASSERT_EQ(set.numLinks(), cut_current.numLinks());
  EXPECT_EQ(set.links[2].name, "tether_tip_piece");
  EXPECT_EQ(set.stateSize(), cut_current.stateSize());
  EXPECT_EQ(set.links[4].tether.current.current(0.0).value, 2.0);
  EXPECT_EQ(set.links[1].tether.current.law, CurrentLaw::kNone);
  amps.link = "tether";
  EXPECT_THROW(detail::changedModel(cut_current, EventAction::assign({amps}), 1.0), SpecError);
  SystemSpec taken = spinning(0, true);
  taken.links[4].name = "tail_tip_piece";
  EXPECT_THROW(detail::changedModel(compile(taken), EventAction::cut("tail", 0.5), 0.0), SpecError);
}

// The cut of the hub's 2000 m tether at 40 % of it, in flight with its modes (three per
// direction) and the two bodies below, as a run's event makes it (any state in flight will do:
// the run to it at 1e-9).
struct CutWithin {
  explicit CutWithin(const SystemSpec& spec, double xi = 0.4)
      : before(compile(spec)), y(stateAt(before, t, 1e-9)) {
    EventAction cut = EventAction::cut("tether", xi);
    cut.length_at_cut = 2000.0;
    after = detail::changedModel(before, cut, t);
    y_after = detail::separatedState(before, after, t, y.data(), energy_change, turned);
  }
  const double t = 120.0;
  Model before, after;
  VecX y, y_after;
  double energy_change = 0.0;
  Vec3 turned;  // [kg m^2/s] the angular momentum's change the event reports
};

// A material point of tether k at xi of its length: where and how fast (P axes, relative to the
// origin orbit).
struct MaterialPoint {
  Vec3 r, v;
};
MaterialPoint materialPoint(const Model& model, const Workspace& ws, int k, double xi) {
  const LinkCache& c = ws.data().links[k];
  VecX basis;
  model.links[k].tether.modal().basisAt(xi, basis);
  const Vec3 g = c.tether.Cg * basis, gdot = c.tether.Cgd * basis;
  return {c.D_rel + c.T * g, c.Ddot_rel + c.T * (c.omega_B.cross(g) + gdot)};
}

// The pieces of tether 1 of `before` cut at xi, as links 1 and 2 of `after`: a quadrature over
// their material of f(old point, new point, mass).
template <class F>
void overPieces(const Model& before, const Workspace& b, const Model& after, const Workspace& a,
                double xi, F f) {
  std::vector<double> nodes, weights;
  gaussLegendre01(64, nodes, weights);
  const TetherModel& tm = before.links[1].tether;
  const double l = b.data().links[1].tether.l;
  for (int piece : {1, 2}) {
    const double from = piece == 1 ? 0.0 : xi, span = piece == 1 ? xi : 1.0 - xi;
    for (size_t q = 0; q < nodes.size(); ++q)
      f(materialPoint(before, b, 1, from + span * nodes[q]),
        materialPoint(after, a, piece, nodes[q]), tm.density * span * l * weights[q]);
  }
}

// The rounding of a change of the angular momentum's deviation H - M h_ref (section 8): its
// terms are r_ref x m_k v_rel,k per link (1e9 kg m^2/s here, though they sum to 3e6), so 8 ulps
// of the sum of their sizes.
double angularMomentumRounding(const Model& model, const Evaluated& e) {
  double terms = 0.0;
  for (int k = 0; k < model.numLinks(); ++k)
    terms += e.ws.data().links[k].m * e.ws.data().links[k].Ddot_rel.norm();
  return 8.0 * std::numeric_limits<double>::epsilon() * e.ws.referenceOrbit().r.norm() * terms;
}

// A cut within a tether (theory.md 7.4, T 73): the tip side is a new link, a free root with the
// payload hanging from it; the pieces' ends stay where the material was, every other link where
// it was. The velocities are the mass-metric projection of the material's on the new model's,
// so the momentum is kept, and with as many out-of-plane as in-plane modes every rotation is
// among the coordinates: the angular momentum changes only by the fit of the shapes,
// int (r_new - r_old) x v_old dm over the pieces (by quadrature; with the pieces' mass centres
// kept, it is below the rounding of the deviation's terms here, 1e-11 of H_rel), which the event
// reports with the energy the projection changes.
void expectCutWithinKeepsTheMomenta(const CutWithin& c, int modes) {
  ASSERT_EQ(c.after.numLinks(), c.before.numLinks() + 1);
  EXPECT_EQ(c.after.links[2].name, "tether_tip_piece");
  EXPECT_EQ(c.after.links[2].parent, -1);
  EXPECT_EQ(c.after.links[3].parent, 2);
  EXPECT_FALSE(c.after.hasChild(1));
  EXPECT_DOUBLE_EQ(c.after.links[1].tether.length(c.t).value, 800.0);
  EXPECT_DOUBLE_EQ(c.after.links[2].tether.length(c.t).value, 1200.0);
  const Evaluated b(c.before, c.t, c.y), a(c.after, c.t, c.y_after);
  // Positions: the pieces' ends, the other links.
  const MaterialPoint cut = materialPoint(c.before, b.ws, 1, 0.4);
  const double r_scale = 2000.0;  // [m]
  EXPECT_LE((materialPoint(c.after, a.ws, 1, 1.0).r - cut.r).norm(), 1e-12 * r_scale);
  EXPECT_LE((materialPoint(c.after, a.ws, 2, 0.0).r - cut.r).norm(), 1e-12 * r_scale);
  for (int k : {0, 2, 3, 4}) {  // (before's links, after's k + 1 beyond the cut)
    const int j = k < 2 ? k : k + 1;
    EXPECT_LE((a.ws.data().links[j].D_rel - b.ws.data().links[k].D_rel).norm(), 1e-12 * r_scale)
        << k;
    EXPECT_LE((a.ws.data().links[j].T - b.ws.data().links[k].T).norm(), 1e-15) << k;
  }
  // The whole's invariants.
  EXPECT_NEAR(a.inv.mass, b.inv.mass, 1e-15 * b.inv.mass);
  const double p_rel = (a.inv.momentum - b.inv.momentum).norm() / b.inv.momentum.norm();
  EXPECT_LE(p_rel, 1e-14);
  Vec3 fit = Vec3::Zero();    // int (r_new - r_old) x v_old dm, v_old inertial
  double moved = 0.0;         // [m] the largest displacement of a material point
  Vec3 shift = Vec3::Zero();  // [kg m] int (r_new - r_old) dm
  const Vec3 v_ref = b.ws.referenceOrbit().v;
  overPieces(c.before, b.ws, c.after, a.ws, 0.4,
             [&](const MaterialPoint& old, const MaterialPoint& now, double dm) {
               fit += dm * (now.r - old.r).cross(old.v + v_ref);
               shift += dm * (now.r - old.r);
               moved = std::max(moved, (now.r - old.r).norm());
             });
  const Vec3 dH = a.inv.angular_momentum_deviation - b.inv.angular_momentum_deviation;
  const double h_scale = b.inv.angular_momentum_relative.norm();
  EXPECT_LE((dH - fit).norm(), angularMomentumRounding(c.before, b))
      << dH.transpose() << " vs " << fit.transpose();
  EXPECT_LE(shift.norm(), 1e-12 * r_scale * b.inv.mass);  // (the pieces' mass centres kept)
  EXPECT_EQ(c.turned, dH);
  const double scale = energyScale(b.inv.kinetic_relative, b.inv.energy_relative);
  EXPECT_NEAR(a.inv.energy_deviation - b.inv.energy_deviation, c.energy_change, 1e-12 * scale);
  std::printf(
      "cut within a %d/%d/%d-mode tether at 0.4: points moved by the fit up to %.2g m; momentum "
      "kept to %.1e, angular momentum changed by %.2e of H_rel (the fit's term to %.1e, its "
      "deviation's rounding %.1e); energy %.3g J (%.1e of the motion's %.3g J)\n",
      modes, modes, modes, moved, p_rel, dH.norm() / h_scale, (dH - fit).norm() / h_scale,
      angularMomentumRounding(c.before, b) / h_scale, c.energy_change,
      std::abs(c.energy_change) / scale, scale);
}

TEST(Cut, WithinATetherKeepsTheMomentaAndReportsTheProjection) {
  for (int modes : {3, 1}) {
    const CutWithin c(spinning(modes, true));
    SCOPED_TRACE(modes);
    expectCutWithinKeepsTheMomenta(c, modes);
  }
}

// The third-order term of the point-mass potential of the material of [from, from + span] of
// tether 1 about the origin `origin` (P, absolute), which the second-order expansion of T 9 leaves
// out: mu int |r|^3 P3(cos) dm / D^4, r from the origin (-mu / |D + r| = -mu / D sum_n
// (-r / D)^n P_n(cos), cos the angle between D and r).
double thirdOrderGravity(const Model& model, const Workspace& ws, const Vec3& origin,
                         const std::vector<MaterialPoint>& points, const std::vector<double>& dm) {
  const double mu = model.orbit.mu(), D = origin.norm();
  double v3 = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 r = points[i].r + ws.referenceOrbit().r - origin;
    const double c = r.normalized().dot(origin / D);
    v3 += mu * dm[i] * std::pow(r.norm(), 3) * 0.5 * (5.0 * c * c * c - 3.0 * c) / std::pow(D, 4);
  }
  return v3;
}

// Where the pieces can hold the tether's motion exactly, the cut changes none of it: a straight
// line with one longitudinal mode (uniform stretch, U_1 = xi), turning in its plane: every
// material point keeps its place and velocity, so the kinetic energy, the strain's and the
// momenta are kept. The energy changes by the gravity of the pieces alone: each link's is the
// expansion of T 9 to second order about its own origin, so the third-order term the model
// leaves out, mu int |r|^3 P3 dm / D^4, is redistributed (about 1e-3 J on 2000 m at 6800 km).
TEST(Cut, WithinATetherThatItsPiecesHoldExactlyChangesNothing) {
  SystemSpec s = spinning(1, true);
  for (LinkSpec& l : s.links) l.tether.n_in_plane = l.tether.n_out_of_plane = 0;
  const double xi = 0.3;
  const CutWithin c(s, xi);
  const Evaluated b(c.before, c.t, c.y), a(c.after, c.t, c.y_after);
  double worst_r = 0.0, worst_v = 0.0;
  std::vector<MaterialPoint> whole, upper, lower;
  std::vector<double> dm_whole, dm_upper, dm_lower;
  overPieces(c.before, b.ws, c.after, a.ws, xi,
             [&](const MaterialPoint& old, const MaterialPoint& now, double dm) {
               worst_r = std::max(worst_r, (now.r - old.r).norm());
               worst_v = std::max(worst_v, (now.v - old.v).norm());
               whole.push_back(old);
               dm_whole.push_back(dm);
               (upper.size() < 64 ? upper : lower).push_back(now);
               (dm_upper.size() < 64 ? dm_upper : dm_lower).push_back(dm);
             });
  EXPECT_LE(worst_r, 1e-12 * 2000.0);
  EXPECT_LE(worst_v, 1e-12 * kSpin * 2000.0);
  const double scale = energyScale(b.inv.kinetic_relative, b.inv.energy_relative);
  EXPECT_LE(std::abs(a.inv.kinetic_relative - b.inv.kinetic_relative), 1e-12 * scale);
  EXPECT_LE(relative(a.inv.momentum, b.inv.momentum), 1e-14);
  EXPECT_LE((a.inv.angular_momentum_deviation - b.inv.angular_momentum_deviation).norm(),
            angularMomentumRounding(c.before, b));
  const double v3_before =
      thirdOrderGravity(c.before, b.ws, b.ws.data().links[1].D, whole, dm_whole);
  const double v3_after =
      thirdOrderGravity(c.after, a.ws, a.ws.data().links[1].D, upper, dm_upper) +
      thirdOrderGravity(c.after, a.ws, a.ws.data().links[2].D, lower, dm_lower);
  // (the fourth-order terms are l / D = 3e-4 of the third's)
  EXPECT_NEAR(c.energy_change, -(v3_after - v3_before), 1e-3 * std::abs(v3_after - v3_before));
  std::printf(
      "cut within a straight line: points kept to %.1e m and %.1e m/s; energy %.5g J, the "
      "third-order gravity it redistributes %.5g J\n",
      worst_r, worst_v, c.energy_change, -(v3_after - v3_before));
}

// A run with a cut within the tether goes on in two parts, and one split after the cut equals
// the unsplit run to the bit (the saved history holds the length at the cut).
TEST(Cut, ARunSplitAfterACutWithinEqualsTheUnsplitRun) {
  const Model model = compile(spinning(1, true));
  EventSpec cut;
  cut.name = "severed";
  cut.time = 100.0;
  cut.actions = {EventAction::cut("tether", 0.6)};
  auto at = [&](double duration) {
    SimulationSpec sim = settings(duration, {cut});
    sim.rtol = sim.atol = 1e-9;
    return sim;
  };
  const std::vector<double> whole = rowsOf(model, at(300.0), nullptr);
  const SimulationSpec first = at(200.0);
  SimulationResult r;
  std::vector<double> rows = rowsOf(model, first, nullptr, &r);
  ASSERT_TRUE(r.ok && r.checkpoint) << r.error;
  ASSERT_EQ(r.events.size(), 1u);
  ASSERT_EQ(r.events[0].parts.size(), 2u);
  EXPECT_EQ(r.events[0].parts[1].root, "tether_tip_piece");
  ASSERT_EQ(r.checkpoint->changes.size(), 1u);
  EXPECT_DOUBLE_EQ(r.checkpoint->changes[0].action.length_at_cut, 2000.0);
  const std::vector<double> rest = rowsOf(model, at(300.0), &*r.checkpoint);
  const OutputTable table(model, {cut});
  const size_t ncol = table.columns().size();
  rows.insert(rows.end(), rest.begin() + ncol, rest.end());
  ASSERT_EQ(rows.size(), whole.size());
  for (size_t i = 0; i < rows.size(); ++i)
    if (!(std::isnan(rows[i]) && std::isnan(whole[i])))
      ASSERT_EQ(rows[i], whole[i]) << "entry " << i;
  // The piece's columns: NaN before the cut, its length after.
  const int length = table.index("tether_tip_piece.length_m");
  ASSERT_GE(length, 0);
  EXPECT_TRUE(std::isnan(whole[length]));
  EXPECT_DOUBLE_EQ(whole[whole.size() - ncol + length], 800.0);
}

// What cannot be released is refused before the run, keyed by the action.
TEST(Release, WhatCannotBeReleasedIsRefused) {
  const Model model = compile(spinning(0, true));
  for (const char* name : {"tether", "hub", "nothing"}) {
    const std::vector<EventSpec> events = {releaseAt("go", 10.0, name)};
    EXPECT_THROW(detail::validateEvents(model, events), SpecError) << name;
  }
  const std::vector<EventSpec> twice = {releaseAt("go", 10.0, "payload"),
                                        releaseAt("again", 20.0, "payload")};
  try {
    detail::validateEvents(model, twice);
    ADD_FAILURE() << "a second release of the same body was taken";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("flies free already"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(detail::validateEvents(
      model, {releaseAt("go", 10.0, "payload"), releaseAt("then", 20.0, "tip")}));
}

}  // namespace
}  // namespace tethys
