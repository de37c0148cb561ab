// Inputs that once read out of bounds or had undefined behaviour (found under ASan/UBSan by an
// outside review); this test runs in the sanitizer build too (`make test`, label unit):
//  - a `table` profile evaluated from the left at its last knot (the step that lands on it);
//  - tethers with no modes in one, two or all three directions (the docs allow 0);
//  - a non-finite state, whose mass matrices are NaN: a non-finite derivative, not an abort.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "../support/paper_systems.hpp"
#include "../support/random_chain.hpp"
#include "../support/run_series.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/errors.hpp"

namespace tethys {
namespace {

// Integrates a model from its initial state for `duration` with outputs every `dt`.
testing::Series shortRun(const Model& model, double duration, double dt) {
  SimulationSpec sim;
  sim.duration = duration;
  sim.output_interval = dt;
  return testing::runSeries(model, initialState(model), sim);
}

// A Workspace's caches are laid out for the Model it was made for: another Model's state (here
// 5 links against 3, read with the 3-link slices) would be read out of bounds. Refused at every
// evaluation's start, also for a copy of the same Model (a copy is another Model).
TEST(MemorySafety, WorkspaceOfAnotherModelIsRefused) {
  const Model small = compile(testing::stss3(2000.0, 1, FirstLinkMode::kPinned));
  const Model large = compile(testing::benchmarkChain(5, 1));
  Workspace ws(small);
  const VecX y = initialState(large);
  VecX ydot(large.stateSize());
  EXPECT_THROW(evaluateDerivative(large, ws, 0.0, y.data(), ydot.data()), std::invalid_argument);
  EXPECT_THROW(computePositions(large, ws, 0.0, y.data()), std::invalid_argument);
  const Model copy = small;
  const VecX y_small = initialState(small);
  VecX ydot_small(small.stateSize());
  EXPECT_THROW(evaluateDerivative(copy, ws, 0.0, y_small.data(), ydot_small.data()),
               std::invalid_argument);
  EXPECT_TRUE(evaluateDerivative(small, ws, 0.0, y_small.data(), ydot_small.data()));
}

TEST(MemorySafety, TableProfileAtItsKnotsFromBothSides) {
  // Clamped spline through (0, 100), (100, 200), (200, 300) with zero end slopes.
  const Profile p = Profile::table({0.0, 100.0, 200.0}, {100.0, 200.0, 300.0});
  for (double t : {0.0, 100.0, 200.0}) {
    const ProfileSample left = p(t, ProfileSide::kBefore), right = p(t, ProfileSide::kAfter);
    EXPECT_NEAR(left.value, 100.0 + t, 1e-9) << t;  // a spline interpolates its knots
    EXPECT_NEAR(right.value, 100.0 + t, 1e-9) << t;
  }
  // From the left at the end the last segment's end slope (zero, clamped); after it, held.
  EXPECT_NEAR(p(200.0, ProfileSide::kBefore).rate, 0.0, 1e-12);
  EXPECT_EQ(p(200.0, ProfileSide::kAfter).rate, 0.0);
  EXPECT_EQ(p(250.0, ProfileSide::kBefore).value, 300.0);
}

TEST(MemorySafety, TableLengthRunsThroughItsLastKnot) {
  SystemSpec s = testing::stss3(200.0, 1, FirstLinkMode::kPinned);
  s.links[1].tether.length = Profile::table({0.0, 100.0, 200.0}, {200.0, 260.0, 300.0});
  s.links[1].initial.longitudinal_equilibrium = true;
  s.links[1].tether.tension_only = true;  // (a fast reel may slacken the short tether)
  const testing::Series run = shortRun(compile(s), 250.0, 50.0);
  ASSERT_TRUE(run.result.ok) << run.result.error;
  EXPECT_NEAR(run["tether.length_m"].back(), 300.0, 1e-9);
}

class ZeroModes : public ::testing::TestWithParam<std::array<int, 3>> {};

TEST_P(ZeroModes, EvaluatesAndIntegrates) {
  const auto [nx, ny, nz] = GetParam();
  SystemSpec s = testing::stss3(1000.0, 1, FirstLinkMode::kFree);
  TetherSpec& t = s.links[1].tether;
  t.n_longitudinal = nx;
  t.n_in_plane = ny;
  t.n_out_of_plane = nz;
  if (nx > 0) s.links[1].initial.longitudinal_equilibrium = true;
  s.links[1].initial.pitch = 2.0 * kDegToRad;
  const Model model = compile(s);
  for (bool tension_only : {false, true}) {
    SystemSpec st = s;
    st.links[1].tether.tension_only = tension_only;
    const testing::Series run = shortRun(compile(st), 20.0, 10.0);
    ASSERT_TRUE(run.result.ok) << run.result.error;
    EXPECT_TRUE(std::isfinite(run["energy_rel_j"].back()));
  }
  EXPECT_EQ(model.nvel, 3 + 3 + 2 + nx + ny + nz + 3);
}

INSTANTIATE_TEST_SUITE_P(Directions, ZeroModes,
                         ::testing::Values(std::array<int, 3>{0, 0, 0}, std::array<int, 3>{1, 0, 0},
                                           std::array<int, 3>{1, 1, 0}, std::array<int, 3>{1, 0, 2},
                                           std::array<int, 3>{2, 2, 0}));

TEST(MemorySafety, TransverseModesWithoutLongitudinalAreRefused) {
  SystemSpec s = testing::stss3(1000.0, 1, FirstLinkMode::kFree);
  s.links[1].tether.n_longitudinal = 0;
  EXPECT_THROW(compile(s), SpecError);
}

TEST(MemorySafety, NonFiniteStateGivesNonFiniteDerivative) {
  for (int modes : {1, 4}) {  // fixed-size and dynamic per-link solvers
    const Model model = compile(testing::stss3(1000.0, modes, FirstLinkMode::kPinned));
    Workspace ws(model);
    VecX y = initialState(model), ydot(model.stateSize());
    y[model.links[1].layout.attitude.start] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(evaluateDerivative(model, ws, 0.0, y.data(), ydot.data())) << modes;
  }
}

}  // namespace
}  // namespace tethys
