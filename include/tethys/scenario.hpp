// Scenario files (YAML): reading, `--set` overrides, and errors that name the file, line,
// column and key. Every key is documented in docs/scenario.md.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "tethys/spec.hpp"

namespace tethys {

/// An error in a scenario file or an override: "file:line:column: key: message".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& location, const std::string& key, const std::string& message);
  const std::string& location() const { return location_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::string location_, key_, message_;
};

/// Largest scenario file read [bytes] (the shipped ones are under 3 kB).
inline constexpr long kMaxScenarioBytes = 1 << 20;
/// [bytes] The largest space-weather file read (CelesTrak's SW-All.csv from 1957 has 3.6 MB).
inline constexpr long kMaxSpaceWeatherBytes = 64L << 20;

struct LoadedScenario {
  ScenarioSpec spec;
  std::string source;                            // file name
  std::map<std::string, std::string> locations;  // dotted key path -> "file:line:column"
  /// `initial: {state_file: FILE}`: the run starts from that saved state, at its time (a new
  /// phase; run_state.hpp reads it), FILE relative to the scenario's folder when read from a
  /// file. Empty: from the links' initial conditions.
  std::string initial_state_file;
  /// The location of a key path, or of its nearest ancestor that has one.
  std::string locate(const std::string& key) const;
};

/// Reads a scenario file and applies overrides "dotted.path=value" (links addressed by name,
/// e.g. "links.tether.tether.damping=0"). Throws ScenarioError.
LoadedScenario loadScenario(const std::string& path,
                            const std::vector<std::string>& overrides = {});
/// The same from YAML text (source names it in errors).
LoadedScenario parseScenario(const std::string& yaml_text, const std::string& source,
                             const std::vector<std::string>& overrides = {});

/// Reads the scenario and compiles its model; compile errors are reported at the key's location.
struct Model;
Model compileScenario(const LoadedScenario& scenario);
/// initialState(model) with its errors (an equilibrium that does not converge) located in the
/// scenario like compile errors.
VecX scenarioInitialState(const LoadedScenario& scenario, const Model& model);
/// The scenario's events checked on another model than its own (a new phase's, in the parts a
/// saved run's releases and cuts made: theory.md 7.4), refused at their location as in
/// compileScenario.
void checkScenarioEvents(const LoadedScenario& scenario, const Model& model);

}  // namespace tethys
