// DIR/state.json: where a completed run stands, to continue it (`tethys run --from DIR`;
// docs/scenario.md "Continuing a run", docs/theory.md 7.2). The checkpoint with the layout of
// its state (every entry's name), the settings a continuation must share, and the time series'
// pitch continuity. Doubles are written with 17 significant digits: read back to the bit.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "tethys/checkpoint.hpp"
#include "tethys/model.hpp"
#include "tethys/scenario.hpp"
#include "tethys/spec.hpp"

namespace tethys {

/// The name of the state file in a run's folder, and its format's version.
inline constexpr char kStateFileName[] = "state.json";
inline constexpr int kStateFormatVersion = 1;
/// Largest state file read [bytes] (a 1001-link chain's is about 2 MB).
inline constexpr long long kMaxStateFileBytes = 256LL << 20;

/// A state file that cannot continue this run: unreadable, not one, or of another model or
/// settings. what() says which and why.
class StateFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SavedRun {
  RunCheckpoint checkpoint;
  AngleHistory rows;  // the time series' pitch continuity at checkpoint.t
};

/// The text of DIR/state.json for the run of `model` under `sim` that ended at `checkpoint`.
std::string stateJson(const Model& model, const SimulationSpec& sim, const SavedRun& run);
/// DIR/state.json read for a continuation of `model` under `sim` (the same state layout, method,
/// tolerances, output interval and events, and a duration after its end); StateFileError
/// otherwise.
SavedRun readStateFile(const std::string& path, const Model& model, const SimulationSpec& sim);
/// Where a run of the scenario starts (docs/scenario.md "initial"): at t = 0 from the links'
/// initial conditions (scenarioInitialState), or, with `initial: {state_file: FILE}`, at the
/// time of the state FILE saved (a state.json, or the folder of a run) with that state: any
/// scenario whose state is laid out the same once the saved run's releases and cuts are made on
/// its model (the same structure) may start a new phase from it; the model in parts they make
/// (theory.md 7.4) is the one to run, its events checked on it. StateFileError for a file that
/// is not such a state, ScenarioError as scenarioInitialState and for events that the model in
/// parts cannot have.
struct ScenarioStart {
  double t = 0.0;  // [s] SimulationSpec::start_time
  VecX y;
  std::shared_ptr<const Model> model;  // the scenario's model in parts, or null: its own
  /// The saved run's pitch continuity at t (a new phase's angles go on counting revolutions).
  std::optional<AngleHistory> rows;
};
ScenarioStart scenarioStart(const LoadedScenario& scenario, const Model& model);

/// The same from the file's text (source names it in errors).
SavedRun parseStateJson(const std::string& text, const std::string& source, const Model& model,
                        const SimulationSpec& sim);

}  // namespace tethys
