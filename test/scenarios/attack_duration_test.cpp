// attacks[i].duration as the alternative to attacks[i].end (docs/scenarios.md, attacks): the same
// attack, and exactly one of the two.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::scenarios {
namespace {

std::string scenario_with(const std::string& attack) {
  return "simulation:\n"
         "  duration: 100\n"
         "trains:\n"
         "  leader: {position: 24000, velocity: 60}\n"
         "  followers:\n"
         "    - {position: 16000, velocity: 55}\n"
         "    - {position: 8000, velocity: 65}\n"
         "    - {position: 0, velocity: 70}\n"
         "attacks:\n"
         "  - " + attack + "\n";
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_scenario_text(text, "s.yaml", sets);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

// Everything but the text it came from.
Scenario meaning(Scenario s) {
  s.resolved_yaml.clear();
  s.sha256.clear();
  return s;
}

TEST(AttackDuration, ADurationGivesTheSameScenarioAsTheEndItImplies) {
  const Scenario by_end = load_scenario_text(scenario_with("{target: \"radio:3\", start: 30, end: 34}"), "s.yaml");
  const Scenario by_duration = load_scenario_text(scenario_with("{target: \"radio:3\", start: 30, duration: 4}"), "s.yaml");
  ASSERT_EQ(by_duration.attacks.size(), 1u);
  EXPECT_DOUBLE_EQ(by_duration.attacks[0].end_s, 34.0);
  EXPECT_EQ(meaning(by_duration), meaning(by_end));
}

TEST(AttackDuration, BothEndAndDurationIsAnErrorAtTheSecondOfThem) {
  EXPECT_EQ(error_of(scenario_with("{target: \"radio:3\", start: 30, end: 34, duration: 4}")),
            "s.yaml:10:45: error: attacks[0] gives both end and duration; "
            "expected exactly one of end (s, > start) and duration (s, > 0)");
  EXPECT_EQ(error_of(scenario_with("{target: \"radio:3\", duration: 4, start: 30, end: 34}")),
            "s.yaml:10:49: error: attacks[0] gives both end and duration; "
            "expected exactly one of end (s, > start) and duration (s, > 0)");
}

TEST(AttackDuration, NeitherEndNorDurationIsAnErrorAtTheEntry) {
  EXPECT_EQ(error_of(scenario_with("{target: \"radio:3\", start: 30}")),
            "s.yaml:10:5: error: attacks[0] has neither end nor duration; "
            "expected exactly one of end (s, > start) and duration (s, > 0)");
}

TEST(AttackDuration, ADurationMustBePositive) {
  EXPECT_EQ(error_of(scenario_with("{target: \"radio:3\", start: 30, duration: 0}")),
            "s.yaml:10:46: error: attacks[0].duration = 0 is out of range; expected a number in (0, 1e+09] (s)");
}

TEST(AttackDuration, SettingADurationOnAnEntryWithAnEndIsRefusedAtTheArgument) {
  EXPECT_EQ(error_of(scenario_with("{target: \"radio:3\", start: 30, end: 34}"), {"attacks[0].duration=4"}),
            "--set 'attacks[0].duration=4': error: attacks[0] gives both end and duration; "
            "expected exactly one of end (s, > start) and duration (s, > 0)");
}

TEST(AttackDuration, ReplacingTheWholeEntrySwitchesItToADuration) {
  const Scenario s = load_scenario_text(scenario_with("{target: \"radio:3\", start: 30, end: 34}"), "s.yaml",
                                        {"attacks[0]={target: \"radio:2\", start: 40, duration: 2.5}"});
  ASSERT_EQ(s.attacks.size(), 1u);
  EXPECT_EQ(s.attacks[0].target, "radio:2");
  EXPECT_DOUBLE_EQ(s.attacks[0].start_s, 40.0);
  EXPECT_DOUBLE_EQ(s.attacks[0].end_s, 42.5);
}

}  // namespace
}  // namespace railcosim::scenarios
