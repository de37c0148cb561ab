// `tethys equilibria SCENARIO [-o DIR] [--starts N] [--seed S]`: the relative equilibria of the
// system in the local orbital frame from the scenario's initial values and N random starts
// (docs/theory.md 12.4), with their stability, as a table and DIR/equilibria.json.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "run_results.hpp"
#include "tethys/modes.hpp"
#include "tethys/version.hpp"

namespace tethys::app {

namespace {

bool isAngle(const std::string& name) {
  for (const char* a : {".pitch", ".roll", ".yaw"}) {
    const std::string s(a);
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return true;
  }
  return false;
}

// The configuration as "name value" pairs, angles in degrees and lengths in metres.
std::string describe(const std::vector<std::pair<std::string, double>>& config) {
  std::string out;
  for (const auto& [name, value] : config) {
    char item[128];
    if (isAngle(name))
      std::snprintf(item, sizeof item, "%s %.4f deg", name.c_str(), value / kDegToRad);
    else
      std::snprintf(item, sizeof item, "%s %.4g m", name.c_str(), value);
    out += out.empty() ? "" : ", ";
    out += item;
  }
  return out;
}

// The --set arguments that start `tethys run` at this equilibrium: its angles as the initial
// values and `initial=equilibrium`, which solves the rest again from them.
std::vector<std::string> runSets(const std::vector<std::pair<std::string, double>>& config) {
  std::vector<std::string> sets = {"initial=equilibrium"};
  for (const auto& [name, value] : config) {
    if (!isAngle(name)) continue;
    const size_t dot = name.rfind('.');
    char item[192];
    std::snprintf(item, sizeof item, "links.%s.initial.%s_deg=%.12g", name.substr(0, dot).c_str(),
                  name.substr(dot + 1).c_str(), value / kDegToRad);
    sets.emplace_back(item);
  }
  return sets;
}

}  // namespace

int equilibriaCommand(const std::string& scenario_path, const std::string& out_dir,
                      const std::vector<std::string>& sets, int starts, unsigned long long seed) {
  if (starts < 0 || starts > 100000) {
    std::cerr << "tethys equilibria: --starts must be 0 to 100000\n";
    return kExitBadInput;
  }
  Prepared p;
  if (!prepare(scenario_path, sets, p)) return kExitBadInput;
  const Model& model = p.model;
  const double n = model.orbit.meanMotion();
  std::vector<VecX> all = {p.y0};
  for (VecX& s : randomStarts(model, 0.0, p.y0, starts, seed)) all.push_back(std::move(s));
  const EquilibriumSearch search = findEquilibria(model, 0.0, all);
  std::printf("scenario %s: %s, relative equilibria in the local orbital frame (theory.md 12.4)\n",
              model.name.c_str(), scenario_path.c_str());
  std::printf(
      "%zu start(s) (the scenario's initial values and %d random, seed %llu): %zu "
      "converged to %zu distinct equilibria, %d did not converge\n",
      all.size(), starts, seed, all.size() - search.not_converged, search.distinct.size(),
      search.not_converged);
  if (search.distinct.empty()) {
    const Equilibrium& b = search.best_failure;
    std::printf(
        "no equilibrium found: the smallest residual %.3g n^2 (%s) after %d iteration(s): "
        "%s\n",
        b.residual, b.worst.c_str(), b.iterations, b.message.c_str());
    return kExitStopped;  // (nothing written)
  }
  // Stable first, then by the number of growing modes, then by how often found.
  std::vector<size_t> order(search.distinct.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const DistinctEquilibrium &da = search.distinct[a], &db = search.distinct[b];
    if (da.unstable_modes != db.unstable_modes) return da.unstable_modes < db.unstable_modes;
    return da.starts > db.starts;
  });
  nlohmann::json list = nlohmann::json::array();
  std::printf("%4s %7s %10s %9s %14s %10s  %s\n", "#", "starts", "residual", "unstable",
              "growth [1/s]", "e-fold [s]", "configuration");
  for (size_t rank = 0; rank < order.size(); ++rank) {
    const DistinctEquilibrium& d = search.distinct[order[rank]];
    const auto config = configurationInOrbitalFrame(model, 0.0, d.equilibrium.y);
    const double efold = d.unstable_modes ? 1.0 / d.max_growth_rate : INFINITY;
    std::printf("%4zu %7d %10.2e %9d %14.3e %10.4g  %s\n", rank + 1, d.starts,
                d.equilibrium.residual, d.unstable_modes, d.max_growth_rate, efold,
                describe(config).c_str());
    nlohmann::json j;
    nlohmann::json c = nlohmann::json::object();
    for (const auto& [name, value] : config)
      c[isAngle(name) ? name + "_deg" : name + "_m"] = isAngle(name) ? value / kDegToRad : value;
    j["configuration"] = c;
    j["starts"] = d.starts;
    j["residual_over_n2"] = d.equilibrium.residual;
    j["largest_residual_coordinate"] = d.equilibrium.worst;
    j["iterations"] = d.equilibrium.iterations;
    j["neutral_directions"] = d.equilibrium.neutral_directions;
    j["unstable_modes"] = d.unstable_modes;
    j["stable"] = d.unstable_modes == 0;
    j["max_growth_rate_1_s"] = d.max_growth_rate;
    j["run_with"] = runSets(config);
    list.push_back(j);
  }
  const DistinctEquilibrium& first = search.distinct[order[0]];
  std::printf("%s; start a run at #1 with:\n  tethys run %s",
              first.unstable_modes ? "none is stable" : "#1 is stable", scenario_path.c_str());
  for (const std::string& s : runSets(configurationInOrbitalFrame(model, 0.0, first.equilibrium.y)))
    std::printf(" --set %s", s.c_str());
  std::printf("\n");
  if (out_dir.empty()) return kExitOk;
  nlohmann::json doc;
  doc["scenario"] = scenario_path;
  doc["name"] = model.name;
  doc["version"] = version();
  doc["t_s"] = 0.0;
  doc["mean_motion_rad_s"] = n;
  doc["starts"] = all.size();
  doc["seed"] = seed;
  doc["not_converged"] = search.not_converged;
  doc["equilibria"] = list;
  try {
    writeFileAtomically(out_dir, "equilibria.json", doc.dump(2) + "\n");
  } catch (const WriteError& e) {
    std::cerr << "tethys equilibria: " << e.what() << "\n";
    return kExitWriteFailed;
  }
  std::printf("equilibria: %s/equilibria.json\n", out_dir.c_str());
  return kExitOk;
}

}  // namespace tethys::app
