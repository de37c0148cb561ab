// Every mapping of every shipped scenario given something that is not a mapping (a number, a
// word, a list, nothing) by --set: read, compiled and given its initial state, the scenario is
// either accepted (a section with a scalar shorthand: `length: 200`, `current: 1.5`) or refused
// with a located ScenarioError: at the --set argument, or at the file's key (file:line:column)
// that the value conflicts with. The review found `law: 5`
// under a reel, `reel=off` and a number for an attachment's control law answered with
// "internal error: yaml-cpp: operator[] call on a scalar" and exit 1.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tethys/errors.hpp"
#include "tethys/model.hpp"
#include "tethys/scenario.hpp"

namespace tethys {
namespace {

namespace fs = std::filesystem;

// The --set path of every mapping under node (links addressed by name), node's own included.
void mappingPaths(const YAML::Node& node, const std::string& path, std::vector<std::string>& out) {
  if (node.IsMap()) {
    if (!path.empty()) out.push_back(path);
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const std::string sub = path.empty() ? key : path + "." + key;
      if (path.empty() && key == "links" && kv.second.IsSequence()) {
        for (const YAML::Node& link : kv.second)
          mappingPaths(link, "links." + link["name"].Scalar(), out);
        continue;
      }
      mappingPaths(kv.second, sub, out);
    }
  }
}

TEST(SectionShape, EveryMappingGivenAScalarOrAListIsAcceptedOrRefusedWithItsLocation) {
  long refused = 0, accepted = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(TETHYS_SOURCE_DIR) / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string file = entry.path().string();
    std::vector<std::string> paths;
    mappingPaths(YAML::LoadFile(file), "", paths);
    ASSERT_GT(paths.size(), 5u) << file;
    for (const std::string& path : paths)
      for (const char* value : {"5", "off", "[1, 2]", "~", "''"}) {
        const std::string set = path + "=" + value;
        try {
          const LoadedScenario s = loadScenario(file, {set});
          const Model m = compileScenario(s);
          scenarioInitialState(s, m);
          ++accepted;
        } catch (const ScenarioError& e) {
          ++refused;
          // (at the argument, or at the file's key the value conflicts with)
          const std::string& at = e.location();
          EXPECT_TRUE(at == "--set " + set ||
                      (at.rfind(file + ":", 0) == 0 &&
                       std::count(at.begin() + file.size(), at.end(), ':') == 2))
              << file << " --set " << set << ": " << e.what();
        } catch (const std::exception& e) {
          ADD_FAILURE() << file << " --set " << set << ": not a ScenarioError: " << e.what();
        }
      }
  }
  std::printf("%ld refused, %ld accepted\n", refused, accepted);
  EXPECT_GT(refused, 500);
}

}  // namespace
}  // namespace tethys
