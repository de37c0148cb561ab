#include "fuzz_input.hpp"

#include <sstream>
#include <vector>

#include <algorithm>

#include "tethys/dynamics.hpp"
#include "tethys/outputs.hpp"
#include "tethys/scenario.hpp"
#include "tethys/simulate.hpp"

namespace tethys::fuzz {

namespace {
constexpr long kFuzzSteps = 200;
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
  try {
    const LoadedScenario sc = parseScenario(input.substr(pos), "fuzz.yaml", sets);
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
    return Outcome::kAccepted;
  } catch (const ScenarioError& e) {
    if (what) *what = e.what();
    return Outcome::kRefused;
  } catch (const std::exception& e) {
    if (what) *what = e.what();
    return Outcome::kUnexpected;
  }
}

}  // namespace tethys::fuzz
