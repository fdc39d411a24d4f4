// The timeline, the train mode and the leader's numbers with several platoons (issue 12, point
// 1): a timeline gust hit nothing (it went into the first platoon's mirror, which no fleet
// reads), `platoons[i].trains.mode` was dropped, a `set` was checked against the first
// platoon's AMETS only, leader_brake was logged for train 0 only, and summary.json's `leader`
// counted train 0's copies beside every leader's broadcasts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "outputs/output_writer.h"
#include "outputs/run.h"
#include "outputs/run_record.h"
#include "scenarios/platoons.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"
#include "scenarios/validation_error.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;

// Platoon a: leader 0, follower 1. Platoon b: leader 2, followers 3 and 4 (star).
const char* kTwo = R"(name: two
simulation: {duration: 6, sampling_period: 0.1}
amets: {attack_period: 0.25}
detector: {period: 0.5}
outputs: {record_period: 0.5}
network: {model: ideal}
platoons:
  - name: a
    trains: {spacing: 2000, leader: {position: 30000, velocity: 80}, followers: [{position: 28000, velocity: 80.5}]}
  - name: b
    topology: star
    amets: {rho_min: 0.01, rho_max: 0.02}
    trains: {spacing: 2000, leader: {position: 10000, velocity: 80}, followers: [{position: 8000, velocity: 80.5}, {position: 6000, velocity: 79.5}]}
)";

Scenario two(const std::vector<std::string>& overrides = {}) { return load_scenario_text(kTwo, "two.yaml", overrides); }

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    two(overrides);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

// The run's CSV text as `write` (write_timeseries_csv, write_events_csv) gives it.
std::string csv_of(const Scenario& s, void (*write)(const Simulation&, std::ostream&)) {
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  std::ostringstream out;
  write(sim, out);
  return out.str();
}

// timeseries.csv's lines by train id (column 2).
std::map<std::string, std::vector<std::string>> series_by_train(const Scenario& s) {
  std::istringstream in(csv_of(s, write_timeseries_csv));
  std::map<std::string, std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const auto a = line.find(',');
    rows[line.substr(a + 1, line.find(',', a + 1) - a - 1)].push_back(line);
  }
  return rows;
}

TEST(PlatoonTimeline, AGustHitsTheFollowerOfItsGlobalTrainIdInItsOwnPlatoon) {
  const Scenario s = two({"timeline=[{at: 2, action: gust, train: 4, amplitude: 30000, duration: 1}]"});
  ASSERT_EQ(s.platoons[1].gusts.size(), 1u);
  EXPECT_EQ(s.platoons[1].gusts[0].train, 2u);  // b's second follower
  EXPECT_TRUE(s.platoons[0].gusts.empty());
  EXPECT_EQ(s.timeline[0].train, 4u);  // events.csv's id
  const auto with = series_by_train(s);
  const auto without = series_by_train(two());
  for (const char* untouched : {"0", "1", "2", "3"}) EXPECT_EQ(with.at(untouched), without.at(untouched)) << untouched;
  // Train 4's velocity after the gust (t = 3 s: row 6) is lower by more than rounding.
  const auto velocity = [](const std::string& row) {
    std::istringstream r(row);
    std::string c;
    for (int i = 0; i < 4; ++i) std::getline(r, c, ',');
    return std::stod(c);
  };
  EXPECT_LT(velocity(with.at("4")[6]), velocity(without.at("4")[6]) - 1e-3);
}

TEST(PlatoonTimeline, AGustOnALeaderOrPastTheLastTrainIsRefused) {
  EXPECT_NE(error_of({"timeline=[{at: 2, action: gust, train: 2, amplitude: 3e4, duration: 1}]"})
                .find("timeline[0].train = 2 is the leader of platoon 'b'; expected a follower's train id"),
            std::string::npos);
  EXPECT_NE(error_of({"timeline=[{at: 2, action: gust, train: 5, amplitude: 3e4, duration: 1}]"})
                .find("timeline[0].train = 5 is out of range"),
            std::string::npos);
}

TEST(PlatoonsLanguageNames, AnEmptyPlatoonNameIsRefused) {
  EXPECT_NE(error_of({"platoons[1].name="}).find("platoons[1].name is empty"), std::string::npos);
  EXPECT_NE(error_of({"platoons[1].name=''"}).find("platoons[1].name is empty"), std::string::npos);
}

TEST(PlatoonTimeline, ASetIsCheckedAgainstEveryPlatoonsAmets) {
  // a keeps the top-level defaults (rho_max 0.3); b's rho_max is 0.02.
  EXPECT_EQ(error_of({"timeline=[{at: 1, action: set, parameter: amets.rho_min, value: 0.015}]"}), "");
  EXPECT_NE(error_of({"timeline=[{at: 1, action: set, parameter: amets.rho_min, value: 0.05}]"})
                .find("after this set platoon 'b' has amets.rho_min (0.05) above amets.rho_max (0.02)"),
            std::string::npos);
}

// A platoon's own leader_profile is checked with the timeline against its own node (validate
// crashed: the check read the top level's leader_profile, which platoons forbid).
TEST(PlatoonTimeline, APlatoonsLeaderProfileIsCheckedWhereItIsWritten) {
  const std::string profile =
      "platoons[0].leader_profile={phases: [{phase: cruise, duration: 3}, {phase: traction, duration: 2, accel: 0.1}]}";
  EXPECT_EQ(error_of({profile, "timeline=[{at: 4, action: leader_brake, speed: 70, decel: 1}]"}), "");
  EXPECT_NE(error_of({profile, "timeline=[{at: 4, action: leader_brake, speed: 80.2, decel: 1}]"})
                .find("at t = 4 s the leader runs at 80.1 m/s"),
            std::string::npos);
  EXPECT_NE(error_of({"platoons[1].leader_profile={phases: [{phase: traction, duration: 100, accel: 1}]}"})
                .find("platoons[1].leader_profile.phases[0] takes the leader's speed to 180 m/s"),
            std::string::npos);
}

