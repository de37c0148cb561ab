// The forces a tether applies at its ends and the reel force (docs/theory.md 4.3, T 19-T 21),
// against closed forms and against the l equation (T 15), which is verified independently by the
// energy balance of deployment_test.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "../support/run_series.hpp"
#include "chain/workspace.hpp"
#include "mechanics/links.hpp"
#include "run/run_results.hpp"
#include "tethys/outputs.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace tethys {
namespace {

// Evaluates the model at (t, y) and returns the tether's outputs.
TetherOutputs outputsAt(const Model& model, double t, const VecX& y, Workspace& ws) {
  VecX ydot(model.stateSize());
  evaluateDerivative(model, ws, t, y.data(), ydot.data());
  return tetherOutputs(model, ws, 1);
}

// The strain term of the l equation, dV_e/dl at fixed delta (T 15), which the taut model takes
// from the strain gradient's V_n by Euler's theorem and the tension-only model by quadrature,
// against a central difference of the strain energy itself (tetherStrainEnergy, evaluated from its
// own contractions) in l: random tethers with 1 to 3 modes per direction, deflections large
// enough (1e-3 l along, 2e-2 l across) that the cubic and quartic terms count.
TEST(TetherForces, StrainLengthDerivativeIsTheEnergysSlope) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 12; ++trial) {
    SystemSpec spec = testing::constantChain(rng, 3, 1 + trial % 3);
    spec.links[1].tether.tension_only = trial >= 6;
    const Model model = compile(spec);
    VecX y = testing::randomState(model, rng);
    const LinkModel& lm = model.links[1];
    const ModalIntegrals& mi = lm.tether.modal();
    const double l = lm.tether.length0;
    double* delta = lm.layout.coordinates().of(y.data()) + 2;
    for (int j = 0; j < mi.nx; ++j) delta[mi.modeX(j)] = 1e-3 * l * unit(rng);
    for (int j = 0; j < mi.ny; ++j) delta[mi.modeY(j)] = 2e-2 * l * unit(rng);
    for (int j = 0; j < mi.nz; ++j) delta[mi.modeZ(j)] = 2e-2 * l * unit(rng);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    ASSERT_TRUE(evaluateDerivative(model, ws, 0.0, y.data(), ydot.data()));
    const detail::TetherCache& tc = ws.data().links[1].tether;
    const double dVdl = detail::strainEnergyLengthDerivative(lm.tether, tc);
    const double h = 1e-4 * l;
    detail::TetherCache shifted = tc;
    shifted.l = l + h;
    const double up = detail::tetherStrainEnergy(lm.tether, shifted);
    shifted.l = l - h;
    const double down = detail::tetherStrainEnergy(lm.tether, shifted);
    const double slope = (up - down) / (2.0 * h);
    // The difference's error: h^2/6 of the third derivative, V ~ l^-(n-1) gives ~ 1e-8 of dV/dl.
    const double rel = std::abs(dVdl - slope) / std::abs(slope);
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-6) << "trial " << trial << (spec.links[1].tether.tension_only ? " slack" : "")
                         << ": " << dVdl << " vs " << slope << " N";
  }
  std::printf("largest relative difference of dV_e/dl from the energy's slope: %.2e\n", worst);
}

