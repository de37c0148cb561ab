// tethys: the command-line program. `tethys run`, `tethys check`, `tethys plot`.
// Exit codes: 0 success, 2 bad input (nothing written), 3 run failed part way (partial results
// kept and reported in summary.json), 1 unexpected error.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "tethys/errors.hpp"
#include "tethys/model.hpp"
#include "tethys/outputs.hpp"
#include "tethys/results.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace fs = std::filesystem;
using namespace tethys;

namespace {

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

std::string findPython() {
  for (const char* p : {"/usr/bin/python3", "/usr/local/bin/python3"}) {
    const std::string cmd = std::string(p) + " -c 'import matplotlib' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return p;
  }
  if (std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") == 0) return "python3";
  return {};
}

std::string plotScript() {
  if (const char* env = std::getenv("TETHYS_PLOT_SCRIPT")) return env;
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  for (const fs::path& p : {exe.parent_path() / "../share/tethys/plot_run.py",
                            exe.parent_path() / "../scripts/plot_run.py",
                            fs::path(TETHYS_SOURCE_DIR) / "scripts/plot_run.py"})
    if (fs::exists(p)) return fs::weakly_canonical(p).string();
  return {};
}

int plotCommand(const std::string& dir) {
  if (!fs::exists(fs::path(dir) / "timeseries.csv")) {
    std::cerr << "tethys plot: " << dir << " has no timeseries.csv (run `tethys run` first)\n";
    return 2;
  }
  const std::string py = findPython(), script = plotScript();
  if (py.empty()) {
    std::cerr
        << "tethys plot: no Python with matplotlib found (apt-get install python3-matplotlib)\n";
    return 1;
  }
  if (script.empty()) {
    std::cerr << "tethys plot: cannot find plot_run.py (set TETHYS_PLOT_SCRIPT)\n";
    return 1;
  }
  const std::string cmd = py + " '" + script + "' '" + dir + "'";
  return std::system(cmd.c_str()) == 0 ? 0 : 1;
}

// Reads, compiles and builds the initial state; on bad input prints the located error and
// returns false (the caller exits 2, having written nothing).
bool prepare(const std::string& path, const std::vector<std::string>& sets, LoadedScenario& sc,
             Model& model, VecX& y0) {
  try {
    sc = loadScenario(path, sets);
    model = compileScenario(sc);
    y0 = initialState(model);
    return true;
  } catch (const ScenarioError& e) {
    std::cerr << "tethys: " << e.what() << "\n";
  } catch (const SpecError& e) {
    std::cerr << "tethys: " << path << ": " << e.what() << "\n";
  }
  return false;
}

nlohmann::json summaryJson(const Model& model, const SimulationResult& r, const RunStatistics& st,
                           const std::string& scenario) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["name"] = model.name;
  j["ok"] = r.ok;
  j["error"] = r.ok ? nlohmann::json(nullptr) : nlohmann::json(r.error);
  j["t_end_s"] = r.t_end;
  j["wall_time_s"] = r.wall_time;
  j["real_time_factor"] = r.wall_time > 0 ? r.t_end / r.wall_time : 0.0;
  j["steps"] = r.steps;
  j["rhs_evaluations"] = r.rhs_evaluations;
  j["failed_steps"] = r.failed_steps;
  j["energy_drift_rel"] = st.energy_drift_rel;
  j["energy_drift_measure"] =
      st.energy_measure + ", max |change| / |energy relative to the centre of mass at t = 0|";
  j["angmom_drift_rel"] = st.angmom_drift_rel;
  j["angmom_drift_measure"] =
      st.angmom_measure + ", max |change| / |relative angular momentum at t = 0|";
  j["min_tension_n"] =
      st.min_tension < 1e299 ? nlohmann::json(st.min_tension) : nlohmann::json(nullptr);
  j["slack_events"] = st.slack_events;
  j["first_link"] = model.pinned() ? "pinned" : "free";
  j["dof"] = model.nvel;
  j["state_size"] = model.stateSize();
  j["orbit_period_s"] = model.orbit.period();
  j["version"] = TETHYS_VERSION;
  return j;
}

int runCommand(const std::string& scenario_path, std::string out_dir,
               const std::vector<std::string>& sets, bool quiet) {
  LoadedScenario sc;
  Model model;
  VecX y0;
  if (!prepare(scenario_path, sets, sc, model, y0)) return 2;
  if (out_dir.empty()) out_dir = "out/" + model.name;
  const OutputTable table(model);
  RunWriter writer(out_dir, table.columns());
  RunStatistics stats(model, table.columns());
  Workspace ws(model);
  std::vector<double> row;
  const SimulationSpec& sim = sc.spec.simulation;
  Progress progress(sim.duration, model.orbit.period(), !quiet && isatty(STDERR_FILENO));
  SimulationCallbacks cb;
  cb.output = [&](double t, const double* y) {
    table.row(model, ws, t, y, row);
    writer.row(row);
    stats.add(row);
    return true;
  };
  cb.step = [&](double t) { progress.update(t); };
  const SimulationResult r = simulate(model, sim, y0, cb);
  progress.update(r.t_end, true);
  progress.done();
  writer.finish(summaryJson(model, r, stats, scenario_path).dump(2));
  if (!quiet) {
    std::printf(
        "%s: %s, %.1f s simulated (%.2f orbits) in %.2f s wall (%.3g x real time), %ld steps\n",
        model.name.c_str(), r.ok ? "completed" : "FAILED", r.t_end, r.t_end / model.orbit.period(),
        r.wall_time, r.wall_time > 0 ? r.t_end / r.wall_time : 0.0, r.steps);
    std::printf("outputs: %s/timeseries.csv, %s/summary.json\n", out_dir.c_str(), out_dir.c_str());
  }
  if (!r.ok) {
    std::cerr << "tethys: run stopped: " << r.error << "\n(results up to t = " << r.t_end
              << " s are kept in " << out_dir << ")\n";
    return 3;
  }
  return 0;
}

int checkCommand(const std::string& scenario_path, const std::vector<std::string>& sets) {
  LoadedScenario sc;
  Model model;
  VecX y0;
  if (!prepare(scenario_path, sets, sc, model, y0)) return 2;
  const double n = model.orbit.meanMotion(), P = model.orbit.period();
  std::printf("scenario %s: %s\n", model.name.c_str(), scenario_path.c_str());
  std::printf("orbit: a = %.3f km, e = %.4f, period %.1f s (%.2f min), first link %s\n",
              model.orbit.semiMajorAxis() / 1e3, model.orbit.eccentricity(), P, P / 60,
              model.pinned() ? "pinned to the Keplerian orbit" : "free");
  std::printf("%-3s %-16s %-7s %10s %s\n", "#", "link", "kind", "mass_kg", "coordinates");
  double total = 0.0;
  std::vector<double> masses;
  for (int k = 0; k < model.numLinks(); ++k) {
    const LinkModel& l = model.links[k];
    double m = l.isTether() ? l.tether.density * l.tether.length0 : l.rigid.mass;
    masses.push_back(m);
    total += m;
    std::string coords;
    if (k == 0 && !model.pinned()) coords += "position (3), ";
    if (l.isTether()) {
      const auto& mi = l.tether.modal();
      coords += "pitch, roll, " + std::to_string(mi.nx) + " longitudinal + " +
                std::to_string(mi.ny) + " in-plane + " + std::to_string(mi.nz) +
                " out-of-plane modes; length " +
                (l.tether.length.isConstant() ? "constant" : "prescribed l(t)");
    } else {
      coords += "attitude (quaternion, 3 rates)";
      if (l.rigid.deploys_tether >= 0)
        coords += "; deploys " + model.links[l.rigid.deploys_tether].name;
    }
    std::printf("%-3d %-16s %-7s %10.3f %s\n", k + 1, l.name.c_str(),
                l.isTether() ? "tether" : "rigid", m, coords.c_str());
  }
  std::printf("degrees of freedom: %d (state size %d), total mass %.3f kg\n", model.nvel,
              model.stateSize(), total);
  // Equilibrium stretch and time scales.
  SystemSpec eq = sc.spec.system;
  for (auto& l : eq.links)
    if (l.kind == LinkKind::kTether && l.tether.n_longitudinal > 0)
      l.initial.longitudinal_equilibrium = true;
  const Model meq = compile(eq);
  const VecX yeq = initialState(meq);
  Workspace ws(meq);
  VecX yd(meq.stateSize());
  evaluateDerivative(meq, ws, 0.0, yeq.data(), yd.data());
  std::vector<std::pair<double, std::string>> scales = {
      {P, "orbit"},
      {2 * kPi / (std::sqrt(3.0) * n), "in-plane libration (pitch)"},
      {2 * kPi / (2 * n), "out-of-plane libration (roll)"}};
  for (int k = 0; k < meq.numLinks(); ++k) {
    const LinkModel& l = meq.links[k];
    if (!l.isTether()) {
      const Mat3& I = sc.spec.system.links[k].rigid.inertia_cm;
      const double r = 3 * (I(1, 1) - I(0, 0)) / I(2, 2);
      if (r > 0) scales.push_back({2 * kPi / (n * std::sqrt(r)), l.name + " pitch (free body)"});
      continue;
    }
    const TetherOutputs to = tetherOutputs(meq, ws, k);
    double above = 0, below = 0;
    for (int j = 0; j < meq.numLinks(); ++j) (j < k ? above : below) += j == k ? 0 : masses[j];
    const double l0 = l.tether.length0, rho = l.tether.density;
    const double mred = (below > 0 ? above * below / (above + below) : 0.0) + rho * l0 / 3;
    std::printf(
        "tether %s: l = %.1f m, static equilibrium stretch %.6g m (tension %.4g N at the root)\n",
        l.name.c_str(), l0, to.stretch_tip, to.tension_base);
    if (l.tether.modal().nx > 0)
      scales.push_back(
          {2 * kPi / std::sqrt(l.tether.ea / (l0 * mred)), l.name + " first longitudinal mode"});
    const double T = std::max(to.tension_base, 1e-12);
    if (l.tether.modal().ny + l.tether.modal().nz > 0)
      scales.push_back({2 * l0 / std::sqrt(T / rho), l.name + " first transverse (string) mode"});
  }
  std::sort(scales.begin(), scales.end());
  std::printf("natural time scales (estimates):\n");
  for (const auto& s : scales) std::printf("  %12.3f s  %s\n", s.first, s.second.c_str());
  std::printf("fastest %.3f s (%s), slowest %.1f s (%s)\n", scales.front().first,
              scales.front().second.c_str(), scales.back().first, scales.back().second.c_str());
  std::printf("simulation: %.1f s (%.2f orbits), output every %.3g s, %s, rtol %.1e, atol %.1e\n",
              sc.spec.simulation.duration, sc.spec.simulation.duration / P,
              sc.spec.simulation.output_interval,
              sc.spec.simulation.method == IntegratorMethod::kImplicit ? "implicit (ARK DIRK)"
                                                                       : "explicit Runge-Kutta",
              sc.spec.simulation.rtol, sc.spec.simulation.atol);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tethys: order-N simulator of multibody tethered satellite systems"};
  app.set_version_flag("--version", std::string("tethys ") + TETHYS_VERSION);
  app.require_subcommand(1);
  std::string scenario, out_dir, plot_dir;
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
  run->add_flag("-q,--quiet", quiet, "no progress bar and no report");
  auto* check = app.add_subcommand("check", "validate a scenario and print the compiled model");
  check->add_option("scenario", scenario, "scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  check->add_option("--set", sets, "override a scenario value: PATH=VALUE");
  auto* plot = app.add_subcommand(
      "plot", "write the figures of a run (attitude, vibration, tension, invariants) into DIR");
  plot->add_option("dir", plot_dir, "run output directory")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*run) return runCommand(scenario, out_dir, sets, quiet);
    if (*check) return checkCommand(scenario, sets);
    if (*plot) return plotCommand(plot_dir);
  } catch (const ScenarioError& e) {
    std::cerr << "tethys: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tethys: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
