// `tethys equilibria SCENARIO [-o DIR] [--starts N] [--seed S]`: the relative equilibria of the
// system in the local orbital frame from the scenario's initial values and N random starts
// (docs/theory.md 12.4), with their stability, as a table and DIR/equilibria.json.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "run/run_results.hpp"
#include "tethys/modes.hpp"

namespace tethys::app {

namespace {

// The configuration as "name value" pairs, angles in degrees and lengths in metres.
std::string describe(const std::vector<std::pair<std::string, double>>& config) {
  std::string out;
  for (const auto& [name, value] : config) {
    char item[128];
    if (isAngleCoordinate(name))
      std::snprintf(item, sizeof item, "%s %.4f deg", name.c_str(), value / kDegToRad);
    else
      std::snprintf(item, sizeof item, "%s %.4g m", name.c_str(), value);
    out += out.empty() ? "" : ", ";
    out += item;
  }
  return out;
}

}  // namespace

int equilibriaCommand(const std::string& scenario_path, const std::string& out_dir,
                      const std::vector<std::string>& sets, int starts, unsigned long long seed) {
  if (starts < 0 || starts > 100000) {
    std::cerr << "tethys equilibria: --starts must be 0 to 100000\n";
    return kExitBadInput;
  }
  Prepared p;
  if (!prepare(scenario_path, sets, p) || !oneChain(p, "equilibria")) return kExitBadInput;
  const Model& model = p.model;
  std::vector<VecX> all = {p.y0};
  for (VecX& s : randomStarts(model, 0.0, p.y0, starts, seed)) all.push_back(std::move(s));
  EquilibriumOptions options;  // (SIGINT and SIGTERM end the search between starts)
  options.keep_going = [] { return stopSignal() == 0; };
  installStopHandlers();
  const EquilibriumSearch search = findEquilibria(model, 0.0, all, options);
  if (search.stopped) {
    std::cerr << "tethys equilibria: interrupted (nothing written)\n";
    return 128 + stopSignal();
  }
  std::printf("scenario %s: %s, relative equilibria in the local orbital frame (theory.md 12.4)\n",
              model.name.c_str(), scenario_path.c_str());
  const int tried = static_cast<int>(all.size()) + search.recombined_starts;
  std::printf(
      "%zu start(s) (the scenario's initial values and %d random, seed %llu) and %d recombining "
      "the links' configurations of those found (theory.md T 55a): %d converged to %zu distinct "
      "equilibria, %d with every tether taut; %d did not converge\n",
      all.size(), starts, seed, search.recombined_starts, tried - search.not_converged,
      search.distinct.size(), search.taut(), search.not_converged);
  if (search.distinct.empty()) {
    const Equilibrium& b = search.best_failure;
    std::printf(
        "no equilibrium found: the smallest residual %.3g n^2 (%s) after %d iteration(s): "
        "%s\n",
        b.residual, b.worst.c_str(), b.iterations, b.message.c_str());
    return kExitStopped;  // (nothing written)
  }
  const std::vector<size_t> order = equilibriumOrder(search);
  std::printf("%4s %7s %10s %9s %14s %10s  %s\n", "#", "starts", "residual", "unstable",
              "growth [1/s]", "e-fold [s]", "configuration");
  for (size_t rank = 0; rank < order.size(); ++rank) {
    const DistinctEquilibrium& d = search.distinct[order[rank]];
    if (!d.taut && (rank == 0 || search.distinct[order[rank - 1]].taut))
      std::printf(
          "compressed: a tether pushes along part of its length (equilibria of the model's bar, "
          "not of a cable; equilibria.json marks them \"taut\": false)\n");
    const double efold = d.unstable_modes ? 1.0 / d.max_growth_rate : INFINITY;
    std::printf("%4zu %7d %10.2e %9d %14.3e %10.4g  %s\n", rank + 1, d.starts,
                d.equilibrium.residual, d.unstable_modes, d.max_growth_rate, efold,
                describe(configurationInOrbitalFrame(model, 0.0, d.equilibrium.y)).c_str());
  }
  const DistinctEquilibrium& first = search.distinct[order[0]];
  std::printf("%s; start a run at #1 with:\n  tethys run %s",
              !first.taut            ? "none is taut"
              : first.unstable_modes ? "none is stable"
                                     : "#1 is stable",
              scenario_path.c_str());
  for (const std::string& s :
       equilibriumRunSets(configurationInOrbitalFrame(model, 0.0, first.equilibrium.y)))
    std::printf(" --set %s", s.c_str());
  std::printf("\n");
  if (out_dir.empty()) return kExitOk;
  const std::string doc =
      equilibriaJson(model, 0.0, search, scenario_path, static_cast<int>(all.size()), seed);
  return writeOutput("equilibria", out_dir, "equilibria.json", doc);
}

}  // namespace tethys::app
