// The integrator choices agree: explicit (Dormand-Prince 5(4)), explicit8 (Fehlberg 7(8)) and
// implicit (ARK DIRK with a dense Newton solver) on the first 300 s of the Fig. 5 station-keeping
// case.
#include <gtest/gtest.h>

#include "../support/paper_systems.hpp"
#include "../support/run_series.hpp"

namespace tethys {
namespace {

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
    SimulationSpec sim;
    sim.duration = 300.0;
    sim.output_interval = 50.0;
    sim.method = m;
    sim.rtol = sim.atol = m == IntegratorMethod::kExplicitHigh ? 1e-12 : 1e-9;
    runs.push_back(testing::runSeries(model, y0, sim));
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

}  // namespace
}  // namespace tethys
