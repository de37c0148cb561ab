// The tethys program as a user runs it: exit codes (0 success, 2 bad input with nothing written,
// 3 a run that failed part way and kept its results), the output files and the figures.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace fs = std::filesystem;

namespace {

const std::string kExe = TETHYS_EXE;
const fs::path kScenarios = fs::path(TETHYS_SOURCE_DIR) / "scenarios";

struct Invocation {
  int code;
  std::string out;
};

Invocation sh(const std::string& args) {
  const fs::path log = fs::temp_directory_path() / "tethys_cli_test.log";
  const int status = std::system((kExe + " " + args + " > " + log.string() + " 2>&1").c_str());
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  return {WEXITSTATUS(status), ss.str()};
}

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tethys_cli_" + name);
  fs::remove_all(d);
  return d;
}

nlohmann::json summary(const fs::path& dir) {
  std::ifstream f(dir / "summary.json");
  return nlohmann::json::parse(f);
}

TEST(Cli, VersionAndHelp) {
  EXPECT_EQ(sh("--version").code, 0);
  const Invocation r = sh("run --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--set"), std::string::npos);
}

TEST(Cli, RunWritesTimeSeriesAndSummary) {
  const fs::path d = freshDir("ok");
  const Invocation r = sh("run " + (kScenarios / "stss-3body-stationkeeping.yaml").string() +
                          " -o " + d.string() + " --set simulation.duration_s=300 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(d / "timeseries.csv.partial"));
  const auto s = summary(d);
  EXPECT_TRUE(s["ok"].get<bool>());
  EXPECT_TRUE(s["error"].is_null());
  EXPECT_NEAR(s["t_end_s"].get<double>(), 300.0, 1e-9);
  EXPECT_EQ(s["dof"].get<int>(), 11);
  std::ifstream f(d / "timeseries.csv");
  std::string header;
  std::getline(f, header);
  for (const char* col :
       {"time_s", "orbits", "station.pitch_deg", "station.yaw_deg", "tether.length_m",
        "tether.long1_m", "tether.inplane1_m", "tether.stretch_tip_m", "tether.tension_base_n",
        "tether.reel_force_n", "tether.slack", "subsatellite.joint_force_x_n", "energy_j",
        "angmom_z", "energy_rel_j", "orbit_radius_m", "true_anomaly_deg"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  int rows = 0;
  for (std::string line; std::getline(f, line);) ++rows;
  EXPECT_EQ(rows, 31);  // t = 0, 10, ..., 300 s
}

TEST(Cli, BadScenarioExits2AndWritesNothing) {
  const fs::path d = freshDir("bad");
  const Invocation r = sh("run " + (kScenarios / "oedipus-spin.yaml").string() + " -o " +
                          d.string() + " --set links.tether.tether.ea_n=-5");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("oedipus-spin.yaml:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("links.tether.tether.ea_n"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d));
  const Invocation u = sh("run " + (kScenarios / "oedipus-spin.yaml").string() + " -o " +
                          d.string() + " --set links.nope.x=1");
  EXPECT_EQ(u.code, 2) << u.out;
  EXPECT_NE(u.out.find("unknown link 'nope'"), std::string::npos) << u.out;
  EXPECT_FALSE(fs::exists(d));
}

TEST(Cli, SlackTetherStopsTheRunWithExit3AndKeepsResults) {
  const fs::path d = freshDir("slack");
  // Start the station tether unstretched and contracting: it is slack at once.
  const Invocation r =
      sh("run " + (kScenarios / "stss-3body-stationkeeping.yaml").string() + " -o " + d.string() +
         " --quiet --set links.tether.initial.longitudinal_m=[0.5] "
         "--set links.tether.initial.longitudinal_rate_m_s=[-1]");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("went slack"), std::string::npos) << r.out;
  const auto s = summary(d);
  EXPECT_FALSE(s["ok"].get<bool>());
  EXPECT_NE(s["error"].get<std::string>().find("tension_only"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "timeseries.csv"));
}

TEST(Cli, TetherSingularityStopsWithAClearMessage) {
  const fs::path d = freshDir("singular");
  const Invocation r =
      sh("run " + (kScenarios / "oedipus-spin.yaml").string() + " -o " + d.string() +
         " --quiet --set links.tether.initial.roll_deg=80 --set "
         "links.tether.initial.roll_rate_deg_s=0.5"
         " --set links.satellite2.initial.roll_deg=80");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("singular"), std::string::npos) << r.out;
  EXPECT_FALSE(summary(d)["ok"].get<bool>());
}

TEST(Cli, CheckPrintsTheModel) {
  const Invocation r = sh("check " + (kScenarios / "stss-3body-stationkeeping.yaml").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("degrees of freedom: 11"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("static equilibrium stretch"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fastest"), std::string::npos) << r.out;
}

TEST(Cli, PlotWritesTheFigures) {
  const fs::path d = freshDir("plot");
  ASSERT_EQ(sh("run " + (kScenarios / "stss-3body-deployment.yaml").string() + " -o " + d.string() +
               " --quiet --set simulation.duration_s=600")
                .code,
            0);
  const Invocation r = sh("plot " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"attitude.png", "vibration.png", "tension.png", "invariants.png"})
    EXPECT_GT(fs::file_size(d / f), 10000u) << f;
}

}  // namespace
