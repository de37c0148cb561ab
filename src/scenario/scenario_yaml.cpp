#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>

#include "environment/space_weather.hpp"
#include "integrate/events.hpp"
#include "scenario/regular_file.hpp"
#include "scenario/yaml_reader.hpp"
#include "tethys/errors.hpp"
#include "tethys/limits.hpp"
#include "tethys/model.hpp"
#include "tethys/scenario.hpp"

namespace tethys {

using detail::applyOverride;
using detail::isSafeName;
using detail::OverrideValue;
using detail::readEnvironment;
using detail::Reader;
using detail::readLink;
using detail::readOrbit;
using detail::readSimulation;
using detail::secondDocumentLine;

ScenarioError::ScenarioError(const std::string& location, const std::string& key,
                             const std::string& message)
    : std::runtime_error(location + ": " + (key.empty() ? "" : "'" + key + "': ") + message),
      location_(location),
      key_(key),
      message_(message) {}

std::string LoadedScenario::locate(const std::string& key) const {
  std::string k = key;
  while (true) {
    const auto it = locations.find(k);
    if (it != locations.end()) return it->second;
    const auto dot = k.find_last_of('.');
    if (dot == std::string::npos) return source;
    k = k.substr(0, dot);
  }
}

namespace {

LoadedScenario parseScenarioText(const std::string& text, const std::string& source,
                                 const std::vector<std::string>& overrides) {
  if (text.size() > static_cast<size_t>(kMaxScenarioBytes))
    throw ScenarioError(source, "",
                        "a scenario has at most " + std::to_string(kMaxScenarioBytes) + " bytes");
  // The overrides are bounded as the file is: their text together at most kMaxScenarioBytes
  // (a 100 MB description by --set was accepted).
  size_t override_bytes = 0;
  for (const std::string& o : overrides) {
    override_bytes += o.size();
    if (override_bytes > static_cast<size_t>(kMaxScenarioBytes))
      throw ScenarioError("--set " + o.substr(0, o.find('=')) + "=...", "",
                          "the --set values have at most " + std::to_string(kMaxScenarioBytes) +
                              " bytes together, as a scenario file");
  }
  if (const int line = secondDocumentLine(text); line > 0)
    throw ScenarioError(source + ":" + std::to_string(line) + ":1", "",
                        "a scenario file holds one YAML document; this starts a second one");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(
        source + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1),
        "", "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) {
    // (an empty file has no mark: its first line)
    const YAML::Mark m = root.Mark();
    const int line = m.line >= 0 ? m.line + 1 : 1, column = m.column >= 0 ? m.column + 1 : 1;
    throw ScenarioError(source + ":" + std::to_string(line) + ":" + std::to_string(column), "",
                        std::string("a scenario file is a mapping with orbit, links and "
                                    "simulation, not ") +
                            (root.IsSequence() ? "a list"
                             : root.IsScalar() ? "a single value"
                                               : "an empty document"));
  }
  std::vector<OverrideValue> set_values;
  for (const auto& o : overrides)
    for (OverrideValue& v : applyOverride(root, o)) set_values.push_back(std::move(v));
  LoadedScenario out;
  out.source = source;
  Reader r(source, out, set_values);
  r.allowKeys(
      root, "",
      {"name", "description", "orbit", "environment", "links", "simulation", "initial", "events"});
  ScenarioSpec& spec = out.spec;
  if (const YAML::Node name = r.optional(root, "", "name")) {
    spec.system.name = r.text(name, "name");
    if (!isSafeName(spec.system.name, true))
      r.fail(name, "name",
             "the name names the output directory out/<name>: 1 to 64 letters, digits, '_', "
             "'-' or '.', starting with a letter or digit");
  } else {
    spec.system.name = "scenario";
  }
  spec.system.orbit = readOrbit(r, r.required(root, "", "orbit"));
  if (const YAML::Node env = r.optional(root, "", "environment"))
    spec.system.environment = readEnvironment(r, env);
  const YAML::Node links = r.required(root, "", "links");
  if (!links.IsSequence() || links.size() == 0)
    r.fail(links, "links", "expected a list of links (- name: ...)");
  std::set<std::string> names;
  for (size_t i = 0; i < links.size(); ++i)
    spec.system.links.push_back(readLink(r, links[i], i, names));
  if (const YAML::Node ic = r.optional(root, "", "initial")) {
    if (ic.IsMap()) {  // a new phase from a saved state (docs/scenario.md "initial")
      r.allowKeys(ic, "initial", {"state_file"});
      out.initial_state_file =
          r.text(r.required(ic, "initial", "state_file"), "initial.state_file");
      if (out.initial_state_file.empty())
        r.fail(ic, "initial.state_file", "expected a state file or the folder of a run");
    } else if (!ic.IsScalar() || ic.Scalar() != "equilibrium") {
      r.fail(ic, "initial",
             "expected 'equilibrium' (the whole system at a relative equilibrium) or "
             "{state_file: FILE} (the state a run saved)");
    } else {
      for (LinkSpec& l : spec.system.links) l.initial.equilibrium = true;  // (theory.md 12.4)
    }
  }
  spec.simulation = readSimulation(r, r.required(root, "", "simulation"), spec.system);
  if (const YAML::Node events = r.optional(root, "", "events"))
    spec.simulation.events = detail::readEvents(r, events);
  return out;
}

// Refused at `key` unless the days of sw (a file's or the scenario's table, `what`) cover the run,
// from the epoch's 3-hour ap history (60 h before) to its end, with every index (T 86a).
void requireCoverage(const LoadedScenario& scenario, const SpaceWeather& sw, const std::string& key,
                     const std::string& what) {
  double jd0 = 0.0;
  if (!parseEpoch(scenario.spec.system.environment.epoch, jd0)) return;  // (refused later)
  const double jd1 = jd0 + scenario.spec.simulation.duration / 86400.0;
  const double gap = sw.uncoveredIn(jd0, jd1);
  if (std::isnan(gap)) return;
  auto date = [](double jd) {
    int year = 0, month = 0, day = 0;
    calendarDate(jd, year, month, day);
    char text[16];
    std::snprintf(text, sizeof text, "%04d-%02d-%02d", year, month, day);
    return std::string(text);
  };
  throw ScenarioError(scenario.locate(key), key,
                      what + " has no complete indices for " + date(gap) +
                          " (UTC), which the run needs: its days from 60 h before the epoch (the "
                          "3-hour ap history) to its end, " +
                          date(jd0 - 2.5) + " to " + date(jd1));
}

// The atmosphere's activity by day (theory.md T 86a): a space-weather file relative to base (the
// scenario's folder; the working directory for a scenario given as text), read and parsed, or
// the scenario's own table; either refused with its location unless it covers the run.
void loadSpaceWeather(LoadedScenario& scenario, const std::filesystem::path& base) {
  AtmosphereSpec& a = scenario.spec.system.environment.atmosphere;
  if (a.space_weather_file.empty()) {
    if (a.space_weather)
      requireCoverage(scenario, *a.space_weather, "environment.atmosphere.activity",
                      "the activity table");
    return;
  }
  const std::string key = "environment.atmosphere.space_weather";
  const std::string where = scenario.locate(key);
  std::filesystem::path file(a.space_weather_file);
  if (file.is_relative() && !base.empty()) file = base / file;
  const detail::RegularFileRead read =
      detail::readRegularFile(file.string(), kMaxSpaceWeatherBytes);
  if (read.open_errno)
    throw ScenarioError(where, key,
                        "cannot open " + file.string() + ": " + std::strerror(read.open_errno));
  if (!read.regular) throw ScenarioError(where, key, file.string() + " is not a regular file");
  if (!read.read)
    throw ScenarioError(where, key,
                        file.string() + " has " + std::to_string(read.bytes) +
                            " bytes; a space-weather file here has at most " +
                            std::to_string(kMaxSpaceWeatherBytes));
  SpaceWeather sw;
  try {
    sw = parseSpaceWeather(read.text, file.string());
  } catch (const SpaceWeatherError& e) {
    throw ScenarioError(e.where, key, e.what());
  }
  requireCoverage(scenario, sw, key, file.string());
  a.space_weather = std::make_shared<const SpaceWeather>(std::move(sw));
}

}  // namespace

