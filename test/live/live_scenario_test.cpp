// What the live options change in a scenario (live/live_scenario.h): applied like --set before
// validation, so checked like the file, named in messages, and in the resolved scenario.yaml.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "live/live_scenario.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::live {
namespace {
namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const std::string kPaper = (kSource / "scenarios/paper/no-attack.yaml").string();
const std::string kAttack = (kSource / "scenarios/paper/attack-train3.yaml").string();

std::string error_of(const std::string& file, std::optional<double> duration, std::vector<std::string> overrides = {}) {
  try {
    load_live_scenario(file, overrides, duration, std::nullopt);
  } catch (const scenarios::ValidationError& e) {
    return e.what();
  }
  return "";
}

TEST(LiveScenario, DurationIsRefusedWhereSetSimulationDurationIsWithTheSameMessage) {
  // The attack at 30-34 s does not fit a 2 s run: `run --set simulation.duration=2` says so.
  std::string set_message;
  try {
    scenarios::load_scenario(kAttack, {"simulation.duration=2"});
  } catch (const scenarios::ValidationError& e) {
    set_message = e.what();
  }
  EXPECT_EQ(set_message, kAttack + ":14:5: error: attacks[0] starts after the end of the run; expected start <= "
                                   "simulation.duration");
  EXPECT_EQ(error_of(kAttack, 2.0), set_message);
  // Shorter than the sampling period, or than a nanosecond: the file's check, not the simulator's.
  for (double d : {0.0005, 1e-10}) {
    EXPECT_NE(error_of(kPaper, d).find("error: simulation.sampling_period is longer than the run"), std::string::npos)
        << d << ": " << error_of(kPaper, d);
  }
}

TEST(LiveScenario, AMessageAboutTheDurationItselfNamesTheOption) {
  EXPECT_EQ(error_of(kPaper, 1e12),
            "--duration 1e+12: error: simulation.duration = 1e+12 is out of range; expected a number in (0, 1e+07] (s)");
}

TEST(LiveScenario, TheDurationIsInTheResolvedScenarioAndWinsOverSet) {
  const LiveScenario s = load_live_scenario(kPaper, {"simulation.duration=7"}, 2.5, std::nullopt);
  EXPECT_EQ(s.scenario.simulation.duration_s, 2.5);
  EXPECT_TRUE(s.notes.empty());
  // scenario.yaml (the resolved tree) reads back as the same run.
  const scenarios::Scenario back = scenarios::load_scenario_text(s.scenario.resolved_yaml, "scenario.yaml");
  EXPECT_EQ(back.simulation.duration_s, 2.5);
  EXPECT_EQ(back.resolved_yaml, s.scenario.resolved_yaml);
  // Without --duration, the file's.
  EXPECT_EQ(load_live_scenario(kPaper, {}, std::nullopt, std::nullopt).scenario.simulation.duration_s,
            scenarios::load_scenario(kPaper).simulation.duration_s);
}

TEST(LiveScenario, AnExternalControllerSetsTheSampledHoldBeforeValidationWithANote) {
  ASSERT_EQ(scenarios::load_scenario(kPaper).controller.hold, "continuous");
  const LiveScenario s = load_live_scenario(kPaper, {}, std::nullopt, 2u);
  EXPECT_EQ(s.scenario.controller.hold, "sampled");
  EXPECT_EQ(scenarios::load_scenario_text(s.scenario.resolved_yaml, "scenario.yaml").controller.hold, "sampled");
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_NE(s.notes[0].find("controller.hold set to sampled"), std::string::npos) << s.notes[0];
  // Already sampled: nothing to say.
  EXPECT_TRUE(load_live_scenario(kPaper, {"controller.hold=sampled"}, std::nullopt, 2u).notes.empty());
  // The hold wins over the file's and --set's continuous.
  EXPECT_EQ(load_live_scenario(kPaper, {"controller.hold=continuous"}, 1.0, 2u).scenario.controller.hold, "sampled");
}

}  // namespace
}  // namespace railcosim::live