TEST(PlatoonTimeline, LeaderBrakeIsLoggedForEveryLeader) {
  const Scenario s = two({"timeline=[{at: 2, action: leader_brake, speed: 70, decel: 1}]"});
  std::vector<std::string> brakes;
  std::istringstream in(csv_of(s, write_events_csv));
  for (std::string line; std::getline(in, line);) {
    if (line.find(",leader_brake,") != std::string::npos) brakes.push_back(line);
  }
  EXPECT_EQ(brakes, (std::vector<std::string>{"2,0,leader_brake,70,decel=1", "2,2,leader_brake,70,decel=1"}));
}

TEST(PlatoonTimeline, EachPlatoonHasItsOwnTrainMode) {
  const Scenario s = two({"platoons[1].trains.mode=realistic"});
  EXPECT_EQ(platoon_scenario(s, 0).train_mode, "ideal");
  EXPECT_EQ(platoon_scenario(s, 1).train_mode, "realistic");
  const auto realistic = series_by_train(s);
  const auto ideal = series_by_train(two());
  for (const char* a : {"0", "1"}) EXPECT_EQ(realistic.at(a), ideal.at(a)) << a;
  for (const char* b : {"3", "4"}) EXPECT_NE(realistic.at(b), ideal.at(b)) << b;
}

TEST(PlatoonRecord, TheLeaderNumbersCountEveryPlatoonsLeader) {
  const Scenario s = two();
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  const RunRecord r = make_run_record(sim, std::nullopt, {});
  const net::Counts a = sim.packet_log().train(0), b = sim.packet_log().train(2);
  ASSERT_GT(b.copies, 0u);
  EXPECT_EQ(r.leader.packets_copies, a.copies + b.copies);
  EXPECT_EQ(r.leader.packets_delivered, a.delivered + b.delivered);
  // Every copy of the run is a leader's or a follower's.
  std::uint64_t copies = r.leader.packets_copies;
  for (const TrainNumbers& t : r.trains) copies += t.packets_copies;
  EXPECT_EQ(copies, sim.packet_log().total().copies);
}

// summary.json's `gains` is the first platoon's; `platoons[]` gives every platoon's (it showed
// the first platoon's gains only, `synthesized: false` while another platoon synthesized its own).
TEST(PlatoonRecord, EachPlatoonsGainsAreRecordedAndReadBack) {
  const Scenario s = two({"platoons[1].gains={K: [0.05, 0.5], L: [0.4, 0.4]}"});
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  const RunRecord r = make_run_record(sim, std::nullopt, {});
  ASSERT_EQ(r.platoons.size(), 2u);
  EXPECT_EQ(r.platoons[0].name, "a");
  EXPECT_EQ(r.platoons[1].name, "b");
  EXPECT_EQ(r.platoons[1].leader, 2u);
  EXPECT_EQ(r.platoons[1].followers, 2u);
  EXPECT_EQ(r.platoons[1].K, (std::vector<double>{0.05, 0.5}));
  EXPECT_EQ(r.platoons[1].L, (std::vector<double>{0.4, 0.4}));
  EXPECT_EQ(r.platoons[0].K, r.gains.K);
  const RunRecord back = run_record_from_json(nlohmann::json::parse(to_json(r).dump()));
  ASSERT_EQ(back.platoons.size(), 2u);
  EXPECT_EQ(back.platoons[1].K, r.platoons[1].K);
  EXPECT_EQ(back.platoons[1].leader, 2u);
  EXPECT_FALSE(back.platoons[1].synthesized);
  // A run without platoons has no such key (its summary.json keeps its bytes).
  const Scenario one = load_scenario(std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/no-attack.yaml",
                                     {"simulation.duration=0.1"});
  Simulation plain(one, one.simulation.seed);
  plain.run(RunOptions{});
  EXPECT_FALSE(to_json(make_run_record(plain, std::nullopt, {})).contains("platoons"));
}

// The report's gains table: consecutive platoons with the same gains in one row.
std::string report_md(const Scenario& s, const std::string& name) {
  RunOptions o;
  o.out_dir = (std::filesystem::path(RAILCOSIM_BINARY_DIR) / "test-platoon-report" / name).string();
  o.force = true;
  run_scenario(s, o);
  std::ifstream in(std::filesystem::path(o.out_dir) / "report.md");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(PlatoonReport, TheGainsTableHasARowPerRunOfPlatoonsWithTheSameGains) {
  const std::string same = report_md(two(), "same");
  EXPECT_NE(same.find("| a … b (2) | 0–4 | [2, 2]ᵀ | [0.25, 1] | given |"), std::string::npos) << same;
  const std::string other = report_md(two({"platoons[1].gains={K: [0.05, 0.5], L: [0.4, 0.4]}"}), "other");
  EXPECT_NE(other.find("| a | 0–1 | [2, 2]ᵀ | [0.25, 1] | given |"), std::string::npos) << other;
  EXPECT_NE(other.find("| b | 2–4 | [0.4, 0.4]ᵀ | [0.05, 0.5] | given |"), std::string::npos) << other;
  EXPECT_NE(other.find("The check below is the first platoon's (a)."), std::string::npos);
}

}  // namespace
}  // namespace railcosim::outputs