LoadedScenario parseScenario(const std::string& text, const std::string& source,
                             const std::vector<std::string>& overrides) {
  LoadedScenario scenario = parseScenarioText(text, source, overrides);
  loadSpaceWeather(scenario, {});
  return scenario;
}

LoadedScenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  // Refused unless a regular file of at most kMaxScenarioBytes, before anything is read.
  const detail::RegularFileRead file = detail::readRegularFile(path, kMaxScenarioBytes);
  if (file.open_errno)
    throw ScenarioError(path, "", std::string("cannot open: ") + std::strerror(file.open_errno));
  if (!file.regular) throw ScenarioError(path, "", "a scenario must be a regular file");
  if (!file.read)
    throw ScenarioError(path, "",
                        "the file has " + std::to_string(file.bytes) +
                            " bytes; a scenario has at most " + std::to_string(kMaxScenarioBytes));
  const std::string& text = file.text;
  LoadedScenario scenario = parseScenarioText(text, path, overrides);
  // (a relative state file or space-weather file is the scenario folder's)
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const std::filesystem::path state(scenario.initial_state_file);
  if (!scenario.initial_state_file.empty() && state.is_relative())
    scenario.initial_state_file = (folder / state).string();
  loadSpaceWeather(scenario, folder);
  return scenario;
}

