// tethys: the command-line program. `tethys run`, `tethys check`, `tethys modes`,
// `tethys equilibria`, `tethys plot`, `tethys view`
// (one file each; exit codes in commands.hpp).
#include <CLI/CLI.hpp>
#include <csignal>
#include <iostream>

#include "commands.hpp"
#include "tethys/modes.hpp"
#include "tethys/scenario.hpp"
#include "tethys/version.hpp"

using namespace tethys;

int main(int argc, char** argv) {
  // A file size limit (ulimit -f) fails the write that passes it (EFBIG): reported, exit 4,
  // like a full disk, instead of a signal that kills the run with its files unnamed.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"tethys: order-N simulator of multibody tethered satellite systems"};
  app.set_version_flag("--version", std::string("tethys ") + tethys::version());
  app.require_subcommand(1);
  std::string scenario, out_dir, plot_dir, from_dir;
  std::vector<std::string> sets;
  bool quiet = false;
  auto* run = app.add_subcommand(
      "run", "simulate a scenario and write DIR/timeseries.csv and DIR/summary.json");
  run->add_option("scenario", scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("-o,--output", out_dir, "output directory (default out/<name>)");
  run->add_option(
      "--set", sets,
      "override a scenario value: PATH=VALUE, links by name (links.tether.tether.damping=0)");
  run->add_option("--from", from_dir,
                  "continue the completed run in DIR (its state.json) to this scenario's end "
                  "time, counted from t = 0");
  run->add_flag("-q,--quiet", quiet, "no progress bar and no report");
  auto* check = app.add_subcommand("check", "validate a scenario and print the compiled model");
  check->add_option("scenario", scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  check->add_option("--set", sets, "override a scenario value: PATH=VALUE");
  auto* modes = app.add_subcommand(
      "modes", "linearize a scenario at its initial state and print its natural modes");
  modes->add_option("scenario", scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  modes->add_option("-o,--output", out_dir, "also write DIR/modes.json and DIR/modes.png");
  modes->add_option("--set", sets, "override a scenario value: PATH=VALUE");
  std::string length_sweep;
  modes->add_option("--length-sweep", length_sweep,
                    "LINK:FROM_M:TO_M:COUNT: the modes with that tether frozen at COUNT lengths, "
                    "each at its relative equilibrium (DIR/modes_vs_length.csv and "
                    "frequencies_vs_length.png)");
  bool no_figure = false;
  modes->add_flag("--no-figure", no_figure, "write no figure");
  int starts = 200;
  unsigned long long seed = 1;
  auto* equilibria = app.add_subcommand(
      "equilibria", "find the relative equilibria of a scenario's system and their stability");
  equilibria->add_option("scenario", scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  equilibria->add_option("-o,--output", out_dir, "also write DIR/equilibria.json");
  equilibria->add_option("--set", sets, "override a scenario value: PATH=VALUE");
  equilibria->add_option("--starts", starts, "random starts besides the scenario's (default 200)")
      ->check(CLI::Range(0, 100000));
  // (CLI11 would take -1 or 2^64 as 2^64 - 1: only the digits of a number below 2^64 are a seed)
  const CLI::Validator seed_range(
      [](std::string& text) -> std::string {
        if (text.empty() || text.size() > 20 ||
            text.find_first_not_of("0123456789") != std::string::npos ||
            (text.size() == 20 && text > "18446744073709551615"))
          return "a seed is a whole number from 0 to 18446744073709551615";
        return "";
      },
      "0..2^64-1");
  equilibria->add_option("--seed", seed, "seed of the random starts (default 1)")
      ->check(seed_range);
  auto* plot = app.add_subcommand(
      "plot", "write the figures of a run (attitude, vibration, tension, invariants) into DIR");
  plot->add_option("dir", plot_dir, "run output directory")->required();
  auto* view = app.add_subcommand(
      "view", "write DIR/view.html: the run in 3-D in a browser (one offline page)");
  std::string view_dir;
  long max_frames = 2000;
  view->add_option("dir", view_dir, "run output directory (with geometry.bin)")->required();
  view->add_option("--max-frames", max_frames,
                   "at most this many frames in the page (every k-th record; default 2000)")
      ->check(CLI::Range(2L, 1000000L));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? app::kExitOk : app::kExitBadInput;
  }
  try {
    if (*run) return app::runCommand(scenario, out_dir, sets, quiet, from_dir);
    if (*check) return app::checkCommand(scenario, sets);
    if (*plot) return app::plotCommand(plot_dir);
    if (*view) return app::viewCommand(view_dir, max_frames);
    if (*modes && !length_sweep.empty())
      return app::modesSweepCommand(scenario, out_dir, sets, length_sweep, !no_figure);
    if (*modes) return app::modesCommand(scenario, out_dir, sets, !no_figure);
    if (*equilibria) return app::equilibriaCommand(scenario, out_dir, sets, starts, seed);
  } catch (const ScenarioError& e) {
    std::cerr << "tethys: " << e.what() << "\n";
    return app::kExitBadInput;
  } catch (const AnalysisLimitError& e) {
    std::cerr << "tethys: " << e.what() << " (nothing written)\n";
    return app::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "tethys: internal error: " << e.what() << "\n";
    return app::kExitInternal;
  }
  return 0;
}
