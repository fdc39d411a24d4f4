// Scenario::resolved_yaml (the tree after base: and --set) loads back to the same scenario, for
// every shipped scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::scenarios {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> shipped_scenarios() {
  std::vector<fs::path> out;
  for (const char* dir : {"paper", "what-if"}) {
    for (const auto& e : fs::directory_iterator(fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios" / dir)) {
      if (e.path().extension() == ".yaml") out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The values only: where the scenario was read from differs by construction.
Scenario values_of(Scenario s) {
  s.file.clear();
  s.sources.clear();
  s.sha256.clear();
  s.resolved_yaml.clear();
  return s;
}

TEST(ResolvedYaml, EveryShippedScenarioLoadsBackFromItsResolvedYamlToTheSameValues) {
  const auto files = shipped_scenarios();
  ASSERT_GE(files.size(), 14u);
  for (const fs::path& f : files) {
    const Scenario s = load_scenario(f.string());
    ASSERT_FALSE(s.resolved_yaml.empty()) << f;
    EXPECT_EQ(s.resolved_yaml.find("base:"), std::string::npos) << f;
    const Scenario back = load_scenario_text(s.resolved_yaml, "resolved.yaml");
    EXPECT_TRUE(values_of(back) == values_of(s)) << f << "\n" << s.resolved_yaml;
    EXPECT_EQ(back.resolved_yaml, s.resolved_yaml) << f;  // emitting is a fixed point
  }
}

TEST(ResolvedYaml, AnOverriddenScenarioLoadsBackWithTheOverride) {
  const fs::path f = fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios/what-if/realistic-gsmr-compensated.yaml";
  const Scenario s = load_scenario(f.string(), {"attacks[0].end=40", "network.sizes.header_bits=80", "name='x y: z'"});  // the value is YAML: quoted, it is text
  const Scenario back = load_scenario_text(s.resolved_yaml, "resolved.yaml");
  EXPECT_TRUE(values_of(back) == values_of(s)) << s.resolved_yaml;
  EXPECT_DOUBLE_EQ(back.attacks.at(0).end_s, 40.0);
  EXPECT_EQ(back.network.sizes.header_bits, 80u);
  EXPECT_EQ(back.name, "x y: z");
}

TEST(ResolvedYaml, QuotedTextStaysTextAndPlainNumbersStayNumbers) {
  const std::string text =
      "name: \"1\"\n"
      "simulation: {duration: 10}\n"
      "trains:\n"
      "  leader: {position: 24000, velocity: 60}\n"
      "  followers: [{position: 16000, velocity: 55}]\n";
  const Scenario s = load_scenario_text(text, "q.yaml");
  EXPECT_NE(s.resolved_yaml.find("name: \"1\""), std::string::npos) << s.resolved_yaml;
  EXPECT_NE(s.resolved_yaml.find("duration: 10\n"), std::string::npos) << s.resolved_yaml;
  EXPECT_EQ(load_scenario_text(s.resolved_yaml, "r.yaml").name, "1");
}

// Issue 12 (scale): a Simulation keeps the scenario without its resolved text (the caller has
// it); every value is the scenario's.
TEST(ResolvedYaml, ASimulationKeepsTheScenarioWithoutItsResolvedText) {
  for (const char* rel : {"scenarios/paper/attack-train3.yaml", "scenarios/what-if/line-200km-rbc-attack.yaml"}) {
    const Scenario s = load_scenario((fs::path(RAILCOSIM_SOURCE_DIR) / rel).string());
    ASSERT_FALSE(s.resolved_yaml.empty()) << rel;
    const Simulation sim(s, s.simulation.seed);
    EXPECT_TRUE(sim.scenario().resolved_yaml.empty()) << rel;
    Scenario expected = s;
    expected.resolved_yaml.clear();
    EXPECT_TRUE(sim.scenario() == expected) << rel;
    EXPECT_EQ(sim.scenario().sha256, s.sha256) << rel;  // summary.json reads it from here
  }
}

}  // namespace
}  // namespace railcosim::scenarios
