#include "scenario_text.hpp"

#include <gtest/gtest.h>

#include "tethys/model.hpp"
#include "tethys/scenario.hpp"

namespace tethys::testing {

const std::string kGoodScenario = R"(name: t
orbit: {altitude_km: 289, first_link: pinned}
links:
  - name: station
    rigid:
      mass_kg: 90000
      inertia_kgm2: [[1091430, -8135, 328108], [-8135, 8646050, 27116], [328108, 27116, 8286760]]
  - name: tether
    tether:
      ea_n: 61645
      density_kg_per_m: 0.0049
      modes: {longitudinal: 1, in_plane: 1, out_of_plane: 1}
      length: {profile: constant, length_m: 20000}
    attachment: {offset_m: [1, 1, 1]}
  - name: sub
    rigid: {mass_kg: 500, inertia_kgm2: [200, 400, 400]}
simulation:
  duration_s: 100
  integrator: {rtol: 1.0e-9, atol: 1.0e-9}
)";

std::string editGoodScenario(const std::string& from, const std::string& to) {
  std::string s = kGoodScenario;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

std::string errorOf(const std::string& text, const std::vector<std::string>& sets) {
  try {
    const LoadedScenario sc = parseScenario(text, "case.yaml", sets);
    scenarioInitialState(sc, compileScenario(sc));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tethys::testing
