// Relative equilibria in the local orbital frame (docs/theory.md 12.4).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "../support/paper_systems.hpp"
#include "tethys/modes.hpp"
#include "tethys/scenario.hpp"

namespace tethys {
namespace {

namespace fs = std::filesystem;

Model fig5(const std::vector<std::string>& sets = {}) {
  const fs::path file =
      fs::path(TETHYS_SOURCE_DIR) / "scenarios" / "stss-3body-stationkeeping.yaml";
  return compileScenario(loadScenario(file.string(), sets));
}

TEST(Equilibrium, Explore) {
  const Model model = fig5();
  const VecX y0 = initialState(model);
  std::vector<VecX> starts = {y0};
  for (VecX& s : randomStarts(model, 0.0, y0, 400, 1)) starts.push_back(s);
  const EquilibriumSearch s = findEquilibria(model, 0.0, starts);
  std::printf("distinct %zu, failed %d (best %.3g %s: %s)\n", s.distinct.size(), s.not_converged,
              s.best_failure.residual, s.best_failure.worst.c_str(),
              s.best_failure.message.c_str());
  for (const DistinctEquilibrium& d : s.distinct) {
    std::printf(
        "from %d starts, residual %.2e after %d iterations, neutral %d, unstable %d "
        "(max growth %.3e):",
        d.starts, d.equilibrium.residual, d.equilibrium.iterations,
        d.equilibrium.neutral_directions, d.unstable_modes, d.max_growth_rate);
    for (const auto& [name, v] : configurationInOrbitalFrame(model, 0.0, d.equilibrium.y))
      std::printf(" %s %.4f", name.c_str(),
                  name.find("pitch") != std::string::npos ||
                          name.find("roll") != std::string::npos ||
                          name.find("yaw") != std::string::npos
                      ? v / kDegToRad
                      : v);
    std::printf("\n");
    const Linearization lin = linearize(model, 0.0, d.equilibrium.y);
    for (const Mode& m : naturalModes(lin))
      if (isGrowing(m, model.orbit.meanMotion()))
        std::printf("   lambda/n = %.4e %+.4ei  dominant %s\n",
                    m.eigenvalue.real() / model.orbit.meanMotion(),
                    m.eigenvalue.imag() / model.orbit.meanMotion(),
                    lin.participantName(m.dominant).c_str());
  }
}

}  // namespace
}  // namespace tethys
namespace tethys {
namespace {
TEST(Equilibrium, ExploreFailures) {
  const Model model = fig5();
  const VecX y0 = initialState(model);
  int k = 0;
  for (VecX& s : randomStarts(model, 0.0, y0, 400, 1)) {
    const Equilibrium e = findEquilibrium(model, 0.0, s);
    if (!e.converged && k++ < 40)
      std::printf("fail: %.2e %s it %d: %s\n", e.residual, e.worst.c_str(), e.iterations,
                  e.message.substr(0, 30).c_str());
  }
}
}  // namespace
}  // namespace tethys
