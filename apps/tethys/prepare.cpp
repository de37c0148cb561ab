// Reading a scenario for the subcommands (every refusal located, exit 2), and writing their
// result files.
#include <cstdio>

#include "commands.hpp"
#include "run/run_results.hpp"
#include "run/run_state.hpp"

namespace tethys::app {

bool prepare(const std::string& path, const std::vector<std::string>& sets, Prepared& out) {
  try {
    out.scenario = loadScenario(path, sets);
    out.model = compileScenario(out.scenario);
    // (from the links' initial conditions, or a new phase from a saved state)
    const ScenarioStart start = scenarioStart(out.scenario, out.model);
    if (start.model) out.model = *start.model;  // (in the saved run's parts: theory.md 7.4)
    out.y0 = start.y;
    out.start_rows = start.rows;
    out.scenario.spec.simulation.start_time = start.t;
    return true;
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "tethys: %s\n", e.what());
  } catch (const StateFileError& e) {
    std::fprintf(stderr, "tethys: %s: initial.state_file: %s\n",
                 out.scenario.locate("initial.state_file").c_str(), e.what());
  }
  return false;
}

bool oneChain(const Prepared& p, const char* command) {
  if (p.model.partEnd(0) == p.model.numLinks()) return true;
  std::fprintf(stderr,
               "tethys %s: %s: the system starts in parts (a new phase from a state saved after "
               "a release or a cut); %s takes one chain\n",
               command, p.scenario.locate("initial.state_file").c_str(), command);
  return false;
}

int writeOutput(const std::string& command, const std::string& dir, const std::string& name,
                const std::string& text) {
  try {
    writeFileAtomically(dir, name, text);
  } catch (const WriteError& e) {
    std::fprintf(stderr, "tethys %s: %s\n", command.c_str(), e.what());
    return kExitWriteFailed;
  }
  std::printf("%s: %s/%s\n", command.c_str(), dir.c_str(), name.c_str());
  return kExitOk;
}

}  // namespace tethys::app