// Static: a tether hanging in the gravity gradient below a pinned platform (2 km, along the local
// vertical, offset d = (1, 0, 0) m). The tidal load 3 n^2 rho (d_x + x) per length makes the
// tension grow from the tip to the root by 3 n^2 rho (d_x l + l^2 / 2): 3.0e-2 N on 4.05 N here.
// That tension is an even quadratic in x, so two longitudinal modes (strain shapes 1 and xi^2)
// hold it exactly and EA eps at the ends must then equal the end forces; one linear mode has a
// uniform strain, the average of the two; with none (inextensible) the strain is zero and the
// end forces are the constraint's, the same. With a constant length the reel force is the exit
// tension.
TEST(TetherForces, StaticEndTensionsMatchTheTidalLoadAndTheStrain) {
  for (int modes : {0, 1, 2}) {
    SystemSpec s = testing::stss3(2000.0, 1, FirstLinkMode::kPinned);
    s.links[1].tether.n_longitudinal = modes;
    s.links[1].tether.n_in_plane = s.links[1].tether.n_out_of_plane = 0;
    s.links[1].attachment = VectorProfile::constant(Vec3(1, 0, 0));
    s.links[2].rigid.center_of_mass.setZero();
    s.links[1].initial.longitudinal_equilibrium = modes > 0;
    const Model model = compile(s);
    Workspace ws(model);
    const TetherOutputs o = outputsAt(model, 0.0, initialState(model), ws);
    EXPECT_FALSE(isSlack(model.links[1].tether, o));
    const double n2 = std::pow(model.orbit.meanMotion(), 2), rho = 4.9e-3, l = 2000.0;
    const double load = 3 * n2 * rho * (1.0 * l + l * l / 2);
    std::printf(
        "%d modes: base %.9g N, tip %.9g N, difference %.6g N (tidal load %.6g N); "
        "EA eps base %.9g, tip %.9g; reel %.9g N\n",
        modes, o.tension_base, o.tension_tip, o.tension_base - o.tension_tip, load,
        o.strain_tension_base, o.strain_tension_tip, o.reel_force);
    // The linear tidal field is exact to O(l / R) = 3e-4.
    EXPECT_NEAR(o.tension_base - o.tension_tip, load, 1e-3 * load);
    EXPECT_DOUBLE_EQ(o.reel_force, o.tension_base);
    if (modes == 2) {
      EXPECT_NEAR(o.strain_tension_base, o.tension_base, 1e-3 * load);
      EXPECT_NEAR(o.strain_tension_tip, o.tension_tip, 1e-3 * load);
    } else if (modes == 1) {
      EXPECT_EQ(o.strain_tension_base, o.strain_tension_tip);  // uniform strain
    } else {  // inextensible: no strain, the tension is the constraint force
      EXPECT_EQ(o.strain_tension_base, 0.0);
      EXPECT_GT(o.tension_tip, 4.0);
    }
  }
}

// Reeling at a constant rate in (nearly) free space: mu = 1e-3 m^3/s^2, so no force acts but the
// reel's. The deployer is pinned to its (nearly straight, 1e-5 m/s) orbit, the reel runs at ldot
// from before t = 0 and the tip body moves out with the paid-out tether: nothing accelerates but
// the material passing the exit, which goes from the deployer's velocity to ldot. The exit tension
// is then zero and the reel must push that material out: reel force -rho ldot^2 (the momentum
// flux, T 21; the same for retrieval, where it stops the material coming in). The l equation of
// the same motion is the 1-D Lagrangian of K = rho l ldot^2 / 2 + M ldot^2 / 2, with
// f_l = d/dt dK/dldot - dK/dl = rho ldot^2 / 2 (T 15): it differs from the reel force by
// rho ldot^2 / 2, the kinetic energy per length given to the paid-out tether.
TEST(TetherForces, ConstantRateReelingIsTheMomentumFlux) {
  for (double rate : {2.0, -2.0}) {
    SystemSpec s = testing::stss3(1000.0, 1, FirstLinkMode::kPinned);
    s.orbit.mu = 1e-3;
    s.links[1].tether.damping = 0.0;
    s.links[1].tether.tension_only = true;  // unstrained throughout (the slack check would stop)
    s.links[1].tether.length = Profile::linear(1000.0 - 100.0 * rate, 1000.0 + 400.0 * rate, 500.0,
                                               -100.0);  // constant rate on [-100, 400] s
    // Attached at the platform's origin and the tip body's centre of mass: the reel's reaction
    // turns neither body (with the 1 m offsets it would, and the tether would then be pulled).
    s.links[1].attachment = VectorProfile::constant(Vec3::Zero());
    s.links[2].rigid.center_of_mass.setZero();
    const Model model = compile(s);
    SimulationSpec sim;
    sim.duration = 300.0;
    sim.output_interval = 50.0;
    sim.rtol = sim.atol = 1e-11;
    const testing::Series run = testing::runSeries(model, initialState(model), sim);
    ASSERT_TRUE(run.result.ok) << run.result.error;
    const double flux = 4.9e-3 * rate * rate;
    for (size_t i = 0; i < run["time_s"].size(); ++i) {
      EXPECT_NEAR(run["tether.tension_base_n"][i], 0.0, 1e-9 * flux);
      EXPECT_NEAR(run["tether.tension_tip_n"][i], 0.0, 1e-9 * flux);
      EXPECT_NEAR(run["tether.reel_force_n"][i], -flux, 1e-9 * flux);
    }
    Workspace ws(model);
    const TetherOutputs o = outputsAt(model, 0.0, initialState(model), ws);
    std::printf("rate %+.0f m/s: reel force %.9g N (-rho ldot^2 = %.9g), f_l %.9g N\n", rate,
                o.reel_force, -flux, o.length_force);
    EXPECT_NEAR(o.length_force, 0.5 * flux, 1e-9 * flux);
  }
}

