// The integrator choices agree: explicit (Dormand-Prince 5(4)), explicit8 (Fehlberg 7(8)) and
// implicit (ARK4(3)7L[2]SA with the chain's Newton matrix, theory.md 14) on the first 300 s of
// the Fig. 5 station-keeping case; `auto` switches where the explicit steps are held by
// stability and only there (theory.md 14.5).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "../support/run_series.hpp"

namespace tethys {
namespace {

// A run from y0 by method m at rtol = atol = tol.
testing::Series runWith(const Model& model, const VecX& y0, IntegratorMethod m, double tol,
                        double duration, double output_interval) {
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = output_interval;
  sim.method = m;
  sim.rtol = sim.atol = tol;
  return testing::runSeries(model, y0, sim);
}

TEST(Integrator, MethodsAgree) {
  SystemSpec s = testing::stss3(20000.0, 1, FirstLinkMode::kPinned);
  s.links[1].initial.longitudinal_equilibrium = true;
  s.links[1].initial.in_plane = {1.0};
  for (auto& l : s.links) l.initial.pitch = 2 * kDegToRad, l.initial.roll = 1 * kDegToRad;
  const Model model = compile(s);
  const VecX y0 = initialState(model);
  std::vector<testing::Series> runs;
  for (IntegratorMethod m : {IntegratorMethod::kExplicitHigh, IntegratorMethod::kExplicit,
                             IntegratorMethod::kImplicit}) {
    const double tol = m == IntegratorMethod::kExplicitHigh ? 1e-12 : 1e-9;
    runs.push_back(runWith(model, y0, m, tol, 300.0, 50.0));
    ASSERT_TRUE(runs.back().result.ok) << runs.back().result.error;
    std::printf("method %d: %ld steps, %ld evaluations\n", static_cast<int>(m),
                runs.back().result.steps, runs.back().result.rhs_evaluations);
  }
  for (const char* col : {"station.pitch_deg", "subsatellite.roll_deg", "tether.pitch_deg",
                          "tether.long1_m", "tether.inplane1_m"}) {
    const double ref = runs[0][col].back();
    for (size_t k = 1; k < runs.size(); ++k)
      EXPECT_NEAR(runs[k][col].back(), ref, 1e-5 * std::max(1.0, std::abs(ref)))
          << col << " method " << k;
  }
}

// Events in the implicit method (theory.md 14): a reel that starts and stops paying out (two
// breakpoints with velocity jumps, the integrator restarted at each) and a tension-only tether
// that goes slack and taut again. Against explicit8 at 1e-12 over the same run.
TEST(Integrator, ImplicitAcrossBreakpointsAndSlack) {
  SystemSpec reel = testing::stss3(2000.0, 1, FirstLinkMode::kPinned);
  reel.links[1].initial.longitudinal_equilibrium = true;
  reel.links[1].tether.length = Profile::linear(2000.0, 2006.0, 600.0, 100.0);  // 1 cm/s
  SystemSpec slack = testing::stss3(1000.0, 1, FirstLinkMode::kFree);
  slack.links[1].tether.tension_only = true;
  slack.links[1].initial.longitudinal = {-2e-3};  // starts slack: compressed by 2 mm
  slack.links[1].initial.in_plane = {0.5};
  for (const SystemSpec* spec : {&reel, &slack}) {
    const Model model = compile(*spec);
    const VecX y0 = initialState(model);
    std::vector<testing::Series> runs;
    for (IntegratorMethod m : {IntegratorMethod::kExplicitHigh, IntegratorMethod::kImplicit}) {
      const double tol = m == IntegratorMethod::kExplicitHigh ? 1e-12 : 1e-9;
      runs.push_back(runWith(model, y0, m, tol, 1000.0, 250.0));
      ASSERT_TRUE(runs.back().result.ok)
          << runs.back().result.error << " method " << static_cast<int>(m);
    }
    for (const char* col : {"tether.length_m", "tether.pitch_deg", "tether.long1_m",
                            "tether.inplane1_m", "subsatellite.roll_deg"}) {
      const double ref = runs[0][col].back();
      EXPECT_NEAR(runs[1][col].back(), ref, 1e-5 * std::max(1.0, std::abs(ref)))
          << col << (spec == &reel ? " (reel)" : " (slack)");  // measured: at most 3.9e-6
    }
  }
}

// The stiff chain (bench/scenarios' with 11 links and 3 modes per direction; omega_max 14.2
// rad/s): at rtol = atol = 1e-6 the explicit steps sit at h omega_max ~ 2.8, held by stability,
// and `auto` goes on with the implicit method after its 200th step; at 1e-9 they are set by
// accuracy (h omega_max ~ 0.9) and it stays explicit; and the station-keeping case, whose
// explicit steps are far from its tether's bound, never switches. Where it switched, the result
// is the explicit run's to within what the tolerance allows.
TEST(Integrator, AutoSwitchesWhereTheExplicitStepsAreHeldByStability) {
  const Model chain = compile(testing::stiffChain(11, 3));
  const VecX y0 = initialState(chain);
  auto run = [](const Model& model, const VecX& y, IntegratorMethod m, double tol, double t) {
    testing::Series s = runWith(model, y, m, tol, t, t / 4.0);
    EXPECT_TRUE(s.result.ok) << s.result.error;
    return s;
  };
  const testing::Series loose = run(chain, y0, IntegratorMethod::kAuto, 1e-6, 200.0);
  EXPECT_GT(loose.result.implicit_from, 0.0);
  EXPECT_LT(loose.result.implicit_from, 100.0);
  EXPECT_NEAR(loose.result.fastest_elastic_frequency, 14.2, 0.2);
  EXPECT_GT(loose.result.newton_iterations, 0);
  const testing::Series reference = run(chain, y0, IntegratorMethod::kExplicit, 1e-10, 200.0);
  for (const char* col : {"tether0.pitch_deg", "body2.roll_deg", "tether2.inplane1_m"})
    EXPECT_NEAR(loose[col].back(), reference[col].back(),
                2e-4 * std::max(1.0, std::abs(reference[col].back())))
        << col;  // measured: 6e-8 deg, 1e-14 deg and 5.9e-5 m
  const testing::Series tight = run(chain, y0, IntegratorMethod::kAuto, 1e-9, 60.0);
  EXPECT_LT(tight.result.implicit_from, 0.0);
  EXPECT_EQ(tight.result.newton_iterations, 0);
  SystemSpec s = testing::stss3(20000.0, 1, FirstLinkMode::kPinned);
  s.links[1].initial.longitudinal_equilibrium = true;
  const Model station = compile(s);
  const testing::Series steady =
      run(station, initialState(station), IntegratorMethod::kAuto, 1e-6, 3000.0);
  EXPECT_LT(steady.result.implicit_from, 0.0);
  EXPECT_GT(steady.result.fastest_elastic_frequency, 0.0);
}

// A failed run says what failed: a derivative that is not finite names its first entry; a
// step that cannot go on names the coordinate whose error estimate held it, and what to try.
TEST(Integrator, FailuresSayWhatHappened) {
  SystemSpec spec = testing::stss3(1000.0, 1, FirstLinkMode::kPinned);
  spec.links[1].initial.longitudinal_equilibrium = true;  // taut from the start
  const Model model = compile(spec);
  SimulationSpec sim;
  sim.duration = 100.0;
  sim.method = IntegratorMethod::kExplicit;
  // A user load that turns non-finite at t = 30 s on the subsatellite.
  const LoadFunction bad = [](double t, const Model&, const Workspace&,
                              std::vector<LinkLoads>& loads) {
    if (t > 30.0) loads[2].force = Vec3(std::nan(""), 0.0, 0.0);
  };
  const SimulationResult r = simulate(model, sim, initialState(model), {}, bad);
  ASSERT_FALSE(r.ok);
  std::printf("%s\n", r.error.c_str());
  EXPECT_NE(r.error.find("the state derivative was not finite from the terms of link "
                         "'subsatellite'"),
            std::string::npos);
  // Tolerances below double precision: ARKODE refuses at once, and the message says why.
  sim.rtol = sim.atol = 1e-20;
  const SimulationResult s = simulate(model, sim, initialState(model), {});
  ASSERT_FALSE(s.ok);
  std::printf("%s\n", s.error.c_str());
  EXPECT_NE(s.error.find("more than double precision"), std::string::npos);
}

// `auto` after a failed explicit step (theory.md 14.5): one evaluation of the derivative fails
// (a user load that is not finite once, just after t = 30 s, as a stage can meet a state the
// model does not describe). The explicit method cannot recover from a failed evaluation (ARKODE
// flag -11); `auto` goes on from the last accepted state with the implicit method, which retries
// the step, and ends where a run without the glitch ends.
TEST(Integrator, AutoGoesOnWithTheImplicitMethodWhenTheExplicitFails) {
  SystemSpec spec = testing::stss3(1000.0, 1, FirstLinkMode::kPinned);
  spec.links[1].initial.longitudinal_equilibrium = true;
  spec.links[1].initial.in_plane = {0.5};
  const Model model = compile(spec);
  SimulationSpec sim;
  sim.duration = 100.0;
  sim.rtol = sim.atol = 1e-9;
  long glitches = 0;
  const LoadFunction glitch = [&glitches](double t, const Model&, const Workspace&,
                                          std::vector<LinkLoads>& loads) {
    if (t > 30.0 && glitches == 0) {
      ++glitches;
      loads[2].force = Vec3(std::nan(""), 0.0, 0.0);
    }
  };
  VecX end_state;
  SimulationCallbacks keep_end;
  keep_end.output = [&](double, const double* y) {
    end_state = Eigen::Map<const VecX>(y, model.stateSize());
    return true;
  };
  sim.method = IntegratorMethod::kExplicit;
  const SimulationResult reference = simulate(model, sim, initialState(model), keep_end);
  ASSERT_TRUE(reference.ok) << reference.error;
  const VecX expected = end_state;
  const SimulationResult explicit_alone = simulate(model, sim, initialState(model), {}, glitch);
  EXPECT_FALSE(explicit_alone.ok);
  EXPECT_EQ(glitches, 1);
  glitches = 0;
  sim.method = IntegratorMethod::kAuto;
  const SimulationResult r = simulate(model, sim, initialState(model), keep_end, glitch);
  ASSERT_TRUE(r.ok) << r.error << " / implicit from " << r.implicit_from;
  EXPECT_EQ(glitches, 1);
  std::printf("auto: implicit from t = %.6g s, for %s\n", r.implicit_from,
              r.implicit_reason.c_str());
  EXPECT_GT(r.implicit_from, 29.0);
  EXPECT_LE(r.implicit_from, 30.0);
  EXPECT_EQ(r.implicit_reason.rfind("the explicit method failed: integrator failed at t = ", 0),
            0u);
  EXPECT_NE(r.implicit_reason.find("not finite from the terms of link 'subsatellite'"),
            std::string::npos);
  // The same end state as the run without the glitch, to the tolerance's order (rad, m).
  EXPECT_LT((end_state - expected).lpNorm<Eigen::Infinity>(), 1e-6);
}

}  // namespace
}  // namespace tethys
