// summary.json's invariant checks (RunStatistics) mean something on every run: the statement that
// applies (energyCheck), over a scale that is never near zero. An outside review found
// energy_drift_rel = 21 for a lone rigid body (its energy relative to the centre of mass nearly
// cancels: kinetic and gravity-gradient parts of similar size) and 697 on a pinned elliptic
// orbit (where nothing is conserved).
#include <gtest/gtest.h>

#include "../support/paper_systems.hpp"
#include "run_results.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

RunStatistics statisticsOf(const SystemSpec& spec, double duration, double dt) {
  const Model model = compile(spec);
  const OutputTable table(model);
  RunStatistics stats(model, table.columns());
  Workspace ws(model);
  std::vector<double> row;
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = dt;
  sim.rtol = sim.atol = 1e-11;
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    table.row(model, ws, t, y, row);
    stats.add(row);
    return true;
  };
  const SimulationResult r = simulate(model, sim, initialState(model), cb);
  EXPECT_TRUE(r.ok) << r.error;
  return stats;
}

// A lone body turning once per orbit with a 1 deg pitch libration: its energy relative to the
// centre of mass, 1/2 n^2 I_z + gravity-gradient terms of the same order, cancels to a few per
// cent, so a drift over it read 21. The scale K_rel + |E_rel - K_rel| (5.4e-4 J) does not cancel.
// What drifts is the orbit's rounding: the body's relative energy is 2e-14 of its orbital energy
// (2.9e10 J), whose double-precision rounding accumulated over an orbit is a few 1e-17 of it
// (measured 1.25e-6 J, 4.2e-17; the relative drift is 2e-3 at rtol 1e-9, 1e-11 and 1e-13 alike,
// so it is not a truncation error). The test bounds it at 1e-15 of the orbital energy.
TEST(RunStatistics, LoneRigidBodyConservesEnergyToTheRoundingOfItsOrbit) {
  const RunStatistics st = statisticsOf(testing::loneBody(289e3), 5400.0, 60.0);
  EXPECT_EQ(st.energy_check, EnergyCheck::kEnergy);
  EXPECT_TRUE(st.angmom_conserved);
  std::printf(
      "lone body: energy drift %.3g J (%.3g of the scale %.3g J, %.3g of the orbital "
      "energy), angular momentum drift %.3g\n",
      st.energy_drift_j, st.energy_drift_rel, st.energy_scale_j,
      st.energy_drift_j / st.orbital_energy_j, st.angmom_drift_rel);
  EXPECT_GT(st.energy_scale_j, 1e-4);  // 1/2 n^2 I_z = 2.4e-4 J
  EXPECT_LT(st.energy_drift_j, 1e-15 * st.orbital_energy_j);
  EXPECT_LT(st.energy_drift_rel, 1e-2);
}

TEST(RunStatistics, PinnedEllipticOrbitHasNoEnergyInvariant) {
  SystemSpec s = testing::stss3(2000.0, 1, FirstLinkMode::kPinned);
  s.orbit.semi_major_axis = kEarthRadius + 1000e3;
  s.orbit.eccentricity = 0.05;
  s.links[1].initial.longitudinal_equilibrium = true;
  EXPECT_EQ(energyCheck(compile(s)), EnergyCheck::kNone);
  EXPECT_NE(std::string(describe(EnergyCheck::kNone)).find("elliptic"), std::string::npos);
  const RunStatistics st = statisticsOf(s, 600.0, 10.0);
  EXPECT_FALSE(st.angmom_conserved);  // the prescribed orbit exerts a torque about Earth
}

// The checks that apply to the shipped kinds of run: a pinned circular orbit conserves the
// Jacobi integral; with damping, its balance with the dissipation (trapezoid over the rows)
// closes to the quadrature error of the output interval: the damped longitudinal mode (14 s
// period at 2 km) sampled every 1 s leaves (dt omega)^2 / 12 ~ 2e-2 of the power's oscillating
// part, far below the work done; without the work the residual is that work.
TEST(RunStatistics, JacobiIntegralAndItsBalanceWithDamping) {
  SystemSpec s = testing::stss3(2000.0, 1, FirstLinkMode::kPinned);
  s.links[1].initial.longitudinal_equilibrium = true;
  s.links[1].initial.longitudinal_rate = {0.02};
  s.links[1].tether.damping = 0.0;
  const RunStatistics conservative = statisticsOf(s, 600.0, 1.0);
  EXPECT_EQ(conservative.energy_check, EnergyCheck::kJacobi);
  EXPECT_LT(conservative.energy_drift_rel, 1e-9);
  s.links[1].tether.damping = 0.05;
  const RunStatistics damped = statisticsOf(s, 600.0, 1.0);
  EXPECT_EQ(damped.energy_check, EnergyCheck::kJacobiBalance);
  std::printf("Jacobi drift %.3g; balance residual with damping %.3g\n",
              conservative.energy_drift_rel, damped.energy_drift_rel);
  EXPECT_LT(damped.energy_drift_rel, 1e-3);
}

}  // namespace
}  // namespace tethys
