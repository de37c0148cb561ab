// `tethys modes SCENARIO [-o DIR]`: the system linearized at its initial state in the local
// orbital frame (docs/theory.md 12), its natural modes as a table, DIR/modes.json and
// DIR/modes.png (scripts/plot_modes.py: the lowest modes' shapes).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "run/run_results.hpp"
#include "tethys/modes.hpp"
#include "tethys/version.hpp"

namespace tethys::app {

namespace {

// The largest participations of a mode, largest first, as (name, share) while they add to 95 %
// (at most 4).
std::vector<std::pair<std::string, double>> mainCoordinates(const Linearization& lin,
                                                            const Mode& m) {
  std::vector<int> order(m.participation.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return m.participation[a] > m.participation[b]; });
  std::vector<std::pair<std::string, double>> out;
  double sum = 0.0;
  for (int c : order) {
    if (sum >= 0.95 || out.size() == 4) break;
    out.emplace_back(lin.participantName(c), m.participation[c]);
    sum += m.participation[c];
  }
  return out;
}

}  // namespace

int modesCommand(const std::string& scenario_path, const std::string& out_dir,
                 const std::vector<std::string>& sets, bool figure) {
  Prepared p;
  if (!prepare(scenario_path, sets, p) || !oneChain(p, "modes")) return kExitBadInput;
  const Model& model = p.model;
  const double n = model.orbit.meanMotion();
  const Linearization lin = linearize(model, 0.0, p.y0);
  const std::vector<Mode> modes = naturalModes(lin);
  // How far the state is from a relative equilibrium: the configuration's rates and
  // accelerations at z = 0 (a linearization about a moving state describes that state's
  // neighbourhood only for times short against the motion).
  std::printf("scenario %s: %s, linearized at t = 0 in the local orbital frame (theory.md 12)\n",
              model.name.c_str(), scenario_path.c_str());
  std::printf("%d coordinates, %d actuator states; n = %.6e rad/s (orbit period %.1f s)\n", lin.nq,
              lin.na, n, model.orbit.period());
  // The largest relative acceleration, against n^2 times the coordinate's size (a rad, or the
  // mode's metre): zero at a relative equilibrium.
  Eigen::Index worst = 0;
  const double accel = lin.rates.segment(lin.nq, lin.nq).cwiseAbs().maxCoeff(&worst);
  const bool equilibrium = accel <= 1e-9 * n * n;
  if (!equilibrium)
    std::printf(
        "note: not a relative equilibrium (%s accelerates at %.3g n^2): the modes describe "
        "the motion near this state for times short against that\n",
        lin.names[lin.nq + worst].c_str(), accel / (n * n));
  for (const std::string& limit : lin.active_limits)
    std::printf("note: %s: the modes are those of the motion with it held (theory.md 12.3)\n",
                limit.c_str());
  for (const std::string& name : lin.steps_across_limits)
    std::printf(
        "note: the state is on an actuator limit along %s: the motion has no derivative there, "
        "and the modes are those of a secant\n",
        name.c_str());
  std::printf("%4s %14s %10s %12s %11s %12s  %s\n", "#", "freq [rad/s]", "freq / n", "period [s]",
              "damping", "growth [1/s]", "coordinates (participation)");
  nlohmann::json jmodes = nlohmann::json::array();
  int unstable = 0;
  for (size_t i = 0; i < modes.size(); ++i) {
    const Mode& m = modes[i];
    const auto main = mainCoordinates(lin, m);
    std::string where;
    for (const auto& [name, share] : main)
      where +=
          (where.empty() ? "" : ", ") + name + " " + std::to_string(int(100 * share + 0.5)) + "%";
    const double period = m.frequency > 0.0 ? 2.0 * kPi / m.frequency : INFINITY;
    std::printf("%4zu %14.6e %10.6f %12.2f %11.3e %12.3e  %s\n", i + 1, m.frequency,
                m.frequency / n, period, m.damping_ratio, m.growth_rate, where.c_str());
    if (isGrowing(m, n)) ++unstable;
    nlohmann::json j;
    j["eigenvalue"] = {m.eigenvalue.real(), m.eigenvalue.imag()};
    j["frequency_rad_s"] = m.frequency;
    j["frequency_over_n"] = m.frequency / n;
    j["period_s"] = m.frequency > 0.0 ? nlohmann::json(period) : nlohmann::json(nullptr);
    j["damping_ratio"] = m.damping_ratio;
    j["growth_rate_1_s"] = m.growth_rate;
    nlohmann::json part = nlohmann::json::object();
    for (const auto& [name, share] : main) part[name] = share;
    j["main_coordinates"] = part;
    nlohmann::json shape_re = nlohmann::json::array(), shape_im = nlohmann::json::array();
    for (int k = 0; k < lin.nq; ++k) {
      shape_re.push_back(m.shape[k].real());
      shape_im.push_back(m.shape[k].imag());
    }
    j["shape"] = {{"real", shape_re}, {"imag", shape_im}};
    jmodes.push_back(j);
  }
  std::printf("%d mode(s) growing%s\n", unstable, unstable ? " (the state is unstable)" : "");
  if (out_dir.empty()) return kExitOk;
  nlohmann::json doc;
  doc["scenario"] = scenario_path;
  doc["name"] = model.name;
  doc["version"] = version();
  doc["t_s"] = lin.t;
  doc["mean_motion_rad_s"] = n;
  std::vector<std::string> coordinates(lin.names.begin(), lin.names.begin() + lin.nq);
  doc["coordinates"] = coordinates;                     // the order of each shape's entries
  doc["coordinate_angle_length_m"] = lin.angle_length;  // (dividing by it makes each an angle)
  doc["modes"] = jmodes;
  doc["unstable_modes"] = unstable;
  doc["relative_equilibrium"] = equilibrium;
  doc["active_limits"] = lin.active_limits;
  doc["steps_across_limits"] = lin.steps_across_limits;
  doc["largest_relative_acceleration"] = {{"coordinate", lin.names[lin.nq + worst]},
                                          {"value_over_n2", accel / (n * n)}};
  if (const int rc = writeOutput("modes", out_dir, "modes.json", doc.dump(2) + "\n")) return rc;
  if (figure)
    if (const int rc = drawFigures("modes", "plot_modes.py", out_dir)) return rc;
  return kExitOk;
}

}  // namespace tethys::app
