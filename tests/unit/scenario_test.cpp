// Scenario files: every shipped scenario reads and compiles; bad input gets an error naming the
// file, line, column and key.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/random_chain.hpp"
#include "../support/scenario_text.hpp"
#include "tethys/dynamics.hpp"
#include "tethys/model.hpp"
#include "tethys/scenario.hpp"

namespace tethys {
namespace {

using testing::errorOf;
const std::string& kGood = testing::kGoodScenario;
const auto& edit = testing::editGoodScenario;

TEST(Scenario, ShippedScenariosCompile) {
  const std::filesystem::path dir = std::filesystem::path(TETHYS_SOURCE_DIR) / "scenarios";
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) {
    if (f.path().extension() != ".yaml") continue;
    const LoadedScenario sc = loadScenario(f.path().string());
    const Model m = compileScenario(sc);
    const VecX y0 = initialState(m);
    EXPECT_TRUE(y0.allFinite()) << f.path();
    EXPECT_EQ(m.name, f.path().stem().string()) << "a scenario's name matches its file name";
    ++n;
  }
  EXPECT_EQ(n, 19);
}

// The stiff benchmark's files (bench/scenarios, docs/performance.md 3) are the chain the C++
// benchmark builds for other lengths (testing::stiffChain): the same initial state and the same
// derivative there.
TEST(Scenario, StiffBenchmarkFilesAreTheStiffChain) {
  for (int modes : {1, 3}) {
    const std::string file = std::string(TETHYS_SOURCE_DIR) + "/bench/scenarios/chain-21-" +
                             (modes == 1 ? "1mode" : "3modes") + ".yaml";
    const LoadedScenario sc = loadScenario(file);
    const Model from_file = compileScenario(sc);
    const Model built = compile(testing::stiffChain(21, modes));
    const VecX y_file = scenarioInitialState(sc, from_file), y_built = initialState(built);
    ASSERT_EQ(y_file.size(), y_built.size()) << file;
    EXPECT_LE((y_file - y_built).cwiseAbs().maxCoeff(), 1e-12) << file;
    Workspace ws_file(from_file), ws_built(built);
    VecX f_file(y_file.size()), f_built(y_built.size());
    ASSERT_TRUE(evaluateDerivative(from_file, ws_file, 0.0, y_file.data(), f_file.data()));
    ASSERT_TRUE(evaluateDerivative(built, ws_built, 0.0, y_file.data(), f_built.data()));
    EXPECT_LE((f_file - f_built).cwiseAbs().maxCoeff(), 1e-12 * f_file.cwiseAbs().maxCoeff())
        << file;
  }
}

TEST(Scenario, GoodScenarioHasNoError) {
  EXPECT_EQ(errorOf(kGood), "");
}

TEST(Scenario, UnknownKeySuggestsTheClosest) {
  const std::string e = errorOf(edit("ea_n: 61645", "ea_N: 61645"));
  EXPECT_NE(e.find("case.yaml:10:7"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'ea_N'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'ea_n'"), std::string::npos) << e;
}

TEST(Scenario, MissingRequiredKey) {
  const std::string e = errorOf(edit("      density_kg_per_m: 0.0049\n", ""));
  EXPECT_NE(e.find("missing required key 'density_kg_per_m'"), std::string::npos) << e;
  EXPECT_NE(e.find("case.yaml:10:"), std::string::npos) << e;
}

TEST(Scenario, WrongType) {
  const std::string e = errorOf(edit("mass_kg: 90000", "mass_kg: heavy"));
  EXPECT_NE(e.find("case.yaml:6:16"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number, got 'heavy'"), std::string::npos) << e;
  EXPECT_NE(e.find("links.station.rigid.mass_kg"), std::string::npos) << e;
}

TEST(Scenario, ValuesOutOfRangeNameTheirKeyAndLine) {
  struct Case {
    std::string from, to, key, line;
  };
  const std::vector<Case> cases = {
      {"mass_kg: 90000", "mass_kg: -1", "links.station.rigid.mass_kg", "case.yaml:6:"},
      {"ea_n: 61645", "ea_n: 0", "links.tether.tether.ea_n", "case.yaml:10:"},
      {"density_kg_per_m: 0.0049", "density_kg_per_m: -2", "links.tether.tether.density_kg_per_m",
       "case.yaml:11:"},
      {"length_m: 20000", "length_m: 0", "links.tether.tether.length", "case.yaml:13:"},
      {"[200, 400, 400]", "[200, 400, 700]", "links.sub.rigid.inertia_kgm2",
       "case.yaml:16:"},  // triangle
      {"[-8135, 8646050, 27116]", "[-8000, 8646050, 27116]", "links.station.rigid.inertia_kgm2",
       "case.yaml:7:"},
      {"[200, 400, 400]", "[200, -400, 400]", "links.sub.rigid.inertia_kgm2", "case.yaml:16:"},
      {"longitudinal: 1,", "longitudinal: -1,", "links.tether.tether.modes.longitudinal",
       "case.yaml:12:"},
      {"rtol: 1.0e-9", "rtol: 2", "simulation.integrator.rtol", "case.yaml:19:"},
      {"duration_s: 100", "duration_s: 0", "simulation.duration", "case.yaml:18:"},
  };
  for (const Case& c : cases) {
    const std::string e = errorOf(edit(c.from, c.to));
    EXPECT_NE(e.find(c.key), std::string::npos) << c.to << ": " << e;
    EXPECT_NE(e.find(c.line), std::string::npos) << c.to << ": " << e;
  }
}

TEST(Scenario, TableMustIncreaseInTime) {
  const std::string e =
      errorOf(edit("{profile: constant, length_m: 20000}",
                   "{profile: table, times_s: [0, 10, 5], lengths_m: [200, 300, 400]}"));
  EXPECT_NE(e.find("strictly increasing"), std::string::npos) << e;
  EXPECT_NE(e.find("case.yaml:13:"), std::string::npos) << e;
}

TEST(Scenario, ChainShapeIsChecked) {
  const std::string e = errorOf(
      edit("  - name: tether\n    tether:",
           "  - name: tether\n    rigid: {mass_kg: 1, inertia_kgm2: [1, 1, 1]}\n    tether:"));
  EXPECT_NE(e.find("either 'rigid:' or 'tether:'"), std::string::npos) << e;
}

TEST(Scenario, SetOverridesByLinkName) {
  const LoadedScenario sc =
      parseScenario(kGood, "case.yaml",
                    {"links.tether.tether.damping=0.01", "simulation.duration_s=600",
                     "links.sub.rigid.center_of_mass_m=[0.5, 0, 0]"});
  EXPECT_DOUBLE_EQ(sc.spec.system.links[1].tether.damping, 0.01);
  EXPECT_DOUBLE_EQ(sc.spec.simulation.duration, 600.0);
  EXPECT_DOUBLE_EQ(sc.spec.system.links[2].rigid.center_of_mass.x(), 0.5);
}

TEST(Scenario, SetUnknownLinkIsAnError) {
  const std::string e = errorOf(kGood, {"links.tehter.tether.damping=0"});
  EXPECT_NE(e.find("unknown link 'tehter'"), std::string::npos) << e;
  EXPECT_NE(e.find("station, tether, sub"), std::string::npos) << e;
}

TEST(Scenario, SetEveryLinkWithAWildcard) {
  // links.*.K: every link that has the section K (the rigid bodies have no tether section).
  const LoadedScenario sc = parseScenario(
      kGood, "case.yaml", {"links.*.tether.damping=0.02", "links.*.rigid.mass_kg=321"});
  const auto& links = sc.spec.system.links;
  ASSERT_EQ(links.size(), 3u);
  EXPECT_DOUBLE_EQ(links[1].tether.damping, 0.02);
  EXPECT_DOUBLE_EQ(links[0].rigid.mass, 321.0);
  EXPECT_DOUBLE_EQ(links[2].rigid.mass, 321.0);
  EXPECT_EQ(links[1].kind, LinkKind::kTether);  // (no rigid section was made for the tether)
  // A value refused in one of the links it reached is located at the override.
  const std::string e = errorOf(kGood, {"links.*.tether.ea_n=-5"});
  EXPECT_NE(e.find("--set links.*.tether.ea_n=-5"), std::string::npos) << e;
  EXPECT_NE(e.find("EA"), std::string::npos) << e;
}

TEST(Scenario, SetALinkByIndex) {
  const LoadedScenario sc = parseScenario(
      kGood, "case.yaml", {"links[2].rigid.mass_kg=55", "links[1].attachment.offset_m[2]=3"});
  EXPECT_DOUBLE_EQ(sc.spec.system.links[2].rigid.mass, 55.0);
  Vec3 offset, rate, accel;
  sc.spec.system.links[1].attachment.evaluate(0.0, offset, rate, accel);
  EXPECT_EQ(offset, Vec3(1, 1, 3));  // (kGood's [1, 1, 1], its element 2 set)
  EXPECT_DOUBLE_EQ(sc.spec.system.links[0].rigid.mass, 90000.0);  // (kGood's station)
}

TEST(Scenario, BadWildcardsAndIndicesAreRefused) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"links.*.nope.x=1", "no entry of 'links' has the key 'nope'"},
      {"links.*=1", "a key must follow it"},
      {"links[3].rigid.mass_kg=1", "the list has 3 elements (indices from 0)"},
      {"links[-1].rigid.mass_kg=1", "an index is a whole number in brackets"},
      {"links[1x].rigid.mass_kg=1", "an index is a whole number in brackets"},
      {"links[0]=1", "key by key"},
      {"simulation[0].duration_s=1", "is not a list"},
      {"links.*[0].rigid.mass_kg=1", "not both"},
      {"orbit.altitude_km[0]=1", "is not a list"},
  };
  for (const auto& [set, message] : cases) {
    const std::string e = errorOf(kGood, {set});
    EXPECT_NE(e.find(message), std::string::npos) << set << ": " << e;
    EXPECT_NE(e.find("--set " + set), std::string::npos) << set << ": " << e;
  }
}

TEST(Scenario, SyntaxErrorHasALine) {
  const std::string e = errorOf("orbit: {altitude_km: 289\nlinks: [");
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
  EXPECT_NE(e.find("case.yaml:"), std::string::npos) << e;
}

}  // namespace
}  // namespace tethys
