// Each class of bad scenario input is rejected before anything runs, with one line
// "file:line:col: error: what; expected" at the position of the offending text.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::scenarios {
namespace {

const std::string kMinimal =
    "simulation:\n"
    "  duration: 10\n"
    "trains:\n"
    "  leader: {position: 24000, velocity: 60}\n"
    "  followers:\n"
    "    - {position: 16000, velocity: 55}\n"
    "    - {position: 8000, velocity: 65}\n"
    "    - {position: 0, velocity: 70}\n";

std::string error_of(const std::string& text, const std::string& file = "bad.yaml") {
  try {
    load_scenario_text(text, file);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioValidation, AMinimalScenarioIsAccepted) {
  const Scenario s = load_scenario_text(kMinimal, "ok.yaml");
  EXPECT_EQ(s.followers.size(), 3u);
  EXPECT_DOUBLE_EQ(s.simulation.duration_s, 10.0);
  EXPECT_DOUBLE_EQ(s.simulation.sampling_period_s, 0.001);
}

TEST(ScenarioValidation, AnUnknownKeyIsRejectedWithADidYouMeanHint) {
  EXPECT_EQ(error_of("simulation:\n  duraton: 10\n"),
            "bad.yaml:2:3: error: unknown key 'duraton' in simulation; did you mean 'duration'?");
}

TEST(ScenarioValidation, AnUnknownKeyWithoutCloseMatchListsTheKeys) {
  EXPECT_EQ(error_of(kMinimal + "weather: sunny\n"),
            "bad.yaml:9:1: error: unknown key 'weather' at the top level; expected one of: name, description, "
            "simulation, trains, line, leader_profile, gusts, topology, controller, amets, lmi, gains, detector, "
            "network, attacks, timeline, outputs, platoons, live");
}

TEST(ScenarioValidation, AMissingRequiredKeyNamesTheKeyAndTheMapping) {
  EXPECT_EQ(error_of("simulation:\n  seed: 3\ntrains: {}\n"),
            "bad.yaml:2:3: error: missing required key 'duration' in simulation; expected a number in (0, 1e+07] (s)");
}

TEST(ScenarioValidation, AWrongTypeIsRejected) {
  EXPECT_EQ(error_of("simulation:\n  duration: [1, 2]\n"),
            "bad.yaml:2:13: error: simulation.duration is a list; expected a number in (0, 1e+07] (s)");
  EXPECT_EQ(error_of("simulation:\n  duration: long\n"),
            "bad.yaml:2:13: error: simulation.duration = 'long' is not a number; expected a number in (0, 1e+07] (s)");
}

TEST(ScenarioValidation, AnOutOfRangeNumberIsRejected) {
  EXPECT_EQ(error_of("simulation:\n  duration: -5\n"),
            "bad.yaml:2:13: error: simulation.duration = -5 is out of range; expected a number in (0, 1e+07] (s)");
}

// An integer past 64 bits is out of the range, not "not an integer" (which it said); leading
// zeros are decimal (the rule `run --seed` now shares).
TEST(ScenarioValidation, AnIntegerIsDecimalAndOneTooLargeIsOutOfRange) {
  const std::string in_range = "expected an integer in [0, 9223372036854775807]";
  EXPECT_EQ(error_of("simulation:\n  duration: 10\n  seed: 9223372036854775808\n"),
            "bad.yaml:3:9: error: simulation.seed = 9223372036854775808 is out of range; " + in_range);
  EXPECT_EQ(error_of("simulation:\n  duration: 10\n  seed: 18446744073709551616\n"),
            "bad.yaml:3:9: error: simulation.seed = 18446744073709551616 is out of range; " + in_range);
  EXPECT_EQ(error_of("simulation:\n  duration: 10\n  seed: -99999999999999999999\n"),
            "bad.yaml:3:9: error: simulation.seed = -99999999999999999999 is out of range; " + in_range);
  EXPECT_EQ(error_of("simulation:\n  duration: 10\n  seed: 0x10\n"),
            "bad.yaml:3:9: error: simulation.seed = '0x10' is not an integer; " + in_range);
  const std::string seeded = "simulation:\n  duration: 10\n  seed: ";
  const std::string rest = kMinimal.substr(kMinimal.find("trains:"));
  EXPECT_EQ(load_scenario_text(seeded + "017\n" + rest, "ok.yaml").simulation.seed, 17u);
  EXPECT_EQ(load_scenario_text(seeded + "08\n" + rest, "ok.yaml").simulation.seed, 8u);
  EXPECT_EQ(load_scenario_text(seeded + "9223372036854775807\n" + rest, "ok.yaml").simulation.seed, 9223372036854775807u);
}

TEST(ScenarioValidation, ANonFiniteNumberIsRejected) {
  EXPECT_EQ(error_of("simulation:\n  duration: .nan\n"),
            "bad.yaml:2:13: error: simulation.duration = .nan is not a finite number; expected a number in (0, 1e+07] (s)");
  EXPECT_EQ(error_of("simulation:\n  duration: .inf\n"),
            "bad.yaml:2:13: error: simulation.duration = .inf is not a finite number; expected a number in (0, 1e+07] (s)");
}

// A number finite in the text but beyond double precision said "is not a finite number". It is
// still refused, saying which way it rounds; a subnormal stays a number.
TEST(ScenarioValidation, ANumberBeyondDoublePrecisionSaysItRoundsTo0OrToInfinity) {
  const std::string rho = "amets:\n  rho_max: ";
  const std::string in_range = "; expected a number in (0, 1]";
  const std::string small = " is too small in magnitude: it rounds to 0 in double precision" + in_range;
  EXPECT_EQ(error_of(kMinimal + rho + "1e-400\n"), "bad.yaml:10:12: error: amets.rho_max = 1e-400" + small);
  EXPECT_EQ(error_of(kMinimal + rho + "-2.4E-324\n"), "bad.yaml:10:12: error: amets.rho_max = -2.4E-324" + small);
  EXPECT_EQ(error_of(kMinimal + rho + "0.0000001e-320\n"), "bad.yaml:10:12: error: amets.rho_max = 0.0000001e-320" + small);
  EXPECT_EQ(error_of(kMinimal + rho + "1e-99999999999999999999\n"),
            "bad.yaml:10:12: error: amets.rho_max = 1e-99999999999999999999" + small);
  const std::string large = " is too large in magnitude: it rounds to infinity in double precision" + in_range;
  EXPECT_EQ(error_of(kMinimal + rho + "1e400\n"), "bad.yaml:10:12: error: amets.rho_max = 1e400" + large);
  EXPECT_EQ(error_of(kMinimal + rho + "-12345.6e+305\n"), "bad.yaml:10:12: error: amets.rho_max = -12345.6e+305" + large);
  EXPECT_EQ(error_of(kMinimal + rho + "0.01e311\n"), "bad.yaml:10:12: error: amets.rho_max = 0.01e311" + large);
  EXPECT_EQ(load_scenario_text(kMinimal + "amets:\n  rho_min: 1e-310\n", "ok.yaml").amets.rho_min, 1e-310);
  EXPECT_EQ(load_scenario_text(kMinimal + "controller:\n  max_sample_age: 0.000e-400\n", "ok.yaml").controller.max_sample_age_s.value_or(-1),
            0.0);
}

TEST(ScenarioValidation, ADuplicateKeyIsRejectedAtItsSecondOccurrence) {
  EXPECT_EQ(error_of("simulation:\n  duration: 10\n  seed: 1\n  duration: 20\n"),
            "bad.yaml:4:3: error: duplicate key 'duration' (first given at line 2, column 3); expected each key at "
            "most once in a mapping");
}

TEST(ScenarioValidation, ATopologyWithAnUnreachableFollowerIsRejected) {
  EXPECT_EQ(error_of(kMinimal + "topology:\n  adjacency:\n    - [1, 0, 0, 0]\n    - [1, 0, 0, 0]\n    - [0, 0, 0, 0]\n"),
            "bad.yaml:11:5: error: in this topology the leader cannot reach follower(s) 3; expected every follower to have "
            "a path from the leader (a 1 in column 0 or in the column of a reachable follower)");
}

TEST(ScenarioValidation, AnAttackOnATargetThatDoesNotExistIsRejected) {
  EXPECT_EQ(error_of(kMinimal + "attacks:\n  - {target: \"radio:7\", start: 1, end: 2}\n"),
            "bad.yaml:10:14: error: attacks[0].target 'radio:7' does not exist in this scenario; did you mean "
            "'radio:0'? expected one of: radio:0, radio:1, radio:2, radio:3, relay:0->1, relay:1->2, relay:2->1, "
            "relay:2->3, relay:3->2");
}

TEST(ScenarioValidation, ATimelineActionOnAMissingTargetIsRejected) {
  EXPECT_EQ(error_of(kMinimal + "timeline:\n  - {at: 1, action: link_fail, target: \"relay:1->3\"}\n"),
            "bad.yaml:10:40: error: timeline[0].target 'relay:1->3' does not exist in this scenario; did you mean "
            "'relay:1->2'? expected one of: radio:0, radio:1, radio:2, radio:3, relay:0->1, relay:1->2, relay:2->1, "
            "relay:2->3, relay:3->2");
}

TEST(ScenarioValidation, AnUnknownTimelineActionGetsAHint) {
  EXPECT_EQ(error_of(kMinimal + "timeline:\n  - {at: 1, action: leader_brakes, speed: 3, decel: 1}\n"),
            "bad.yaml:10:21: error: timeline[0].action = 'leader_brakes' is not known; did you mean 'leader_brake'?");
}

TEST(ScenarioValidation, ASetOfAParameterThatCannotChangeDuringARunNamesTheOnesThatCan) {
  EXPECT_EQ(error_of(kMinimal + "timeline:\n  - {at: 1, action: set, parameter: gains.K, value: 1}\n"),
            "bad.yaml:10:37: error: timeline[0].parameter = 'gains.K' is not known; expected one of: amets.rho_min, "
            "amets.rho_max, amets.gamma, amets.weights, amets.threshold, amets.attack_period");
}

TEST(ScenarioValidation, ASetThatLeavesRhoMinAboveRhoMaxIsRejectedAtItsValue) {
  EXPECT_EQ(error_of(kMinimal + "timeline:\n  - {at: 1, action: set, parameter: amets.rho_max, value: 0.01}\n"),
            "bad.yaml:10:59: error: after this set amets.rho_min (0.05) is above amets.rho_max (0.01); expected 0 < "
            "rho_min <= rho_max <= 1 at every instant");
}

TEST(ScenarioValidation, SetValuesAreTypedByParameter) {
  const Scenario s = load_scenario_text(
      kMinimal +
          "timeline:\n"
          "  - {at: 1, action: set, parameter: amets.weights, value: [0.5, 0.5]}\n"
          "  - {at: 2, action: set, parameter: amets.threshold, value: fixed}\n"
          "  - {at: 3, action: set, parameter: amets.attack_period, value: 0.02}\n",
      "ok.yaml");
  ASSERT_EQ(s.timeline.size(), 3u);
  EXPECT_EQ(s.timeline[0].values, (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(s.timeline[0].value_text, "0.5 0.5");
  EXPECT_EQ(s.timeline[1].word, "fixed");
  EXPECT_DOUBLE_EQ(s.timeline[2].value, 0.02);
  EXPECT_EQ(error_of(kMinimal + "timeline:\n  - {at: 1, action: set, parameter: amets.threshold, value: 0.2}\n"),
            "bad.yaml:10:61: error: timeline[0].value = '0.2' is not known; expected one of: adaptive, fixed");
}

TEST(ScenarioValidation, ASyntaxErrorHasAPosition) {
  const std::string e = error_of("simulation:\n  duration: [1, 2\n");
  EXPECT_EQ(e.rfind("bad.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find(": error: YAML syntax: "), std::string::npos) << e;
}

TEST(ScenarioValidation, BaseInheritanceOverridesKeysAndErrorsPointIntoTheRightFile) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(RAILCOSIM_BINARY_DIR) / "test-sim-base";
  fs::create_directories(dir);
  std::ofstream(dir / "parent.yaml") << kMinimal << "amets:\n  rho_max: 0.3\n  gamma: 0.1\n";
  const Scenario s = load_scenario_text("base: parent.yaml\namets:\n  rho_max: 0.4\n", (dir / "child.yaml").string());
  EXPECT_DOUBLE_EQ(s.amets.rho_max, 0.4);
  EXPECT_DOUBLE_EQ(s.amets.gamma, 0.1);
  EXPECT_EQ(s.followers.size(), 3u);
  std::ofstream(dir / "bad-parent.yaml") << kMinimal << "amets:\n  gama: 0.1\n";
  EXPECT_EQ(error_of("base: bad-parent.yaml\n", (dir / "child.yaml").string()),
            (dir / "bad-parent.yaml").string() + ":10:3: error: unknown key 'gama' in amets; did you mean 'gamma'?");
}

TEST(ScenarioValidation, AMissingBaseFileIsRejected) {
  EXPECT_EQ(error_of("base: nowhere.yaml\n", "dir/child.yaml"),
            "dir/child.yaml:1:7: error: base file 'nowhere.yaml' does not exist (looked for dir/nowhere.yaml); "
            "expected a path relative to this file's folder");
}

}  // namespace
}  // namespace railcosim::scenarios
