// `tethys run SCENARIO [-o DIR] [--set PATH=VALUE]...`: simulates and writes DIR/timeseries.csv
// and DIR/summary.json. A run is trusted by its exit code (commands.hpp): every write is checked,
// SIGINT and SIGTERM end it at the next step with what was computed kept and summary.json saying
// so, and summary.json reports the time the written results reach.
#include <unistd.h>
#include <cmath>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "run/run_recorder.hpp"
#include "run/run_state.hpp"
#include "tethys/outputs.hpp"
#include "tethys/simulate.hpp"
#include "tethys/version.hpp"

namespace tethys::app {

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void recordStopSignal(int signo) {
  g_stop_signal = signo;
}

class Progress {
 public:
  Progress(double t_end, double period, bool enabled)
      : t_end_(t_end), period_(period), enabled_(enabled) {
    start_ = last_ = std::chrono::steady_clock::now();
  }
  void update(double t, bool force = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && std::chrono::duration<double>(now - last_).count() < 0.1) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double frac = std::min(1.0, t / t_end_);
    const int width = 30, filled = static_cast<int>(frac * width);
    const double rate = wall > 0 ? t / wall : 0.0;
    const double eta = rate > 0 ? (t_end_ - t) / rate : 0.0;
    std::fprintf(stderr,
                 "\r[%.*s%*s] %5.1f%%  t = %.0f s (%.2f orbits)  %.3g x real time  ETA %.0f s   ",
                 filled, "##############################", width - filled, "", 100 * frac, t,
                 t / period_, rate, eta);
    std::fflush(stderr);
  }
  void done() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  double t_end_, period_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

const char* signalName(int signo) {
  return signo == SIGINT ? "SIGINT" : signo == SIGTERM ? "SIGTERM" : "a signal";
}

}  // namespace

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = recordStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stopSignal() {
  return g_stop_signal;
}

int runCommand(const std::string& scenario_path, std::string out_dir,
               const std::vector<std::string>& sets, bool quiet, const std::string& from_dir) {
  Prepared p;
  if (!prepare(scenario_path, sets, p)) return kExitBadInput;
  const Model& model = p.model;
  if (out_dir.empty()) out_dir = "out/" + model.name;  // the name is a checked file name
  const SimulationSpec& sim = p.scenario.spec.simulation;
  const OutputTable table(model, sim.events);
  std::optional<SavedRun> saved;  // --from: read and checked before anything is written
  if (!from_dir.empty() && !p.scenario.initial_state_file.empty()) {
    std::cerr << "tethys: --from continues a saved run; the scenario's initial.state_file starts a "
                 "new phase: give one of them\n";
    return kExitBadInput;
  }
  if (!from_dir.empty()) {
    try {
      saved =
          readStateFile((std::filesystem::path(from_dir) / kStateFileName).string(), model, sim);
    } catch (const StateFileError& e) {
      std::cerr << "tethys: --from: " << e.what() << "\n";
      return kExitBadInput;
    }
  }
  try {
    RunRecorder recorder(model, table, sim, out_dir, scenario_path, /*keep_rows=*/false);
    if (saved) recorder.continueFrom(saved->rows);
    if (p.start_rows) recorder.continueFrom(*p.start_rows);  // (a new phase's)
    Progress progress(sim.duration, model.orbit.period(), !quiet && isatty(STDERR_FILENO));
    SimulationCallbacks cb;
    cb.output = [&](double t, const double* y) {
      recorder.record(t, y);
      return true;
    };
    cb.model_changed = [&](const ModelChange& change) { recorder.changeModel(change); };
    cb.step = [&](double t) {
      progress.update(t);
      return stopSignal() == 0;
    };
    installStopHandlers();
    const SimulationResult r =
        saved ? simulate(model, sim, saved->checkpoint, cb) : simulate(model, sim, p.y0, cb);
    progress.update(r.t_end, true);
    progress.done();
    // Interrupted: the run stopped early because a signal came (one after the end changes nothing).
    const int signo = r.stopped_early ? stopSignal() : 0;
    recorder.finish(r, signo ? signalName(signo) : nullptr);
    if (!quiet) {
      std::printf(
          "%s: %s, %.1f s simulated (%.2f orbits) in %.2f s wall (%.3g x real time), %ld steps\n",
          model.name.c_str(),
          !r.ok         ? "FAILED"
          : signo       ? "INTERRUPTED"
          : r.reentered ? "reentered"
                        : "completed",
          r.t_last_output, r.t_last_output / model.orbit.period(), r.wall_time,
          r.wall_time > 0 ? r.t_last_output / r.wall_time : 0.0, r.steps);
      std::printf("outputs: %s/timeseries.csv, %s%s/summary.json\n", out_dir.c_str(),
                  sim.geometry_points > 0 ? (out_dir + "/geometry.bin, ").c_str() : "",
                  out_dir.c_str());
    }
    if (!r.ok) {
      std::cerr << "tethys: run stopped: " << r.error << "\n(results up to t = " << r.t_last_output
                << " s are kept in " << out_dir << ")\n";
      return kExitStopped;
    }
    if (signo) {
      std::cerr << "tethys: interrupted by " << signalName(signo) << " at t = " << r.t_last_output
                << " s (results up to then are kept in " << out_dir << ")\n";
      return 128 + signo;
    }
    if (!quiet)
      for (const FiredEvent& f : r.events)
        std::printf("event %s at t = %.9g s%s\n", f.name.c_str(), f.time,
                    f.stopped ? ": the run stops there" : "");
    if (r.reentered && !quiet) {
      const std::string part =
          r.reentry_part.empty() ? "" : " of the part of '" + r.reentry_part + "'";
      std::printf("reentered: the centre of mass%s fell below %.1f km at t = %.1f s (day %.3f)",
                  part.c_str(), sim.reentry_altitude / 1e3, r.reentry_time,
                  r.reentry_time / 86400.0);
      if (std::isfinite(r.reentry_latitude))
        std::printf(", latitude %.2f deg, longitude %.2f deg", r.reentry_latitude * kRadToDeg,
                    r.reentry_longitude * kRadToDeg);
      std::printf("\n");
    }
    return kExitOk;
  } catch (const OutputBusyError& e) {
    std::cerr << "tethys: " << e.what() << " (nothing was written)\n";
    return kExitBadInput;
  } catch (const WriteError& e) {
    std::cerr << "tethys: the results could not be written: " << e.what() << "\n(nothing in "
              << out_dir << " is complete: no summary.json)\n";
    return kExitWriteFailed;
  }
}

}  // namespace tethys::app