namespace {

// Work the simulation would ask for that the model reveals: a prescribed sinusoid needs about
// kStepsPerCycle steps per cycle, so f * duration * kStepsPerCycle must fit in max_steps.
void checkSimulationWork(const SystemSpec& system, const SimulationSpec& sim) {
  for (const LinkSpec& l : system.links)
    for (const Profile* p : {&l.attachment.x, &l.attachment.y, &l.attachment.z}) {
      const double steps = p->frequency() * sim.duration * limits::kStepsPerCycle;
      if (steps > static_cast<double>(sim.max_steps)) {
        std::ostringstream msg;
        msg << "a sinusoid at " << p->frequency() << " Hz over " << sim.duration
            << " s needs about " << steps << " integrator steps, more than max_steps ("
            << sim.max_steps << ")";
        throw SpecError("links." + l.name + ".attachment.frequency_hz", msg.str());
      }
    }
}

}  // namespace

// Runs fn, turning a SpecError into a ScenarioError at the key's location in the scenario.
template <typename Fn>
auto located(const LoadedScenario& scenario, Fn fn) {
  try {
    return fn();
  } catch (const SpecError& e) {
    throw ScenarioError(scenario.locate(e.where()), e.where(), e.message());
  }
}

Model compileScenario(const LoadedScenario& scenario) {
  return located(scenario, [&] {
    checkSimulationWork(scenario.spec.system, scenario.spec.simulation);
    Model model = compile(scenario.spec.system);
    detail::validateEvents(model, scenario.spec.simulation.events);
    detail::validateBeadTethers(model, scenario.spec.simulation);
    return model;
  });
}

void checkScenarioEvents(const LoadedScenario& scenario, const Model& model) {
  located(scenario, [&] { detail::validateEvents(model, scenario.spec.simulation.events); });
}

VecX scenarioInitialState(const LoadedScenario& scenario, const Model& model) {
  return located(scenario, [&] { return initialState(model); });
}

}  // namespace tethys