// During deployment the multiplier at a tether's root carries rho ldot v_s, the momentum the
// deployer's Lagrangian gives the stowed tether it pays out: 37.7 N along-track at 1 m/s in this
// 289 km orbit, as large as the tension. The joint force reported is the deployer's force on the
// tether (T 19): along-track it is only what turns the tether against the Coriolis force on the
// tip body and the paid-out tether, at most 2 n ldot (m_2 + rho l) = 1.17 N here.
TEST(TetherForces, DeployingJointForceCarriesNoOrbitalMomentum) {
  SystemSpec s = testing::stss3(1000.0, 1, FirstLinkMode::kPinned);
  s.links[1].tether.length = Profile::linear(900.0, 2000.0, 1100.0, -100.0);  // 1 m/s
  s.links[1].initial.longitudinal_equilibrium = true;
  const Model model = compile(s);
  Workspace ws(model);
  VecX ydot(model.stateSize());
  const VecX y = initialState(model);
  evaluateDerivative(model, ws, 0.0, y.data(), ydot.data());
  const Vec3 along_track = ws.data().orbit_state.v.normalized();
  const double n = model.orbit.meanMotion(), coriolis = 2 * n * 1.0 * (500.0 + 4.9e-3 * 1000.0);
  const double spurious = 4.9e-3 * 1.0 * stowedVelocity(model, ws, 1).dot(along_track);
  const double f = jointForce(model, ws, 1).dot(along_track);
  std::printf("along-track joint force %.6g N (Coriolis bound %.4g N; multiplier %.6g N)\n", f,
              coriolis, ws.data().links[1].lambda.dot(along_track));
  EXPECT_LT(std::abs(f), coriolis);
  EXPECT_NEAR(ws.data().links[1].lambda.dot(along_track) - f, spurious, 1e-9 * spurious);
}

// A tension-only tether paying out at 5 m/s from a deployer whose brake grips at once (100 N at
// t = 0: the tether's material decelerates at 1 m/s^2 while the tip body does not): with one
// longitudinal mode the tether moves as a whole, and its momentum balance needs a push of 1.7 N
// at the tip (the joint holds the tether back through the tip body). A cable cannot push: the
// load cells read the pull alone (T 20a), never below 0, and the push is reported. With two
// longitudinal modes the tip end is free to lag, and no push remains (measured 0).
TEST(TetherForces, TensionOnlyEndsReadNoPush) {
  const std::string yaml = R"(name: brake-grip
orbit: {altitude_km: 289, first_link: pinned}
links:
  - name: station
    rigid: {mass_kg: 90000, inertia_kgm2: [[1.1e6, 0, 0], [0, 8.6e6, 0], [0, 0, 8.3e6]]}
  - name: tether
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      tension_only: true
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: constant, length_m: 1000}
      reel: {mode: tension, max_length_m: 25000, min_length_m: 100, initial_rate_m_s: 5,
             min_tension_n: 100, max_tension_n: 200, spool_mass_kg: 20}
    initial: {longitudinal_m: equilibrium}
  - name: subsatellite
    rigid: {mass_kg: 500, inertia_kgm2: [[200, 0, 0], [0, 400, 0], [0, 0, 400]]}
