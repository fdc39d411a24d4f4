// The scenario's `live` section (docs/live.md "Floods"): read strictly, with the file:line:col of
// what is wrong, and ignored by a DES run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::scenarios {
namespace {
namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);

struct ScenarioFile {
  fs::path path = fs::temp_directory_path() / ("railcosim-live-section-" + std::to_string(::getpid()) + "-" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml");
  explicit ScenarioFile(const std::string& live) {
    std::ofstream(path) << "base: " << (kSource / "scenarios/paper/no-attack.yaml").string() << "\n" << live;
  }
  ~ScenarioFile() { fs::remove(path); }
};

std::string error_of(const std::string& live) {
  const ScenarioFile f(live);
  try {
    load_scenario(f.path.string());
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

TEST(LiveSection, FloodsAreReadWithTheirDefaults) {
  const ScenarioFile f(
      "live:\n  max_wait: 0.2\n  floods:\n    - {target: train:2, rate: 50000, start: 1, duration: 5}\n"
      "    - {target: rbc:0, kind: replay, rate: 10, start: 0, duration: 1, max_datagrams: 7, seed: 3}\n");
  const Scenario s = load_scenario(f.path.string());
  ASSERT_EQ(s.live.floods.size(), 2u);
  EXPECT_EQ(s.live.floods[0].target, "train:2");
  EXPECT_EQ(s.live.floods[0].kind, "junk");
  EXPECT_EQ(s.live.floods[0].rate, 50000.0);
  EXPECT_EQ(s.live.floods[1].kind, "replay");
  EXPECT_EQ(s.live.floods[1].max_datagrams, 7u);
  EXPECT_EQ(s.live.floods[1].seed, 3u);
  EXPECT_EQ(s.live.max_wait_s, 0.2);
  EXPECT_EQ(s.live.late_tolerance_s, 1e-3);
}

TEST(LiveSection, ABadFloodIsNamedAtItsLineAndColumn) {
  std::string m = error_of("live:\n  floods:\n    - {target: train:4, rate: 10, start: 0, duration: 1}\n");
  EXPECT_NE(m.find(":4:"), std::string::npos) << m;
  EXPECT_NE(m.find("live.floods[0].target 'train:4' is not an endpoint of this scenario"), std::string::npos) << m;
  EXPECT_NE(m.find("train:1..train:3 or rbc:0..rbc:0"), std::string::npos) << m;
  m = error_of("live:\n  floods:\n    - {target: train:1, rate: 2000000, start: 0, duration: 1}\n");
  EXPECT_NE(m.find("live.floods[0].rate"), std::string::npos) << m;
  m = error_of("live:\n  floods:\n    - {target: train:1, kind: storm, rate: 1, start: 0, duration: 1}\n");
  EXPECT_NE(m.find("live.floods[0].kind"), std::string::npos) << m;
  m = error_of("live:\n  flood: []\n");
  EXPECT_NE(m.find("flood"), std::string::npos) << m;
  EXPECT_NE(m.find(":3:"), std::string::npos) << m;
  m = error_of("live:\n  floods:\n    - {target: train:1, rate: 1, start: 0, duration: 4000}\n");
  EXPECT_NE(m.find("live.floods[0].duration"), std::string::npos) << m;
}

TEST(LiveSection, AFloodThatStartsAfterTheEndOfTheRunIsRefusedAtItsStartKey) {
  // The paper scenario runs 100 s; as for attacks, start == duration is the last start allowed.
  const ScenarioFile f("live:\n  floods:\n    - {target: train:2, rate: 10, start: 100, duration: 1}\n"
                       "    - {target: train:2, rate: 10,\n       start: 150, duration: 1}\n");
  std::string m;
  try {
    load_scenario(f.path.string());
  } catch (const ValidationError& e) {
    m = e.what();
  }
  EXPECT_EQ(m, f.path.string() + ":6:8: error: live.floods[1] starts after the end of the run; expected start <= "
                                 "simulation.duration");
  // A shorter run given by --set: the flood's position still, as for an attack.
  m = "";
  try {
    load_scenario(f.path.string(), {"live.floods[1].start=50", "simulation.duration=60"});
  } catch (const ValidationError& e) {
    m = e.what();
  }
  EXPECT_EQ(m, f.path.string() + ":4:35: error: live.floods[0] starts after the end of the run; expected start <= "
                                 "simulation.duration");
  EXPECT_NO_THROW(load_scenario(f.path.string(), {"live.floods[1].start=100"}));
}

}  // namespace
}  // namespace railcosim::scenarios
