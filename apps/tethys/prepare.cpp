// Reading a scenario for the subcommands (every refusal located, exit 2), and writing their
// result files.
#include <cstdio>

#include "commands.hpp"
#include "run/run_results.hpp"

namespace tethys::app {

bool prepare(const std::string& path, const std::vector<std::string>& sets, Prepared& out) {
  try {
    out.scenario = loadScenario(path, sets);
    out.model = compileScenario(out.scenario);
    out.y0 = scenarioInitialState(out.scenario, out.model);
    return true;
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "tethys: %s\n", e.what());
  }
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
