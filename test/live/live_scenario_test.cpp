// What the live options change in a scenario (live/live_scenario.h): applied like --set before
// validation, so checked like the file, named in messages, and in the resolved scenario.yaml.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "live/live_scenario.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"
#include "temp_dir.h"

namespace railcosim::live {
namespace {
namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const std::string kPaper = (kSource / "scenarios/paper/no-attack.yaml").string();
const std::string kAttack = (kSource / "scenarios/paper/attack-train3.yaml").string();
const std::string kPlatoons = (kSource / "scenarios/what-if/line-200km-rbc-attack.yaml").string();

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

TEST(LiveScenario, SeveralPlatoonsOrALineAreRefusedAtTheirKeyLikeAScenarioError) {
  // `platoons:` is at line 37, column 1 of the what-if scenario.
  const std::string expected =
      ":37:1: error: railcosim live runs one platoon on a fixed RBC map; this scenario has 20 platoons; expected a "
      "scenario without platoons (railcosim run runs this one)";
  EXPECT_EQ(error_of(kPlatoons, std::nullopt), kPlatoons + expected);
  // Inherited from a base file: that file's position; given by --set: the assignment.
  const testing::TempDir d("railcosim-live-scenario-");
  const std::string child = (d / "child.yaml").string();
  std::ofstream(child) << "base: " << kPlatoons << "\nname: child\n";
  EXPECT_EQ(error_of(child, 300.0), kPlatoons + expected);
  EXPECT_EQ(error_of(kPaper, std::nullopt, {"network.model=gsmr", "network.line={length: 200000, cell_spacing: 4000}"}),
            "--set 'network.line={length: 200000, cell_spacing: 4000}': error: railcosim live runs one platoon on a "
            "fixed RBC map; network.line hands the trains over between RBCs by position; expected a scenario without "
            "network.line (railcosim run runs this one)");
  const std::string line = (d / "line.yaml").string();
  std::ofstream(line) << "base: " << kPaper << "\nnetwork:\n  model: gsmr\n  line: {length: 200000, cell_spacing: 4000}\n";
  EXPECT_EQ(error_of(line, std::nullopt).rfind(line + ":4:3: error: railcosim live runs one platoon", 0), 0u)
      << error_of(line, std::nullopt);
}

}  // namespace
}  // namespace railcosim::live
