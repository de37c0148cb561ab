// What the program does with a folder the user named, which may hold anything or be shared:
// a full disk (a file size limit, ulimit -f, fails writes as a full disk does) leaves nothing
// that looks complete; a second run into a folder a run is writing is refused before it touches
// anything; symlinks planted under every name a command writes are replaced, never written
// through; what `tethys view` reads there is bounded (no hang on a FIFO, a file of any size read
// in what the page holds) and refused with the file to blame.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli_process.hpp"

namespace tethys::test {
namespace {

namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(TETHYS_SOURCE_DIR) / "scenarios";
const std::string kStation = (kScenarios / "stss-3body-stationkeeping.yaml").string();

// Two limits and two lengths: the rows fail while running (a long run past 200 kB) or only when
// the files are flushed at the end (a short one whose rows fit in the stdio buffer, past 3 kB).
TEST(OutputSafety, FullDiskExits4AndLeavesNothingComplete) {
  for (const auto& [limit, duration] :
       {std::pair{200000L, "simulation.duration_s=3000"}, {3000L, "simulation.duration_s=20"}}) {
    const fs::path d = freshDir("full");
    const Invocation r = run({"run", kStation, "-o", d.string(), "--quiet", "--set", duration},
                             {.file_size = limit});
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_NE(r.out.find("File too large"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("nothing in"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(d / "summary.json")) << duration;
    EXPECT_FALSE(fs::exists(d / "timeseries.csv")) << duration;
    EXPECT_FALSE(fs::exists(d / "geometry.bin")) << duration;
  }
}

// A run into a folder another run is writing: refused (exit 2, the reason, nothing touched);
// the first run's files stay whole (the review found 1.4 million NUL bytes and rows of two
// widths when the second truncated the first's time series).
TEST(OutputSafety, ASecondRunIntoABusyFolderIsRefused) {
  const fs::path d = freshDir("busy");
  const fs::path log = fs::temp_directory_path() / "tethys_cli_busy.log";
  const pid_t first = start(
      {"run", kStation, "-o", d.string(), "--quiet", "--set", "simulation.duration_orbits=1000"},
      log);
  for (int i = 0; i < 200 && !(fs::exists(d / "timeseries.csv.partial") &&
                               fs::file_size(d / "timeseries.csv.partial") > 100000);
       ++i)
    usleep(50000);
  const uintmax_t before = fs::file_size(d / "timeseries.csv.partial");
  const Invocation second =
      run({"run", kStation, "-o", d.string(), "--quiet", "--set", "simulation.duration_s=100"});
  EXPECT_EQ(second.code, 2) << second.out;
  EXPECT_NE(second.out.find("is in use"), std::string::npos) << second.out;
  EXPECT_GE(fs::file_size(d / "timeseries.csv.partial"), before);  // (not truncated)
  ASSERT_EQ(kill(first, SIGTERM), 0);
  EXPECT_EQ(finish(first, log).code, 128 + SIGTERM);
  const std::string csv = fileText(d / "timeseries.csv");
  EXPECT_EQ(csv.find('\0'), std::string::npos);
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const auto width = std::count(line.begin(), line.end(), ',');
  long rows = 0;
  while (std::getline(lines, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), width) << "row " << rows;
    ++rows;
  }
  EXPECT_GT(rows, 100);
  EXPECT_EQ(summary(d)["status"], "interrupted");
}

// Every name a command writes, planted as a symlink to a file of its own: the commands succeed
// and every target keeps its text (the review overwrote ~/victim through timeseries.csv.partial,
// geometry.bin.partial, view.html.partial, modes.json.partial, equilibria.json.partial and
// attitude.png).
TEST(OutputSafety, SymlinksInTheFolderAreReplacedNotWrittenThrough) {
  const fs::path base = freshDir("symlinks");
  const fs::path victims = base / "victims", d = base / "run", m = base / "modes",
                 e = base / "equilibria", l = base / "sweep";
  for (const fs::path& p : {victims, d, m, e, l}) fs::create_directories(p);
  std::vector<fs::path> targets;
  auto plant = [&](const fs::path& dir, const std::string& name) {
    const fs::path target = victims / (dir.filename().string() + "_" + name);
    std::ofstream(target) << "precious";
    fs::create_symlink(target, dir / name);
    targets.push_back(target);
  };
  for (const char* name :
       {"timeseries.csv.partial", "geometry.bin.partial", "summary.json.partial", "timeseries.csv",
        "geometry.bin", "summary.json", "view.html", "view.html.partial", "attitude.png",
        "attitude.png.partial", "tension.png", "invariants.png"})
    plant(d, name);
  for (const char* name : {"modes.json", "modes.json.partial", "modes.png"}) plant(m, name);
  for (const char* name : {"equilibria.json", "equilibria.json.partial"}) plant(e, name);
  for (const char* name : {"modes_vs_length.csv", "frequencies_vs_length.png"}) plant(l, name);
  const std::string set = "simulation.duration_s=60";
  EXPECT_EQ(run({"run", kStation, "-o", d.string(), "--quiet", "--set", set}).code, 0);
  EXPECT_EQ(run({"view", d.string()}).code, 0);
  EXPECT_EQ(run({"plot", d.string()}).code, 0);
  EXPECT_EQ(run({"modes", kStation, "-o", m.string()}).code, 0);
  EXPECT_EQ(run({"equilibria", kStation, "-o", e.string(), "--starts", "2"}).code, 0);
  EXPECT_EQ(
      run({"modes", kStation, "-o", l.string(), "--length-sweep", "tether:1000:20000:3"}).code, 0);
  for (const fs::path& t : targets) EXPECT_EQ(fileText(t), "precious") << t;
  for (const char* name : {"timeseries.csv", "summary.json", "view.html", "attitude.png"})
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(d / name))) << name;
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(m / "modes.json")));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(e / "equilibria.json")));
  for (const char* name : {"modes_vs_length.csv", "frequencies_vs_length.png"})
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(l / name))) << name;
}