simulation: {duration_s: 20, output_interval_s: 0.5}
)";
  double push[2] = {0.0, 0.0};
  for (int modes : {1, 2}) {
    const LoadedScenario sc = parseScenario(
        yaml, "brake.yaml", {"links.tether.tether.modes.longitudinal=" + std::to_string(modes)});
    const Model model = compileScenario(sc);
    const OutputTable table(model);
    RunStatistics stats(model, table.columns());
    Workspace ws(model);
    std::vector<double> row;
    double lowest_end_force = 1e300;
    SimulationCallbacks cb;
    cb.output = [&](double t, const double* y) {
      table.row(model, ws, t, y, row);
      stats.add(row);
      const TetherOutputs o = tetherOutputs(model, ws, 1);
      lowest_end_force = std::min({lowest_end_force, o.end_force_base, o.end_force_tip});
      EXPECT_GE(o.tension_base, 0.0);
      EXPECT_GE(o.tension_tip, 0.0);
      EXPECT_DOUBLE_EQ(o.end_push, std::max(0.0, -std::min(o.end_force_base, o.end_force_tip)));
      return true;
    };
    SimulationSpec sim = sc.spec.simulation;
    const SimulationResult r = simulate(model, sim, scenarioInitialState(sc, model), cb);
    ASSERT_TRUE(r.ok) << r.error;
    push[modes - 1] = stats.max_end_push;
    std::printf(
        "%d longitudinal mode(s): lowest end force %.4g N, max push %.4g N, min tension %g N\n",
        modes, lowest_end_force, stats.max_end_push, stats.min_tension);
    EXPECT_GE(stats.min_tension, 0.0);
    EXPECT_DOUBLE_EQ(stats.max_end_push, std::max(0.0, -lowest_end_force));
  }
  EXPECT_GT(push[0], 1.0);
  EXPECT_LT(push[1], 0.05 * push[0]);
}

// The slack share of the length against its closed form. With two longitudinal modes (U_1 = xi,
// U_2 = P_3 = (5 xi^3 - 3 xi) / 2) and no transverse deflection, eps = (d_1 + d_2 (15 xi^2 - 3)
// / 2) / l, not positive for xi <= xi_0 = sqrt((3 - 2 d_1 / d_2) / 15) when d_2 > 0. Between
// the 65 probes the strain is taken as linear: the error is that of the one interval holding
// xi_0, below its curvature's (15 d_2 / l) (1/64)^2 / 8 over the slope, about 1e-4 here.
TEST(TetherForces, SlackFractionIsTheShareOfTheLengthWithoutStrain) {
  SystemSpec spec = testing::stss3(2000.0, 2, FirstLinkMode::kPinned);
  spec.links[1].tether.n_in_plane = spec.links[1].tether.n_out_of_plane = 0;
  spec.links[1].tether.tension_only = true;
  const Model model = compile(spec);
  Workspace ws(model);
  const int ux = model.links[1].layout.modal.start;
  for (const double d1 : {-0.04, 0.0, 0.02}) {
    VecX y = initialState(model);
    const double d2 = 0.03;  // [m]
    y[ux] = d1;
    y[ux + 1] = d2;
    const TetherOutputs o = outputsAt(model, 0.0, y, ws);
    const double xi0 = std::sqrt((3.0 - 2.0 * d1 / d2) / 15.0);
    EXPECT_NEAR(o.slack_fraction, xi0, 2e-4) << d1;
    EXPECT_NEAR(o.min_strain, (d1 - 1.5 * d2) / 2000.0, 1e-18);  // at xi = 0
  }
  VecX y = initialState(model);
  y[ux] = 0.01;  // uniform strain: taut everywhere, then slack everywhere
  EXPECT_EQ(outputsAt(model, 0.0, y, ws).slack_fraction, 0.0);
  y[ux] = -0.01;
  EXPECT_EQ(outputsAt(model, 0.0, y, ws).slack_fraction, 1.0);
}

}  // namespace
}  // namespace tethys
