// Regression runs of every shipped scenario (first 300 s of simulated time) against stored
// answers in tests/regression/<scenario>.json: every output column at t = 100, 200, 300 s within
// 1e-4 of the column's scale plus 1e-9 absolute plus twice the run's own integration error, and
// the integrator's step count within 20 %.
// Why: builds that differ only in rounding (reordered arithmetic, -O1 against -O3, FMA) take
// different adaptive step sequences, and their outputs differ by about the integration error at
// the scenario's tolerance. For most columns that is below 1e-4 of the column's scale (after
// 300 s at rtol 1e-9: up to 5e-6, OEDIPUS angmom_dev_y, 70.96936 vs 70.96971). For a column
// whose whole signal is near the absolute tolerance it is not: the controlled retrieval's
// subsatellite.roll_deg (3e-5 deg at most) is off by 8e-8 to 9e-8 deg at t = 300 s at its
// rtol = atol = 1e-9 against runs at 1e-11 and 1e-12, and two rounding variants of the same code
// differed by 7.6e-9 and 1.5e-8 deg, above 1e-4 of that scale (3e-9). So each row's bound also
// takes the integration error of the run, estimated as the difference between the run and the
// same run at tolerances 100 times tighter: a change of the physics larger than the integration
// error still fails.
// The stored answers were produced by this test itself with TETHYS_UPDATE_REGRESSION=1 on the
// Release build (see tests/regression/README.md); regenerate them only for an intended change
// of the physics or the integrator, and say why in the commit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tethys/outputs.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace fs = std::filesystem;

namespace tethys {
namespace {

constexpr double kDuration = 300.0;  // [s]
const std::vector<double> kTimes = {100.0, 200.0, 300.0};

// tolerance_scale multiplies the scenario's rtol and atol.
nlohmann::json runScenario(const std::string& name, double tolerance_scale = 1.0) {
  const fs::path file = fs::path(TETHYS_SOURCE_DIR) / "scenarios" / (name + ".yaml");
  LoadedScenario sc = loadScenario(
      file.string(), {"simulation.duration_s=300", "simulation.output_interval_s=100"});
  sc.spec.simulation.rtol *= tolerance_scale;
  sc.spec.simulation.atol *= tolerance_scale;
  const Model model = compileScenario(sc);
  const OutputTable table(model);
  Workspace ws(model);
  std::vector<double> row;
  nlohmann::json rows = nlohmann::json::array();
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    if (t > 0.0) {
      table.row(model, ws, t, y, row);
      nlohmann::json r;
      for (size_t i = 0; i < row.size(); ++i) r[table.columns()[i]] = row[i];
      rows.push_back(r);
    }
    return true;
  };
  const SimulationResult res = simulate(model, sc.spec.simulation, initialState(model), cb);
  nlohmann::json out;
  out["ok"] = res.ok;
  out["steps"] = res.steps;
  out["rows"] = rows;
  return out;
}

class Regression : public ::testing::TestWithParam<std::string> {};

TEST_P(Regression, MatchesStoredAnswer) {
  const std::string name = GetParam();
  const fs::path stored = fs::path(TETHYS_SOURCE_DIR) / "tests" / "regression" / (name + ".json");
  const nlohmann::json now = runScenario(name);
  ASSERT_TRUE(now["ok"].get<bool>());
  if (std::getenv("TETHYS_UPDATE_REGRESSION")) {
    std::ofstream(stored) << now.dump(1) << "\n";
    GTEST_SKIP() << "stored " << stored;
  }
  std::ifstream f(stored);
  ASSERT_TRUE(f) << "no stored answer " << stored;
  const nlohmann::json ref = nlohmann::json::parse(f);
  const double steps = now["steps"].get<double>(), ref_steps = ref["steps"].get<double>();
  EXPECT_NEAR(steps / ref_steps, 1.0, 0.2) << "steps " << steps << " vs stored " << ref_steps;
  ASSERT_EQ(now["rows"].size(), ref["rows"].size());
  const nlohmann::json tight = runScenario(name, 1e-2);  // the integration error's estimate
  ASSERT_TRUE(tight["ok"].get<bool>());
  ASSERT_EQ(tight["rows"].size(), ref["rows"].size());
  for (const auto& [col, _] : ref["rows"][0].items()) {
    double scale = 0.0;
    for (const auto& r : ref["rows"]) scale = std::max(scale, std::abs(r[col].get<double>()));
    for (size_t i = 0; i < ref["rows"].size(); ++i) {
      ASSERT_TRUE(now["rows"][i].contains(col)) << col;
      const double a = now["rows"][i][col].get<double>(), b = ref["rows"][i][col].get<double>();
      const double integration_error = std::abs(a - tight["rows"][i][col].get<double>());
      EXPECT_LE(std::abs(a - b), 1e-4 * scale + 1e-9 + 2.0 * integration_error)
          << name << " " << col << " at t = " << kTimes[i] << ": " << a << " vs stored " << b;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, Regression,
    ::testing::Values("stss-3body-stationkeeping", "stss-3body-deployment", "stss-3body-retrieval",
                      "stss-5body-deployment", "biceps-cartwheel-deployment", "oedipus-spin",
                      "stss-3body-controlled-retrieval", "stss-3body-tension-deployment",
                      "offset-control-libration", "stss-3body-drag", "edt-deorbit"),
    [](const auto& info) {
      std::string n = info.param;
      for (char& c : n)
        if (c == '-') c = '_';
      return n;
    });

}  // namespace
}  // namespace tethys
