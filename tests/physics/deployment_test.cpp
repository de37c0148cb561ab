// Deployment and retrieval with a free platform (docs/theory.md sections 5 and 8): total mass
// constant (the deployer carries the stowed tether), angular momentum about Earth's centre
// conserved (rotation symmetry holds for the time-dependent Lagrangian too), and the energy balance
//   dE/dt = P_prescribed - 2 W
// power of the reel forces and offset drives (from the multipliers and the l equation),
// integrated along the run.
#include <gtest/gtest.h>

#include "../support/invariant_record.hpp"
#include "../support/paper_systems.hpp"
#include "../support/run_series.hpp"
#include "tethys/invariants.hpp"

namespace tethys {
namespace {

struct Balance {
  double mass_change = 0, angmom_drift = 0, balance_error = 0, work_scale = 0;
  int slack_outputs = 0;   // output times with a slack tether
  double energy_rel0 = 0;  // |energy of the motion relative to the centre of mass| at t = 0
};

// Runs a deployment or retrieval with fine output. The energy balance is checked integrated:
// E(t) - E(0) = int_0^t (P - 2 W) dt by Simpson's rule over the output (P and W resolved to
// (dt omega)^4 / 180 ~ 1e-7 at dt = 0.5 s for the fastest mode, 8 s period at 500 m).
Balance deploy(double l0, double l1, double duration, bool damping, bool offset_drive,
               bool tension_only, double rtol = 1e-11, double output_interval = 0.5,
               double sim_duration = 1e300, bool linear = false) {
  SystemSpec s = testing::stss3(l0, 1, FirstLinkMode::kFree);
  s.links[1].tether.tension_only = tension_only;
  s.links[1].tether.length =
      linear ? Profile::linear(l0, l1, duration) : Profile::smooth(l0, l1, duration);
  if (!damping) s.links[1].tether.damping = 0.0;
  if (offset_drive) {
    s.links[1].attachment.y = Profile::sinusoidal(1.0, 0.5, 1.0 / 300.0, 0.0);
    s.links[1].attachment.z = Profile::sinusoidal(1.0, 0.3, 1.0 / 500.0, 0.5);
  }
  s.links[1].initial.longitudinal_equilibrium = true;
  s.links[1].initial.pitch = 2 * kDegToRad;
  s.links[1].initial.in_plane = {0.2};
  const Model model = compile(s);
  const VecX y0 = initialState(model);
  SimulationSpec sim;
  sim.output_interval = output_interval;
  sim.duration = sim_duration < 1e299 ? sim_duration : duration;
  sim.rtol = rtol;
  sim.atol = rtol;
  Workspace ws(model);
  testing::InvariantRecord rec;
  Balance b;
  int slack_outputs = 0;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    rec.add(model, ws, t, y);
    if (tetherOutputs(model, ws, 1).min_strain <= 0.0) ++slack_outputs;
    return true;
  };
  const SimulationResult r = simulate(model, sim, y0, cb);
  EXPECT_TRUE(r.ok) << r.error;
  b.slack_outputs = slack_outputs;
  b.mass_change = rec.mass_change;
  b.angmom_drift = rec.angmom_drift;
  b.energy_rel0 = rec.energy_rel0;
  const testing::InvariantRecord::Balance bal = rec.balance(sim.output_interval);
  b.balance_error = bal.residual;
  const double scale = bal.scale;
  b.work_scale = scale + b.energy_rel0;  // work done plus the relative-motion energy
  return b;
}

// This deployment goes slack mid-span at 227 s (low tension early in deployment, as the paper
// warns) and the tether collapses: the tension-only model carries it through, and the energy
// balance must still close. Slack and re-tightening make snap loads: the time quadrature of
// the power needs a fine output (measured residual 4.6e-2, 8.4e-3, 6.1e-3 J at 0.1, 0.05,
// 0.025 s; work 1e4 J), and the chaotic tumbling needs a tight tolerance for H (drift 7e-6,
// 1.2e-6, 2.7e-7 at rtol 1e-10, 1e-11, 1e-12).
TEST(Deployment, FreePlatformDeploymentThroughSlackConservesMassAndAngularMomentum) {
  const Balance b = deploy(500.0, 5000.0, 3000.0, true, false, true, 1e-12, 0.025, 1000.0);
  std::printf(
      "deployment: mass change %.2e, angular momentum drift %.2e, energy balance error %.3e J "
      "(work %.3e J)\n",
      b.mass_change, b.angmom_drift, b.balance_error, b.work_scale);
  EXPECT_LE(b.mass_change, 1e-14);
  EXPECT_LE(b.angmom_drift, 1e-6);
  // Snap loads limit the time quadrature, not the model: measured 1.35e-5 of the scale
  // (the polynomial-energy bug this test caught gave a residual of 2e5 J).
  EXPECT_LE(b.balance_error, 1e-4 * b.work_scale);
  EXPECT_GT(b.slack_outputs, 0) << "the case is meant to go slack";
}

// A linear deployment starts and stops the reel impulsively. The reel's impulse acts on l only,
// so the free coordinates' momenta are continuous across the stop (applyRateJumps): angular
// momentum holds across it (before this, H jumped by 1e-1 of H_rel in the BICEPS scenario). The
// sudden stop makes the tether recoil and go slack, hence the tension-only model.
TEST(Deployment, LinearDeploymentConservesAngularMomentumAcrossTheStop) {
  const Balance b = deploy(1000.0, 3000.0, 2000.0, false, false, true, 1e-11, 0.5, 2600.0, true);
  std::printf("linear deployment and stop: mass change %.2e, angular momentum drift %.2e\n",
              b.mass_change, b.angmom_drift);
  EXPECT_LE(b.mass_change, 1e-14);
  EXPECT_LE(b.angmom_drift, 1e-6);
}

// A run that ends on the stop: its last output is written after the stop's jump, like an
// output at any breakpoint (before, the state before the jump was evaluated with the profile
// after it: H "jumped" by 2.4e3 of H_rel in that row here, and on BICEPS the energy by 3e4 J).
TEST(Deployment, RunEndingAtTheStopEndsAfterItsJump) {
  const Balance b = deploy(1000.0, 3000.0, 2000.0, false, false, true, 1e-11, 0.5, 2000.0, true);
  std::printf("linear deployment ending at its stop: angular momentum drift %.2e\n",
              b.angmom_drift);
  EXPECT_LE(b.angmom_drift, 1e-6);
}

TEST(Deployment, FreePlatformRetrievalWithOffsetDrive) {
  const Balance b = deploy(5000.0, 1000.0, 3000.0, false, true, false);
  std::printf(
      "retrieval: mass change %.2e, angular momentum drift %.2e, energy balance error %.3e J (work "
      "%.3e J)\n",
      b.mass_change, b.angmom_drift, b.balance_error, b.work_scale);
  EXPECT_LE(b.mass_change, 1e-14);
  EXPECT_LE(b.angmom_drift, 1e-6);
  EXPECT_LE(b.balance_error, 1e-6 * b.work_scale);
}

}  // namespace
}  // namespace tethys
