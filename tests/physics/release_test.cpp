// A body released from its tether (docs/theory.md 7.4): the release moves nothing, so every
// invariant of the whole is kept and the parts' add up to it; the released body then flies the
// two-body orbit of its state at release, with the momentum exchange of the rotation it left
// (its velocity less the system's is omega x r); a run split across a release equals the
// unsplit run to the bit; releases that cannot be are refused before the run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "chain/workspace.hpp"
#include "integrate/events.hpp"
#include "integrate/model_changes.hpp"
#include "integrate/separation.hpp"
#include "tethys/errors.hpp"
#include "tethys/invariants.hpp"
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
VecX stateAt(const Model& model, double t) {
  const SimulationResult r = simulate(model, settings(t, {}), initialState(model), {});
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
  ASSERT_EQ(after.stateSize(), before.stateSize() + 6);  // (the payload's root: 3 + 3)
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

// The rows of a run, as the command line writes them (the table planned with the events).
std::vector<double> rowsOf(const Model& model, const SimulationSpec& sim,
                           const RunCheckpoint* from) {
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
  const SimulationResult r =
      from ? simulate(model, sim, *from, cb) : simulate(model, sim, initialState(model), cb);
  EXPECT_TRUE(r.ok) << r.error;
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
    const VecX y_after = detail::separatedState(before, after, t, y.data(), lost);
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

// A cut at the tip is the release of the body there; within the tether it is refused (not yet),
// as are a cut of a tether cut already and a lock of it.
TEST(Cut, AtTheTipIsAReleaseAndWithinTheTetherIsRefused) {
  const Model model = compile(spinning(0, true));
  const Model tip = detail::changedModel(model, EventAction::cut("tether", 1.0), 0.0);
  const Model released = detail::changedModel(model, EventAction::release("payload"), 0.0);
  for (int k = 0; k < model.numLinks(); ++k)
    EXPECT_EQ(tip.links[k].parent, released.links[k].parent);
  EXPECT_EQ(tip.stateSize(), released.stateSize());
  try {
    detail::changedModel(model, EventAction::cut("tether", 0.5), 0.0);
    ADD_FAILURE() << "a cut within the tether was taken";
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find("not supported yet"), std::string::npos) << e.what();
  }
  const Model cut = detail::changedModel(model, EventAction::cut("tail", 0.0), 0.0);
  EXPECT_THROW(detail::changedModel(cut, EventAction::cut("tail", 0.0), 1.0), SpecError);
  EXPECT_THROW(detail::changedModel(cut, EventAction::unlock("tail"), 1.0), SpecError);
  EXPECT_THROW(detail::changedModel(model, EventAction::cut("payload", 0.0), 0.0), SpecError);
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
