// summary.json (docs/scenario.md): what a run covers, how it ended and how well its invariants
// held; written by `tethys run` and returned by the Python package's simulate.
#include <nlohmann/json.hpp>

#include "run/action_json.hpp"

#include <cmath>

#include "run/run_results.hpp"
#include "tethys/version.hpp"

namespace tethys {

std::string runSummaryJson(const Model& model, const SimulationResult& r, const RunStatistics& st,
                           const std::string& scenario, const char* interrupted_by) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["name"] = model.name;
  const bool interrupted = interrupted_by != nullptr;
  j["status"] = !r.ok         ? "stopped"
                : interrupted ? "interrupted"
                : r.reentered ? "reentered"
                              : "completed";
  j["ok"] = r.ok && !interrupted;
  j["error"] = r.ok ? nlohmann::json(nullptr) : nlohmann::json(r.error);
  j["interrupted_by"] = interrupted ? nlohmann::json(interrupted_by) : nlohmann::json(nullptr);
  // What the results cover: the last row written. The integrator may have gone further (a step
  // past the last output time, or a failed step).
  j["start_time_s"] = r.t_start;  // (0, or a saved state's time: docs/scenario.md "initial")
  j["t_end_s"] = r.t_last_output;
  j["t_integrated_s"] = r.t_end;
  j["wall_time_s"] = r.wall_time;
  j["real_time_factor"] = r.wall_time > 0 ? r.t_last_output / r.wall_time : 0.0;
  j["steps"] = r.steps;
  j["rhs_evaluations"] = r.rhs_evaluations;
  j["failed_steps"] = r.failed_steps;
  j["newton_iterations"] = r.newton_iterations;
  j["newton_setups"] = r.newton_setups;
  // `auto` (theory.md 14.5): when the implicit method took over (null: it did not).
  j["implicit_from_s"] =
      r.implicit_from >= 0.0 ? nlohmann::json(r.implicit_from) : nlohmann::json(nullptr);
  j["implicit_reason"] =
      r.implicit_from >= 0.0 ? nlohmann::json(r.implicit_reason) : nlohmann::json(nullptr);
  j["fastest_elastic_frequency_rad_s"] = r.fastest_elastic_frequency;
  // The events that fired, in order (theory.md 7.1), and the one that stopped the run.
  nlohmann::json events = nlohmann::json::array();
  for (const FiredEvent& f : r.events) {
    nlohmann::json e;
    e["name"] = f.name;
    e["time_s"] = f.time;
    e["value"] = f.value;
    e["stopped"] = f.stopped;
    nlohmann::json actions = nlohmann::json::array();
    for (const EventAction& a : f.actions) actions.push_back(actionJson(a));
    e["actions"] = actions;
    // (a reel stopped or started at once: the energy its impulse took, theory.md 7.3)
    e["energy_change_j"] = f.energy_change;
    // (a cut within a tether: the pieces' fit, theory.md 7.4)
    e["angular_momentum_change"] = f.angular_momentum_change.norm();
    if (!f.parts.empty()) {  // (a release: the parts' orbits just after, theory.md 7.4)
      nlohmann::json parts = nlohmann::json::array();
      const auto finite = [](double x) {
        return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
      };
      for (const FiredEvent::PartOrbit& p : f.parts)
        parts.push_back({{"root", p.root},
                         {"mass_kg", p.mass},
                         {"perigee_radius_m", p.perigee_radius},
                         {"apogee_radius_m", finite(p.apogee_radius)},
                         {"period_s", finite(p.period)},
                         {"delta_v_m_s", p.velocity_change.norm()}});
      e["parts"] = parts;
    }
    events.push_back(e);
  }
  j["events"] = events;
  j["stopped_by_event"] =
      r.stopped_by_event.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.stopped_by_event);
  // A continuation (theory.md 7.2): the saved run's end it went on from (null: a new run), and
  // whether this one can be continued (state.json written beside).
  j["continued_from_s"] =
      r.continued_from >= 0.0 ? nlohmann::json(r.continued_from) : nlohmann::json(nullptr);
  j["continuable"] = r.checkpoint.has_value() && !interrupted;
  j["reference_rebases"] = r.rebases;      // (theory.md 11.6)
  j["chart_switches"] = r.chart_switches;  // (theory.md 3.6)
  // Where the centre of mass (a part's, named by its root) crossed
  // simulation.reentry_altitude_km (null: it did not).
  const auto number = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  j["reentry"] =
      r.reentered
          ? nlohmann::json{{"t_s", r.reentry_time},
                           {"latitude_deg", number(r.reentry_latitude * kRadToDeg)},
                           {"longitude_deg", number(r.reentry_longitude * kRadToDeg)},
                           {"altitude_m", r.reentry_altitude},
                           {"part", r.reentry_part.empty() ? nlohmann::json(nullptr)
                                                           : nlohmann::json(r.reentry_part)}}
          : nlohmann::json(nullptr);
  // The lifetime (theory.md T 85): the time from the mission's t = 0 the reentry altitude was
  // reached, null if not within the run; the mean altitude's average descent over the rows.
  j["lifetime_s"] = r.reentered ? nlohmann::json(r.reentry_time) : nlohmann::json(nullptr);
  j["mean_altitude_start_m"] = number(st.mean_altitude_first);
  j["mean_altitude_end_m"] = number(st.mean_altitude_last);
  const double days = (st.t_last - st.t_first) / 86400.0;
  j["mean_decay_rate_m_per_day"] =
      number(days > 0.0 ? (st.mean_altitude_first - st.mean_altitude_last) / days : std::nan(""));
  // Drifts only where a statement applies (null otherwise, and the measure says why).
  const bool energy = st.energy_check != EnergyCheck::kNone;
  j["energy_drift_rel"] = energy ? nlohmann::json(st.energy_drift_rel) : nlohmann::json(nullptr);
  j["energy_drift_measure"] =
      std::string(describe(st.energy_check)) +
      (energy ? "; max |residual| / (K_rel + |E_rel - K_rel| at t = 0 + int |P - 2 W| dt), "
                "K_rel and E_rel the kinetic and total energy relative to the centre of mass"
              : "");
  j["energy_drift_j"] = energy ? nlohmann::json(st.energy_drift_j) : nlohmann::json(nullptr);
  j["energy_scale_j"] = st.energy_scale_j;
  j["orbital_energy_j"] = st.orbital_energy_j;
  const bool angmom = st.angmom_check != AngularMomentumCheck::kNone;
  j["angmom_drift_rel"] = angmom ? nlohmann::json(st.angmom_drift_rel) : nlohmann::json(nullptr);
  j["angmom_drift_measure"] =
      std::string(describe(st.angmom_check)) +
      (angmom ? "; max |change| / max |H_rel| over the run, H_rel the angular momentum about the "
                "centre of mass"
              : "");
  // Each part's own drift (theory.md 7.4), where the whole's statement is of it alone.
  nlohmann::json parts = nlohmann::json::array();
  const auto or_null = [](bool applies, double x) {
    return applies ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  for (const RunStatistics::PartDrift& p : st.parts)
    parts.push_back(
        {{"root", p.root},
         {"angmom_drift", or_null(angmom, p.angmom_drift)},
         {"angmom_drift_rel",
          or_null(angmom && st.angmom_scale > 0.0, p.angmom_drift / st.angmom_scale)},
         {"energy_drift_j", or_null(st.energy_check == EnergyCheck::kEnergy, p.energy_drift_j)}});
  j["part_drifts"] = parts;
  j["min_tension_n"] =
      st.min_tension < 1e299 ? nlohmann::json(st.min_tension) : nlohmann::json(nullptr);
  j["max_end_push_n"] =
      st.max_end_push >= 0.0 ? nlohmann::json(st.max_end_push) : nlohmann::json(nullptr);
  j["slack_events"] = st.slack_events;
  j["first_link"] = model.pinned() ? "pinned" : "free";
  j["dof"] = model.nvel;
  j["state_size"] = model.stateSize();
  j["orbit_period_s"] = model.orbit.period();
  j["version"] = version();
  return j.dump(2);
}

}  // namespace tethys