// The lock file itself planted as a symlink (or a FIFO): refused with the reason, the target
// untouched, no hang.
TEST(OutputSafety, APlantedLockFileIsRefused) {
  const fs::path d = freshDir("lock");
  fs::create_directories(d);
  const fs::path target = fs::temp_directory_path() / "tethys_cli_lock_target";
  std::ofstream(target) << "precious";
  fs::create_symlink(target, d / ".tethys.lock");
  const Invocation r = run({"run", kStation, "-o", d.string(), "--quiet"});
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find(".tethys.lock"), std::string::npos) << r.out;
  EXPECT_EQ(fileText(target), "precious");
  fs::remove(d / ".tethys.lock");
  ASSERT_EQ(mkfifo((d / ".tethys.lock").c_str(), 0644), 0);
  const Invocation f = run({"run", kStation, "-o", d.string(), "--quiet"});
  EXPECT_EQ(f.code, 4) << f.out;
  EXPECT_NE(f.out.find("not a regular file"), std::string::npos) << f.out;
}

// summary.json that is a FIFO (the review's view blocked forever) or not a run's summary (a
// status of 5 made view blame geometry.bin): exit 2 naming summary.json, at once.
TEST(OutputSafety, ViewRefusesASummaryItCannotReadNamingIt) {
  const fs::path d = freshDir("view_summary");
  ASSERT_EQ(
      run({"run", kStation, "-o", d.string(), "--quiet", "--set", "simulation.duration_s=60"}).code,
      0);
  const std::string good = fileText(d / "summary.json");
  fs::remove(d / "summary.json");
  ASSERT_EQ(mkfifo((d / "summary.json").c_str(), 0644), 0);
  const Invocation fifo = run({"view", d.string()}, {}, 30);
  EXPECT_EQ(fifo.code, 2) << fifo.out;
  EXPECT_NE(fifo.out.find("summary.json: not a regular file"), std::string::npos) << fifo.out;
  fs::remove(d / "summary.json");
  std::ofstream(d / "summary.json") << "{\"status\": 5}";
  const Invocation bad = run({"view", d.string()}, {}, 30);
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("summary.json: its status is not text"), std::string::npos) << bad.out;
  EXPECT_EQ(bad.out.find("geometry.bin"), std::string::npos) << bad.out;
  std::ofstream(d / "summary.json") << good;
  EXPECT_EQ(run({"view", d.string()}, {}, 60).code, 0);
}

// A 20 GB geometry file (a real header, then a hole that reads as zeros) under a 1 GiB memory
// limit: view reads only the records it would show (the review's bad_alloc came from reading the
// whole file) and refuses them, naming the first that is not what a run writes.
TEST(OutputSafety, ViewStreamsAHugeGeometryFileAndRefusesZeros) {
  const fs::path d = freshDir("view_huge");
  ASSERT_EQ(
      run({"run", kStation, "-o", d.string(), "--quiet", "--set", "simulation.duration_s=10"}).code,
      0);
  fs::resize_file(d / "geometry.bin", 20LL << 30);
  const Invocation r = run({"view", d.string()}, {.memory = 1L << 30}, 120);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a unit quaternion"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "view.html"));
  fs::remove(d / "geometry.bin");
}

}  // namespace
}  // namespace tethys::test
