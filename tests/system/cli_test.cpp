// The tethys program as a user runs it: exit codes (0 success, 2 bad input with nothing written,
// 3 a run that failed part way and kept its results), the output files and the figures.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_process.hpp"

namespace fs = std::filesystem;

namespace tethys {
namespace {

const std::string kExe = TETHYS_EXE;
const fs::path kScenarios = fs::path(TETHYS_SOURCE_DIR) / "scenarios";

using test::finish;
using test::freshDir;
using test::Invocation;
using test::run;
using test::start;
using test::summary;

Invocation sh(const std::string& args) {
  const fs::path log = fs::temp_directory_path() / "tethys_cli_test.log";
  const int status = std::system((kExe + " " + args + " > " + log.string() + " 2>&1").c_str());
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  return {WEXITSTATUS(status), ss.str()};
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
  // A value from --set is located by its argument.
  EXPECT_NE(r.out.find("--set links.tether.tether.ea_n=-5"), std::string::npos) << r.out;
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
  // What the results cover is the last row, not how far the integrator got (a failed run once
  // reported t_end_s = 5.68e139 with one row written).
  std::ifstream f(d / "timeseries.csv");
  std::string line, last;
  while (std::getline(f, line)) last = line;
  EXPECT_DOUBLE_EQ(std::stod(last.substr(0, last.find(','))), s["t_end_s"].get<double>());
  EXPECT_LE(s["t_end_s"].get<double>(), s["t_integrated_s"].get<double>());
  EXPECT_EQ(s["status"], "stopped");
}

// A tether through roll 90 deg (its pitch-roll angles' singularity in a fixed chart) runs on:
// it changes chart (theory.md 3.6), which summary.json counts.
TEST(Cli, TetherThroughRollNinetyRunsOn) {
  const fs::path d = freshDir("singular");
  const Invocation r =
      sh("run " + (kScenarios / "oedipus-spin.yaml").string() + " -o " + d.string() +
         " --quiet --set links.tether.initial.roll_deg=80 --set "
         "links.tether.initial.roll_rate_deg_s=0.5"
         " --set links.satellite2.initial.roll_deg=80");
  EXPECT_EQ(r.code, 0) << r.out;
  const auto s = summary(d);
  EXPECT_TRUE(s["ok"].get<bool>());
  EXPECT_GE(s["chart_switches"].get<long>(), 1);
}

TEST(Cli, CheckPrintsTheModel) {
  const Invocation r = sh("check " + (kScenarios / "stss-3body-stationkeeping.yaml").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("degrees of freedom: 11"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("static equilibrium stretch"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fastest"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("length constant"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("explicit Runge-Kutta (Dormand-Prince 5(4))"), std::string::npos) << r.out;
  // The default method is auto; a reel's length is a state, not constant.
  const Invocation reel =
      sh("check " + (kScenarios / "stss-3body-controlled-retrieval.yaml").string() +
         " --set simulation.integrator.method=auto");
  EXPECT_EQ(reel.code, 0) << reel.out;
  EXPECT_NE(reel.out.find("length reel-controlled (rate mode"), std::string::npos) << reel.out;
  EXPECT_NE(reel.out.find(", auto (explicit"), std::string::npos) << reel.out;
}

// `tethys check` warns of a tension-only tether whose static tension a wave slower than its
// pay-out unloads (the light deployment of docs/validation.md: 0.69 mN, 0.34 mm/s against 0.3
// m/s), and not of the shipped tension-only scenarios (BICEPS: 8.4 N from 10 m; OEDIPUS: a
// constant length).
TEST(Cli, CheckWarnsOfALightTetherWhoseSlackDependsOnTheModes) {
  const fs::path light =
      fs::path(TETHYS_SOURCE_DIR) / "scripts" / "cases" / "light-tether-deployment.yaml";
  const Invocation r = sh("check " + light.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: tether tether: its static tension at t = 0, 0.00069 N, is "
                       "unloaded by a longitudinal wave of particle speed T / sqrt(EA rho) = "
                       "0.000341 m/s, less than its pay-out speed (0.3 m/s)"),
            std::string::npos)
      << r.out;
  for (const char* quiet : {"biceps-cartwheel-deployment.yaml", "oedipus-spin.yaml"}) {
    const Invocation q = sh("check " + (kScenarios / quiet).string());
    EXPECT_EQ(q.code, 0) << q.out;
    EXPECT_EQ(q.out.find("warning"), std::string::npos) << q.out;
  }
}

// integrator.max_steps ends a run (exit 3, results kept) with what held its steps: OEDIPUS with
// its tether started 0.5 m short (strain -5e-4, slack) stops after 50 steps with the step, the
// coordinate whose error sets it and the slack share of the tether there.
TEST(Cli, StepLimitEndsTheRunWithWhatHeldTheSteps) {
  const fs::path d = freshDir("max-steps");
  const Invocation r = run({"run", (kScenarios / "oedipus-spin.yaml").string(), "-o", d.string(),
                            "--quiet", "--set", "simulation.integrator.max_steps=50", "--set",
                            "links.tether.initial.longitudinal_m=[-0.5]"});
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(
      r.out.find(" after 50 steps, its limit (simulation.integrator.max_steps): the step is "),
      std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("held by the error in tether."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("; tether 'tether' is slack there, over "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" % of its 1000 m"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(d / "timeseries.csv")) << r.out;
}

// Events from --set (docs/scenario.md "Events"): a time that records, and a stop 30 s after it;
// the run completes (exit 0) at the stop, and summary.json lists both.
TEST(Cli, EventsEndTheRunAndAreListed) {
  const fs::path d = freshDir("events");
  const Invocation r =
      run({"run", (kScenarios / "oedipus-spin.yaml").string(), "-o", d.string(), "--quiet", "--set",
           "events=[{name: mark, time_s: 12.5, actions: []}, {name: end, after: {event: mark, "
           "delay_s: 30}, actions: [stop]}]"});
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json s = summary(d);
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["stopped_by_event"], "end");
  ASSERT_EQ(s["events"].size(), 2u);
  EXPECT_EQ(s["events"][0]["name"], "mark");
  EXPECT_EQ(s["events"][0]["time_s"], 12.5);
  EXPECT_EQ(s["events"][1]["time_s"], 42.5);
  EXPECT_EQ(s["events"][0]["actions"], nlohmann::json::array());
  EXPECT_EQ(s["events"][1]["actions"], nlohmann::json::array({"stop"}));
  EXPECT_EQ(s["t_end_s"], 42.5);
}

// `--from DIR` continues a completed run from DIR/state.json: the two parts' time series are
// the unsplit run's, character for character (the continuation's first row is the saved run's
// last; 1234.5 s is not an output time); what does not fit is refused before anything is
// written, exit 2, with the reason.
// The STSS deployment run into DIR to `duration` [s] (exit 0 expected).
void runDeployment(const fs::path& dir, const std::string& duration) {
  const std::string scenario = (kScenarios / "stss-3body-deployment.yaml").string();
  const Invocation r = run(
      {"run", scenario, "-o", dir.string(), "-q", "--set", "simulation.duration_s=" + duration});
  ASSERT_EQ(r.code, 0) << r.out;
}

TEST(Cli, RunContinuesFromItsStateFile) {
  const fs::path whole = freshDir("from_whole"), first = freshDir("from_first"),
                 second = freshDir("from_second");
  const std::string scenario = (kScenarios / "stss-3body-deployment.yaml").string();
  runDeployment(whole, "2000");
  runDeployment(first, "1234.5");
  EXPECT_TRUE(summary(first)["continuable"].get<bool>());
  const Invocation r = run({"run", scenario, "-o", second.string(), "-q", "--from", first.string(),
                            "--set", "simulation.duration_s=2000"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(summary(second)["continued_from_s"], 1234.5);
  const auto lines = [](const fs::path& f) {
    std::vector<std::string> out;
    std::istringstream in(test::fileText(f));
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  const std::vector<std::string> a = lines(whole / "timeseries.csv"),
                                 b = lines(first / "timeseries.csv"),
                                 c = lines(second / "timeseries.csv");
  ASSERT_GE(c.size(), 3u);
  EXPECT_EQ(c[0], a[0]);      // the header
  EXPECT_EQ(c[1], b.back());  // the saved end's row
  std::vector<std::string> joined(b.begin(), b.end() - 1);
  joined.insert(joined.end(), c.begin() + 2, c.end());
  EXPECT_EQ(joined, a);
  // Refused: a duration not after the saved end, another structure, a file that is not one.
  const fs::path refused = freshDir("from_refused");
  const Invocation early = run({"run", scenario, "-o", refused.string(), "-q", "--from",
                                first.string(), "--set", "simulation.duration_s=1000"});
  EXPECT_EQ(early.code, 2);
  EXPECT_NE(early.out.find("must be after it"), std::string::npos) << early.out;
  const Invocation other =
      run({"run", scenario, "-o", refused.string(), "-q", "--from", first.string(), "--set",
           "links.tether.tether.modes.in_plane=2", "--set", "simulation.duration_s=2000"});
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.out.find("another structure"), std::string::npos) << other.out;
  const Invocation tolerance =
      run({"run", scenario, "-o", refused.string(), "-q", "--from", first.string(), "--set",
           "simulation.integrator.rtol=1e-8", "--set", "simulation.duration_s=2000"});
  EXPECT_EQ(tolerance.code, 2);
  EXPECT_NE(tolerance.out.find("settings.rtol"), std::string::npos) << tolerance.out;
  const Invocation none = run({"run", scenario, "-o", refused.string(), "-q", "--from",
                               whole.string() + "/missing", "--set", "simulation.duration_s=2000"});
  EXPECT_EQ(none.code, 2);
  EXPECT_FALSE(fs::exists(refused / "timeseries.csv"));
  // A run that did not reach its end leaves no state file (nor an old one).
  const Invocation stopped =
      run({"run", scenario, "-o", first.string(), "-q", "--set", "simulation.duration_s=2000",
           "--set", "events=[{name: end, time_s: 100, actions: [stop]}]"});
  ASSERT_EQ(stopped.code, 0) << stopped.out;
  EXPECT_FALSE(fs::exists(first / "state.json"));
}

// A time series as a run wrote it: its columns and its rows (every cell a number, NaN too).
struct Series {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  double at(size_t row, const std::string& c) const {
    return rows[row][std::find(columns.begin(), columns.end(), c) - columns.begin()];
  }
  // The row at time t exactly (rows.size() if none).
  size_t rowAt(double t) const {
    size_t j = 0;
    while (j < rows.size() && rows[j][0] != t) ++j;
    return j;
  }
};
Series readSeries(const fs::path& f) {
  Series s;
  std::istringstream in(test::fileText(f));
  std::string line;
  std::getline(in, line);
  std::istringstream header(line);
  for (std::string c; std::getline(header, c, ',');) s.columns.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    s.rows.push_back(row);
  }
  return s;
}

// A new phase from a saved state (docs/scenario.md "initial"): `initial: {state_file: DIR}`
// starts at the saved time with the saved state, under settings of its own (another output
// interval; another method); its first row is the saved end's, and it goes on as the unsplit
// run does to the integration's error (a fresh integrator: not to the bit).
TEST(Cli, ANewPhaseStartsFromASavedState) {
  const fs::path whole = freshDir("phase_whole"), first = freshDir("phase_first"),
                 second = freshDir("phase_second"), third = freshDir("phase_third");
  const std::string scenario = (kScenarios / "stss-3body-deployment.yaml").string();
  runDeployment(whole, "2000");
  runDeployment(first, "1234.5");
  const std::string from = "initial={state_file: " + fs::absolute(first).string() + "}";
  for (const auto& [dir, method] : {std::pair{second, "explicit"}, std::pair{third, "implicit"}}) {
    const Invocation r = run({"run", scenario, "-o", dir.string(), "-q", "--set", from, "--set",
                              "simulation.duration_s=2000", "--set",
                              std::string("simulation.integrator.method=") + method, "--set",
                              "simulation.output_interval_s=20"});
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_EQ(summary(dir)["start_time_s"], 1234.5);
  }
  const Series a = readSeries(whole / "timeseries.csv"), b = readSeries(first / "timeseries.csv");
  // Bounds: twice the differences measured over the 765 s at rtol = atol = 1e-9 (the explicit
  // phase: 1e-10 deg, 3.0e-7 N, 2.9e-7 deg; the implicit one, whose own error at this tolerance
  // is larger: 5.8e-9 deg, 1.4e-5 N, 2.2e-5 deg).
  const std::vector<std::pair<std::string, std::pair<double, double>>> bounds = {
      {"tether.pitch_deg", {2e-10, 1.2e-8}},
      {"tether.tension_base_n", {6e-7, 3e-5}},
      {"subsatellite.pitch_deg", {6e-7, 5e-5}}};
  for (const auto& [dir, implicit] : {std::pair{second, false}, std::pair{third, true}}) {
    const Series c = readSeries(dir / "timeseries.csv");
    ASSERT_GE(c.rows.size(), 3u);
    EXPECT_EQ(c.rows[0], b.rows.back());  // the saved state's row, at 1234.5 s
    for (size_t i = 1; i < c.rows.size(); ++i) {
      const double t = c.rows[i][0];
      const size_t j = a.rowAt(t);
      ASSERT_LT(j, a.rows.size()) << t;
      EXPECT_EQ(c.at(i, "tether.length_m"), a.at(j, "tether.length_m")) << t;
      for (const auto& [column, bound] : bounds)
        EXPECT_LE(std::abs(c.at(i, column) - a.at(j, column)),
                  implicit ? bound.second : bound.first)
            << column << " at " << t << (implicit ? " (implicit)" : "");
    }
  }
  // Refused before anything is written: another structure, and --from with it.
  const fs::path refused = freshDir("phase_refused");
  const Invocation other =
      run({"run", scenario, "-o", refused.string(), "-q", "--set", from, "--set",
           "links.tether.tether.modes.in_plane=2", "--set", "simulation.duration_s=2000"});
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.out.find("another structure"), std::string::npos) << other.out;
  EXPECT_NE(other.out.find("initial.state_file"), std::string::npos) << other.out;
  const Invocation both = run({"run", scenario, "-o", refused.string(), "-q", "--set", from,
                               "--from", first.string(), "--set", "simulation.duration_s=2000"});
  EXPECT_EQ(both.code, 2);
  EXPECT_FALSE(fs::exists(refused / "timeseries.csv"));
}

// A new phase from a state saved after a release: the saved run's parts fly on (theory.md 7.4),
// the scenario's model separated the same way, under the new phase's settings (another output
// interval) and events (its own release is refused there, at its location: the capsule flies
// free already); it goes on as the unsplit run does to the integration's error. Modes are of
// one chain: refused.
TEST(Cli, ANewPhaseGoesOnInTheSavedRunsParts) {
  const fs::path whole = freshDir("parts_whole"), first = freshDir("parts_first"),
                 second = freshDir("parts_second"), refused = freshDir("parts_refused");
  const std::string scenario = (kScenarios / "momentum-exchange-release.yaml").string();
  for (const auto& [dir, end] : {std::pair{whole, "1500"}, std::pair{first, "1000"}}) {
    const Invocation r = run({"run", scenario, "-o", dir.string(), "-q", "--set",
                              std::string("simulation.duration_s=") + end});
    ASSERT_EQ(r.code, 0) << r.out;
  }
  const std::string from = "initial={state_file: " + fs::absolute(first).string() + "}";
  const Invocation again = run({"run", scenario, "-o", refused.string(), "-q", "--set", from,
                                "--set", "simulation.duration_s=1500"});
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.out.find("flies free already"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("momentum-exchange-release.yaml:"), std::string::npos) << again.out;
  const Invocation modes = run({"modes", scenario, "-o", refused.string(), "--set", from, "--set",
                                "events=[]", "--set", "simulation.duration_s=1500"});
  EXPECT_EQ(modes.code, 2);
  EXPECT_NE(modes.out.find("in parts"), std::string::npos) << modes.out;
  EXPECT_FALSE(fs::exists(refused / "timeseries.csv"));
  const Invocation r =
      run({"run", scenario, "-o", second.string(), "-q", "--set", from, "--set", "events=[]",
           "--set", "simulation.duration_s=1500", "--set", "simulation.output_interval_s=20"});
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(summary(second)["start_time_s"], 1000.0);
  const Series a = readSeries(whole / "timeseries.csv"), c = readSeries(second / "timeseries.csv");
  // Bounds: twice the differences measured over the 500 s at rtol = atol = 1e-9 (the tether's
  // pitch 5.4e-7 deg, its tension 2.1e-3 N of 0.2 N, a line that goes slack in spikes; the
  // platform's apogee 1.0e-5 m), and one unit of the last of the 12 printed digits where they
  // were equal (the capsule, a rigid body alone on its own reference orbit: theory.md 7.4).
  const std::vector<std::pair<std::string, double>> bounds = {
      {"tether.pitch_deg", 1.1e-6},
      {"tether.tension_base_n", 4.2e-3},
      {"platform.part_apogee_radius_m", 2e-5},
      {"capsule.part_perigee_radius_m", 1e-5},
      {"capsule.pitch_deg", 1e-9}};
  ASSERT_EQ(c.rows.size(), 26u);  // (1000 s, then every 20 s to 1500 s)
  for (size_t i = 1; i < c.rows.size(); ++i) {
    const size_t j = a.rowAt(c.rows[i][0]);
    ASSERT_LT(j, a.rows.size()) << c.rows[i][0];
    for (const auto& [column, bound] : bounds)
      EXPECT_LE(std::abs(c.at(i, column) - a.at(j, column)), bound)
          << column << " at " << c.rows[i][0];
  }
}

// `tethys modes`: the table, modes.json, and the tether's pitch libration where the pendulum
// puts it (sqrt(3) n less the l / r0 correction and the couplings of Fig. 5's offset station;
// the closed forms are checked in modes_test).
TEST(Cli, ModesPrintsTheTableAndWritesModesJson) {
  const fs::path d = freshDir("modes");
  const Invocation r =
      sh("modes " + (kScenarios / "stss-3body-stationkeeping.yaml").string() + " -o " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("tether.pitch"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a relative equilibrium"), std::string::npos) << r.out;
  std::ifstream in(d / "modes.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["coordinates"].size(), 11u);
  EXPECT_FALSE(j["relative_equilibrium"].get<bool>());
  bool pitch = false;
  for (const auto& m : j["modes"])
    if (m["main_coordinates"].contains("tether.pitch")) {
      pitch = true;
      EXPECT_NEAR(m["frequency_over_n"].get<double>(), 1.72, 0.02);
    }
  EXPECT_TRUE(pitch);
  EXPECT_FALSE(fs::exists(d / "modes.json.partial"));
  EXPECT_GT(fs::file_size(d / "modes.png"), 10000u);  // (scripts/plot_modes.py)
  const Invocation bad = sh("modes " + (kScenarios / "stss-3body-stationkeeping.yaml").string() +
                            " --set links.tether.tether.ea_n=-1 -o " + (d / "bad").string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_FALSE(fs::exists(d / "bad"));
}

// `tethys equilibria`: the table with the stable equilibrium first, equilibria.json, and the
// printed --set arguments start a run there; no equilibrium from a singular start: exit 3 and
// nothing written.
TEST(Cli, EquilibriaListsThemAndARunStartsThere) {
  const fs::path d = freshDir("equilibria");
  const std::string fig5 = (kScenarios / "stss-3body-stationkeeping.yaml").string();
  const Invocation r = sh("equilibria " + fig5 + " -o " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("#1 is stable"), std::string::npos) << r.out;
  std::ifstream in(d / "equilibria.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_GT(j["equilibria"].size(), 3u);
  const nlohmann::json& first = j["equilibria"][0];
  EXPECT_TRUE(first["stable"].get<bool>());
  std::string sets;
  for (const auto& s : first["run_with"]) sets += " --set " + s.get<std::string>();
  const Invocation run = sh("run " + fig5 + " --quiet -o " + (d / "run").string() + sets +
                            " --set simulation.duration_orbits=0.1");
  EXPECT_EQ(run.code, 0) << run.out;
  const Invocation none =
      sh("equilibria " + fig5 + " --starts 0 --set links.tether.initial.roll_deg=90 -o " +
         (d / "none").string());
  EXPECT_EQ(none.code, 3) << none.out;
  EXPECT_NE(none.out.find("no equilibrium found"), std::string::npos) << none.out;
  EXPECT_FALSE(fs::exists(d / "none"));
  EXPECT_EQ(sh("equilibria " + fig5 + " --starts -1").code, 2);
}

// `tethys modes --length-sweep`: Fig. 6's tether frozen at 200, 2000 and 20000 m, each at its
// relative equilibrium. The first longitudinal mode against the spring of the linear mode
// U_1 = xi (Rayleigh-Ritz): w^2 = EA / (l (m_tip + rho l / 3)) with the station pinned, to
// 0.1 % (measured 2e-6, 8e-6, 1.2e-4: the gravity gradient's stiffening, below 1.5 (n / w)^2 =
// 3.5e-4 at 20 km); its damping
// ratio half the structural damping 0.005 (eq. 20 at the mode's own frequency); the CSV and
// the figure written; refused sweeps.
TEST(Cli, ModesLengthSweepMatchesTheLongitudinalSpring) {
  const fs::path d = freshDir("modes-sweep");
  const std::string fig6 = (kScenarios / "stss-3body-deployment.yaml").string();
  const Invocation r = sh("modes " + fig6 + " --length-sweep tether:200:20000:3 -o " + d.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(d / "modes_vs_length.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "link,length_m,mode,frequency_rad_s,frequency_over_n,growth_rate_1_s,"
            "damping_ratio,dominant");
  int checked = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 8u) << line;
    if (f[7] != "tether.long1") continue;
    const double l = std::stod(f[1]), w = std::stod(f[3]);
    const double spring = std::sqrt(61645.0 / (l * (500.0 + 0.0049 * l / 3.0)));
    std::printf("l = %.0f m: longitudinal %.9f rad/s, spring %.9f (ratio %.6f), damping %.6f\n", l,
                w, spring, w / spring, std::stod(f[6]));
    EXPECT_NEAR(w / spring, 1.0, 1e-3) << line;
    EXPECT_NEAR(std::stod(f[6]), 0.0025, 1e-5) << line;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
  EXPECT_GT(fs::file_size(d / "frequencies_vs_length.png"), 10000u);
  for (const char* bad : {"tether:20000:200:3", "tether:200:20000:1", "station:200:2000:3",
                          "tether:200:2e4", "tether:2x:2000:3"})
    EXPECT_EQ(sh("modes " + fig6 + " --length-sweep " + bad).code, 2) << bad;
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

// SIGINT and SIGTERM end the run at the next step: exit 128 + signal, the rows so far renamed
// to timeseries.csv and summary.json saying interrupted, by what and when.
TEST(Cli, SignalsEndTheRunWithItsResultsKept) {
  for (int signo : {SIGTERM, SIGINT}) {
    const fs::path d = freshDir("signal");
    const fs::path log = fs::temp_directory_path() / "tethys_cli_signal.log";
    const pid_t pid = start({"run", (kScenarios / "stss-3body-stationkeeping.yaml").string(), "-o",
                             d.string(), "--quiet", "--set", "simulation.duration_orbits=1000"},
                            log);
    // Wait until it writes rows, then interrupt it.
    for (int i = 0; i < 200 && !(fs::exists(d / "timeseries.csv.partial") &&
                                 fs::file_size(d / "timeseries.csv.partial") > 100000);
         ++i)
      usleep(50000);
    ASSERT_EQ(kill(pid, signo), 0);
    const Invocation r = finish(pid, log);
    EXPECT_EQ(r.code, 128 + signo) << r.out;
    EXPECT_NE(r.out.find("interrupted"), std::string::npos) << r.out;
    ASSERT_TRUE(fs::exists(d / "summary.json")) << r.out;
    const auto s = summary(d);
    EXPECT_EQ(s["status"], "interrupted");
    EXPECT_EQ(s["interrupted_by"], signo == SIGINT ? "SIGINT" : "SIGTERM");
    EXPECT_FALSE(s["ok"].get<bool>());
    // t_end_s is the last row's time.
    std::ifstream f(d / "timeseries.csv");
    std::string line, last;
    while (std::getline(f, line)) last = line;
    EXPECT_DOUBLE_EQ(std::stod(last.substr(0, last.find(','))), s["t_end_s"].get<double>());
    EXPECT_GT(s["t_end_s"].get<double>(), 0.0);
  }
}

// The directory name is the user's: `tethys plot` must not hand it to a shell.
TEST(Cli, PlotDoesNotRunTheDirectoryNameAsAShellCommand) {
  const fs::path base = freshDir("inject");
  const fs::path marker = base / "INJECTED";
  const fs::path d = base / ("run'; touch " + marker.string() + "; echo '");
  ASSERT_EQ(run({"run", (kScenarios / "stss-3body-stationkeeping.yaml").string(), "-o", d.string(),
                 "--quiet", "--set", "simulation.duration_s=100"})
                .code,
            0);
  const Invocation r = run({"plot", d.string()});
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_TRUE(fs::exists(d / "attitude.png"));
}

// A rerun into a folder removes the earlier run's figures (they would sit beside new data).
TEST(Cli, RerunRemovesOldFigures) {
  const fs::path d = freshDir("rerun");
  fs::create_directories(d);
  for (const char* f : {"attitude.png", "vibration.png", "tension.png", "invariants.png"})
    std::ofstream(d / f) << "old";
  ASSERT_EQ(run({"run", (kScenarios / "oedipus-spin.yaml").string(), "-o", d.string(), "--quiet",
                 "--set", "simulation.duration_s=10"})
                .code,
            0);
  for (const char* f : {"attitude.png", "vibration.png", "tension.png", "invariants.png"})
    EXPECT_FALSE(fs::exists(d / f)) << f;
}

// Files that are not scenarios are refused before they are read: /dev/zero (endless), a FIFO
// (would block), a 50 MB file (memory), each with exit 2 at once.
TEST(Cli, NonScenarioFilesAreRefusedBeforeReading) {
  const fs::path dir = freshDir("files");
  fs::create_directories(dir);
  const fs::path fifo = dir / "fifo.yaml", big = dir / "big.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
  {
    std::ofstream f(big);
    const std::string line(1023, '#');
    for (int i = 0; i < 50 * 1024; ++i) f << line << '\n';
  }
  for (const fs::path& p : {fs::path("/dev/zero"), fifo, big}) {
    const Invocation r = run({"check", p.string()});
    EXPECT_EQ(r.code, 2) << p << ": " << r.out;
    EXPECT_NE(r.out.find(p.string()), std::string::npos) << r.out;
  }
}

// A scenario's name names out/<name>: one that climbs out of out/ is refused.
TEST(Cli, ScenarioNameCannotEscapeTheOutputFolder) {
  const fs::path dir = freshDir("escape");
  fs::create_directories(dir / "work");
  const fs::path scenario = dir / "work" / "s.yaml";
  {
    std::ifstream in(kScenarios / "oedipus-spin.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    text.replace(text.find("name: oedipus-spin"), 18, "name: ../../escaped");
    std::ofstream(scenario) << text;
  }
  const Invocation r = run({"run", scenario.string(), "--quiet"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("s.yaml:"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(fs::path("out") / ".." / ".." / "escaped"));
}

// Numbers out of their range are refused (exit 2), not wrapped or run: the review's --seed -1
// and a seed past 2^64 both became 2^64 - 1; a length sweep past the 1e8 m limit ran and
// exited 3 with every row "no equilibrium".
TEST(Cli, NumbersOutOfTheirRangeAreRefused) {
  const std::string station = (kScenarios / "stss-3body-stationkeeping.yaml").string();
  for (const char* seed : {"-1", "18446744073709551616", "1e3", ""}) {
    const Invocation r = run({"equilibria", station, "--starts", "1", "--seed", seed});
    EXPECT_EQ(r.code, 2) << seed << ": " << r.out;
    EXPECT_NE(r.out.find("a seed is a whole number"), std::string::npos) << seed << r.out;
  }
  EXPECT_EQ(run({"equilibria", station, "--starts", "1", "--seed", "18446744073709551615"}).code,
            0);
  const fs::path d = freshDir("sweep_limit");
  const Invocation r =
      run({"modes", station, "--length-sweep", "tether:10:2e8:3", "-o", d.string(), "--no-figure"});
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("TO <= 1e8 m"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d));
}

}  // namespace
}  // namespace tethys
