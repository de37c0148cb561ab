#include "fuzz_input.hpp"

#include <sstream>
#include <vector>

#include <algorithm>

#include <cmath>
#include <cstring>
#include <limits>

#include "run/run_state.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/outputs.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace tethys::fuzz {

namespace {
constexpr long kFuzzSteps = 200;
constexpr char kStateMarker[] = "\n--- state.json ---\n";
}  // namespace

Outcome runInput(const uint8_t* data, size_t size, std::string* what) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  size_t pos = 0;
  while (input.compare(pos, 6, "--set ") == 0) {
    const size_t end = input.find('\n', pos);
    const size_t stop = end == std::string::npos ? input.size() : end;
    sets.push_back(input.substr(pos + 6, stop - pos - 6));
    pos = end == std::string::npos ? input.size() : end + 1;
  }
  const size_t mark = input.find(kStateMarker, pos);
  const std::string yaml = input.substr(pos, mark == std::string::npos ? mark : mark - pos);
  const std::string state =
      mark == std::string::npos ? "" : input.substr(mark + std::strlen(kStateMarker));
  try {
    const LoadedScenario sc = parseScenario(yaml, "fuzz.yaml", sets);
    const Model model = compileScenario(sc);
    const VecX y0 = scenarioInitialState(sc, model);
    Workspace ws(model);
    VecX ydot(model.stateSize());
    evaluateDerivative(model, ws, 0.0, y0.data(), ydot.data());
    // A few steps of the scenario's own integrator (its method and tolerances), the output
    // rows formed as a run forms them: at most kFuzzSteps steps and three output intervals.
    SimulationSpec sim = sc.spec.simulation;
    sim.duration = std::min(sim.duration, 3.0 * sim.output_interval);
    sim.max_steps = std::min(sim.max_steps, kFuzzSteps);
    const OutputTable table(model);
    std::vector<double> row;
    SimulationCallbacks callbacks;
    callbacks.output = [&](double t, const double* y) {
      table.row(model, ws, t, y, row);
      return true;
    };
    simulate(model, sim, y0, callbacks);  // (a failure is a result, not an exception)
    if (mark != std::string::npos) {      // a continuation from the state file: a few steps more
      // (the scenario's settings, and an end after any saved one; then three intervals on)
      SimulationSpec on = sc.spec.simulation;
      on.duration = std::numeric_limits<double>::infinity();
      const SavedRun saved = parseStateJson(state, "fuzz state.json", model, on);
      sim.duration = saved.checkpoint.t + 3.0 * sim.output_interval;
      if (std::isfinite(sim.duration)) simulate(model, sim, saved.checkpoint, callbacks);
    }
    return Outcome::kAccepted;
  } catch (const ScenarioError& e) {
    if (what) *what = e.what();
    return Outcome::kRefused;
  } catch (const StateFileError& e) {
    if (what) *what = e.what();
    return Outcome::kRefused;
  } catch (const std::exception& e) {
    if (what) *what = e.what();
    return Outcome::kUnexpected;
  }
}

}  // namespace tethys::fuzz
