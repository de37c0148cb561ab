// summary.json's invariant checks (RunStatistics) mean something on every run: the statement that
// applies (energyCheck), over a scale that is never near zero. An outside review found
// energy_drift_rel = 21 for a lone rigid body (its energy relative to the centre of mass nearly
// cancels: kinetic and gravity-gradient parts of similar size) and 697 on a pinned elliptic
// orbit (where nothing is conserved).
#include <gtest/gtest.h>

#include "../support/paper_systems.hpp"
#include "run/run_results.hpp"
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
  EXPECT_EQ(st.angmom_check, AngularMomentumCheck::kFull);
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
  // the prescribed orbit exerts a torque about Earth
  EXPECT_EQ(st.angmom_check, AngularMomentumCheck::kNone);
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

// A lone body under J2 (free, 51.6 deg): the zonal field is axisymmetric, so H . pole is
// conserved while J2's torque turns the rest of H (the orbit's node regresses 5 deg a day: a
// change of 1e-3 of the orbital H, 4e12 times the body's own H_rel, in one orbit); and the
// relative energy leaves out the centre of mass's orbital energy with its zonal potential
// (-1.5e7 J of phi_J for the 1000 kg body, where its relative motion holds 2.7e-4 J), so the
// energy scale is the relative motion's, 1/2 n^2 I_z ~ 2.4e-4 J, as without J2.
TEST(RunStatistics, ZonalGravityConservesTheAxialAngularMomentum) {
  SystemSpec s = testing::loneBody(289e3);
  s.orbit.inclination = 51.6 * kDegToRad;
  s.environment.enabled = true;
  s.environment.gravity = GravityModel::kZonal;
  s.environment.zonal_degree = 2;
  const RunStatistics st = statisticsOf(s, 5400.0, 60.0);
  EXPECT_EQ(st.angmom_check, AngularMomentumCheck::kAxial);
  EXPECT_EQ(st.energy_check, EnergyCheck::kEnergy);
  std::printf(
      "lone body under J2: H . pole drift %.3g of max |H_rel| %.3g kg m^2/s; energy scale %.3g J, "
      "drift %.3g of it\n",
      st.angmom_drift_rel, st.angmom_scale, st.energy_scale_j, st.energy_drift_rel);
  EXPECT_GT(st.angmom_scale, 0.3);  // I_z n = 350 x 1.16e-3
  // The orbit's rounding, as for the energy: 2e-17 of the orbital H (5e13 kg m^2/s) per orbit
  // (measured 2.2e-3 of H_rel; the whole H turns by 4e12 H_rel in the orbit).
  EXPECT_LT(st.angmom_drift_rel, 1e-2);
  EXPECT_GT(st.energy_scale_j, 1e-4);
  EXPECT_LT(st.energy_scale_j, 1e-3);
  EXPECT_LT(st.energy_drift_rel, 1e-2);
}

// Drag (and the Lorentz force) exert a torque about Earth's centre: no part of H is conserved,
// and the summary reports none (the shipped drag scenario read 1.38e6).
TEST(RunStatistics, DragConservesNoAngularMomentum) {
  SystemSpec s = testing::loneBody(289e3);
  s.environment.enabled = true;
  s.environment.atmosphere.model = AtmosphereModel::kExponential;
  s.environment.atmosphere.reference_density = 2.418e-11;
  s.environment.atmosphere.reference_altitude = 300e3;
  s.environment.atmosphere.scale_height = 53.628e3;
  s.links[0].rigid.drag_cd = 2.2;
  s.links[0].rigid.drag_area = 10.0;
  EXPECT_EQ(angularMomentumCheck(compile(s)), AngularMomentumCheck::kNone);
  s.links[0].rigid.drag_cd = 0.0;  // an atmosphere without a body that declares drag
  EXPECT_EQ(angularMomentumCheck(compile(s)), AngularMomentumCheck::kFull);
}

// A deployment from 10 m: H_rel grows by orders of magnitude, so a drift over |H_rel(0)| says
// little (an outside review read 2.4e-2 where the change was 9e-7 of the final H_rel); over the
// run's largest |H_rel| it is the integration error. BICEPS free, 10 m -> 1 km in 3000 s,
// tension-only: |H_rel| 13.6 -> 3053 kg m^2/s, the drift 0.015 kg m^2/s (through the slack
// snaps, which are no events: theory.md 4.4), 1.1e-3 of |H_rel(0)| and 4.9e-6 of the largest.
TEST(RunStatistics, AngularMomentumDriftIsOverTheLargestRelativeAngularMomentum) {
  SystemSpec s = testing::biceps(10.0, 1, FirstLinkMode::kFree);
  s.links[1].tether.length = Profile::smooth(10.0, 1000.0, 3000.0);
  s.links[1].tether.tension_only = true;  // (it slackens at 370 s, as Fig. 8's does)
  s.links[1].initial.longitudinal_equilibrium = true;
  const RunStatistics st = statisticsOf(s, 3000.0, 10.0);
  EXPECT_EQ(st.angmom_check, AngularMomentumCheck::kFull);
  std::printf("deployment: H drift %.3g kg m^2/s, %.3g of max |H_rel| %.4g\n", st.angmom_drift,
              st.angmom_drift_rel, st.angmom_scale);
  EXPECT_GT(st.angmom_scale, 1e3);
  EXPECT_LT(st.angmom_drift_rel, 1e-4);
}

}  // namespace
}  // namespace tethys
