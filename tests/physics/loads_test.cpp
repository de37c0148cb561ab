// The external-load interface (eq. 23's Q): in (almost) free space, mu = 1e-3 m^3/s^2, a
// constant force on a body, a tip force and a uniform distributed force on a tether change the
// total momentum by exactly (sum of forces) x time.
#include <gtest/gtest.h>

#include "../support/paper_systems.hpp"
#include "chain/workspace.hpp"
#include "tethys/invariants.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

TEST(Loads, ForcesChangeMomentumByTheirImpulse) {
  SystemSpec s = testing::biceps(100.0, 1, FirstLinkMode::kFree);
  s.orbit.mu = 1e-3;  // gravity 1e-17 m/s^2 at this radius: free space for this test
  // Cartwheel at 2 deg/s so that the tether stays taut without gravity gradient.
  for (auto& l : s.links) l.initial.pitch_rate = 2.0 * kDegToRad;
  s.links[1].initial.longitudinal_equilibrium = true;
  const Model model = compile(s);
  const VecX y0 = initialState(model);
  const Vec3 F_body(0.02, -0.01, 0.005), F_tip(0.0, 0.003, 0.0),
      f_dist(1e-4, 0.0, -2e-4);  // [N], [N/m]
  LoadFunction loads = [&](double, const Model&, const Workspace&, std::vector<LinkLoads>& l) {
    l[2].force = F_body;
    l[2].point_B = Vec3(0.3, 0.1, 0.0);
    l[2].torque_B = Vec3(0.0, 0.0, 1e-3);
    l[1].force = F_tip;
    l[1].distributed = f_dist;
  };
  SimulationSpec sim;
  sim.duration = 200.0;
  sim.output_interval = 200.0;
  sim.rtol = sim.atol = 1e-11;
  Workspace ws(model, loads);
  std::vector<Vec3> momentum;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    computePositions(model, ws, t, y);
    computeVelocities(model, ws, y);
    const Invariants inv = computeInvariants(model, ws);
    // Momentum relative to the reference orbit's velocity (constant here: gravity is negligible).
    momentum.push_back(inv.momentum - inv.mass * ws.data().orbit_state.v);
    return true;
  };
  const SimulationResult r = simulate(model, sim, y0, cb, loads);
  ASSERT_TRUE(r.ok) << r.error;
  const Vec3 expected = (F_body + F_tip + 100.0 * f_dist) * 200.0;
  const Vec3 got = momentum.back() - momentum.front();
  std::printf("impulse %.9f %.9f %.9f, momentum change %.9f %.9f %.9f\n", expected.x(),
              expected.y(), expected.z(), got.x(), got.y(), got.z());
  EXPECT_LE((got - expected).norm(), 1e-8 * expected.norm());
}

// What a load function reads (Workspace::link): the view by name is the view by index, its
// kinematics agree with independent evaluations of the same quantities (the mass with the
// invariants, the length with its profile, the tip body's origin with the tether's tip, eq. 26),
// and the strain tension at the ends is the one the outputs report.
TEST(Loads, LinkViewShowsTheEvaluatedChain) {
  const Model model = compile(testing::biceps(1000.0, 2, FirstLinkMode::kFree));
  Workspace ws(model);
  VecX y = initialState(model), ydot(model.stateSize());
  y[model.links[1].layout.modal.start] += 0.05;  // a stretched tether [m]
  ASSERT_TRUE(evaluateDerivative(model, ws, 30.0, y.data(), ydot.data()));
  const LinkView tether = ws.link("tether"), by_index = ws.link(1);
  EXPECT_EQ(tether.model, by_index.model);
  EXPECT_EQ(tether.model->name, "tether");
  EXPECT_EQ(ws.time(), 30.0);
  EXPECT_DOUBLE_EQ(tether.length, model.links[1].tether.length(30.0).value);
  ASSERT_EQ(tether.modal.size(), model.links[1].tether.modal().nf());
  EXPECT_EQ(tether.modal[0], y[model.links[1].layout.modal.start]);
  EXPECT_EQ(tether.modal_rate[0], y[model.links[1].layout.modal_rate.start]);
  // Total mass from the views against the invariants; the tip body hangs at the tether's tip.
  const Invariants inv = computeInvariants(model, ws);
  double mass = 0.0;
  for (int k = 0; k < model.numLinks(); ++k) mass += ws.link(k).mass;
  EXPECT_NEAR(mass, inv.mass, 1e-12 * inv.mass);
  const Vec3 tip_B(tether.length + tetherOutputs(model, ws, 1).stretch_tip, 0.0, 0.0);
  EXPECT_LT((ws.link(2).origin_rel - (tether.origin_rel + tether.attitude * tip_B)).norm(), 1e-9);
  const TetherOutputs o = tetherOutputs(model, ws, 1);
  EXPECT_NEAR(tether.strainTensionAt(0.0), o.strain_tension_base,
              1e-12 * std::abs(o.strain_tension_base));
  EXPECT_NEAR(tether.strainTensionAt(1.0), o.strain_tension_tip,
              1e-12 * std::abs(o.strain_tension_tip));
  EXPECT_GT(o.strain_tension_base, 0.0);
  EXPECT_THROW(ws.link("no such link"), std::out_of_range);
  EXPECT_EQ(ws.link(0).strainTensionAt(0.5), 0.0);  // a rigid body has no strain
}

}  // namespace
}  // namespace tethys
