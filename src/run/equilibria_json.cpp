// equilibria.json (docs/theory.md 12.4): the one serialization of an equilibrium search, written
// by `tethys equilibria -o` and returned by the Python package's Model.equilibria.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "run/run_results.hpp"
#include "tethys/version.hpp"

namespace tethys {

bool isAngleCoordinate(const std::string& name) {
  for (const std::string s : {".pitch", ".roll", ".yaw"})
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return true;
  return false;
}

std::vector<size_t> equilibriumOrder(const EquilibriumSearch& search) {
  std::vector<size_t> order(search.distinct.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const DistinctEquilibrium &da = search.distinct[a], &db = search.distinct[b];
    if (da.taut != db.taut) return da.taut;
    if (da.unstable_modes != db.unstable_modes) return da.unstable_modes < db.unstable_modes;
    return da.starts > db.starts;
  });
  return order;
}

std::vector<std::string> equilibriumRunSets(
    const std::vector<std::pair<std::string, double>>& config) {
  std::vector<std::string> sets = {"initial=equilibrium"};
  for (const auto& [name, value] : config) {
    if (!isAngleCoordinate(name)) continue;
    const size_t dot = name.rfind('.');
    char item[192];
    std::snprintf(item, sizeof item, "links.%s.initial.%s_deg=%.12g", name.substr(0, dot).c_str(),
                  name.substr(dot + 1).c_str(), value / kDegToRad);
    sets.emplace_back(item);
  }
  return sets;
}

std::string equilibriaJson(const Model& model, double t, const EquilibriumSearch& search,
                           const std::string& scenario, int starts, unsigned long long seed) {
  nlohmann::json list = nlohmann::json::array();
  for (size_t i : equilibriumOrder(search)) {
    const DistinctEquilibrium& d = search.distinct[i];
    const auto config = configurationInOrbitalFrame(model, t, d.equilibrium.y);
    nlohmann::json c = nlohmann::json::object();
    for (const auto& [name, value] : config)
      c[isAngleCoordinate(name) ? name + "_deg" : name + "_m"] =
          isAngleCoordinate(name) ? value / kDegToRad : value;
    nlohmann::json j;
    j["configuration"] = c;
    j["starts"] = d.starts;
    j["residual_over_n2"] = d.equilibrium.residual;
    j["largest_residual_coordinate"] = d.equilibrium.worst;
    j["iterations"] = d.equilibrium.iterations;
    j["neutral_directions"] = d.equilibrium.neutral_directions;
    j["unstable_modes"] = d.unstable_modes;
    j["stable"] = d.unstable_modes == 0;
    j["taut"] = d.taut;  // (false: a tether is compressed, not an equilibrium of a cable)
    j["max_growth_rate_1_s"] = d.max_growth_rate;
    j["run_with"] = equilibriumRunSets(config);
    list.push_back(j);
  }
  nlohmann::json doc;
  doc["scenario"] = scenario;
  doc["name"] = model.name;
  doc["version"] = version();
  doc["t_s"] = t;
  doc["mean_motion_rad_s"] = model.orbit.meanMotion();
  doc["starts"] = starts;
  doc["seed"] = seed;
  doc["recombined_starts"] = search.recombined_starts;
  doc["not_converged"] = search.not_converged;
  doc["taut_equilibria"] = search.taut();
  doc["equilibria"] = list;
  return doc.dump(2) + "\n";
}

}  // namespace tethys
