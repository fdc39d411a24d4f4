// Whole-run behaviour that crosses the scenario, fleet and network layers: the detector's
// default relay policy, timeline `set` actions, divergence detection over realistic GSM-R and
// the exactness of the detector statistics in summary.json.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/time.h"
#include "outputs/output_writer.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;

namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);

std::string scenario_path(const char* rel) { return (kSource / "scenarios" / rel).string(); }

nlohmann::ordered_json summary_of(const Scenario& s) {
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  return make_summary(sim);
}

std::uint64_t total_false_alarms(const nlohmann::ordered_json& summary) {
  std::uint64_t n = 0;
  for (const auto& t : summary["trains"]) n += t["detector"]["false_alarms"].get<std::uint64_t>();
  return n;
}

TEST(DetectorDefault, TheDefaultAttackOnTrain3HasNoFalseAlarmAndOneTimelyDetection) {
  const Scenario s = load_scenario(scenario_path("paper/attack-train3.yaml"));
  EXPECT_EQ(s.detector.relay, "always");
  const nlohmann::ordered_json j = summary_of(s);
  EXPECT_EQ(total_false_alarms(j), 0u) << j["trains"].dump();
  const auto& d3 = j["trains"][2]["detector"];
  EXPECT_EQ(d3["true_alarms"].get<int>(), 1);
  ASSERT_EQ(d3["detection_delays_s"].size(), 1u);
  const double delay = d3["detection_delays_s"][0].get<double>();
  EXPECT_GE(delay, 0.0);
  EXPECT_LE(delay, s.detector.period_s + s.simulation.sampling_period_s + 1e-12);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(j["trains"][i]["detector"]["true_alarms"].get<int>(), 0);
}

TEST(DetectorDefault, ThePapersRelayPolicyRaisesFalseAlarmsOnTheSameRun) {
  const Scenario s = load_scenario(scenario_path("what-if/paper-relay-policy.yaml"));
  EXPECT_EQ(s.detector.relay, "when_not_triggering");
  EXPECT_GT(total_false_alarms(summary_of(s)), 0u);
}

TEST(Divergence, ThePapersExampleOverRealisticGsmrIsMarkedDivergedAtHalfTheSpacing) {
  const Scenario s = load_scenario(scenario_path("what-if/realistic-gsmr.yaml"));
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  const nlohmann::ordered_json j = make_summary(sim);
  ASSERT_TRUE(j["diverged"].get<bool>());
  EXPECT_DOUBLE_EQ(j["divergence_limit_m"].get<double>(), 4000.0);
  const double at = j["diverged_at_s"].get<double>();
  EXPECT_GT(at, 0.0);
  EXPECT_LT(at, s.simulation.duration_s);
  EXPECT_GT(j["trains"][0]["packets_dropped"]["queue"].get<int>(), 1000);  // the overloaded radio
}

TEST(Divergence, TheCompensatedRealisticGsmrRunKeepsTracking) {
  const nlohmann::ordered_json j = summary_of(load_scenario(scenario_path("what-if/realistic-gsmr-compensated.yaml")));
  EXPECT_FALSE(j["diverged"].get<bool>());
  EXPECT_TRUE(j["diverged_at_s"].is_null());
  for (const auto& t : j["trains"]) {
    EXPECT_LT(t["peak_abs_position_error_m"].get<double>(), 100.0) << t.dump();
    EXPECT_EQ(t["packets_dropped"]["queue"].get<int>(), 0) << t.dump();
  }
}

TEST(Divergence, AScenarioDivergenceLimitReplacesTheDefault) {
  Scenario s = load_scenario(scenario_path("paper/no-attack.yaml"));
  s.simulation.duration_s = 5.0;
  s.simulation.divergence_limit_m = 1.0;  // the example's velocity errors of 5-10 m/s exceed 1 m within 5 s
  const nlohmann::ordered_json j = summary_of(s);
  EXPECT_TRUE(j["diverged"].get<bool>());
  EXPECT_DOUBLE_EQ(j["divergence_limit_m"].get<double>(), 1.0);
}

TEST(DetectorStatistics, SummaryNumbersComeExactlyFromTheDetectorRecordsAndTheGroundTruth) {
  const Scenario s = load_scenario(scenario_path("paper/attack-train3.yaml"));
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  const trains::FollowerSummary& f3 = sim.summary().followers.at(2);
  ASSERT_EQ(f3.cut_off_intervals.size(), 1u);  // radio:3 denied on [30, 34)
  EXPECT_EQ(f3.cut_off_intervals[0].start, core::whole_seconds(30));
  EXPECT_EQ(f3.cut_off_intervals[0].end, core::whole_seconds(34));
  EXPECT_FALSE(f3.cut_off_intervals[0].open);
  ASSERT_EQ(f3.beta_log.size(), 2u);
  EXPECT_TRUE(f3.beta_log[0].beta);
  EXPECT_TRUE(f3.beta_log[0].truly_cut_off);
  EXPECT_FALSE(f3.beta_log[1].beta);
  const nlohmann::ordered_json d = make_summary(sim)["trains"][2]["detector"];
  EXPECT_EQ(d["true_alarms"].get<std::uint64_t>(), 1u);
  EXPECT_EQ(d["false_alarms"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(d["missed_detections"].get<std::uint64_t>(), 0u);
  // Integer-time differences, converted once: no accumulated rounding.
  const double delay = (f3.beta_log[0].time - core::whole_seconds(30)).seconds();
  EXPECT_EQ(d["detection_delays_s"], nlohmann::ordered_json::array({delay}));
  EXPECT_EQ(delay, 0.002);
  EXPECT_EQ(d["flagged_time_s"].get<double>(), (f3.beta_log[1].time - f3.beta_log[0].time).seconds());
  EXPECT_EQ(d["flagged_time_s"].get<double>(), 3.999);
}

TEST(DetectorStatistics, EveryCutOffIntervalGetsOneDelayOrOneMissAlsoAmongFalseAlarms) {
  // Under the paper's relay policy train 3 is flagged and cleared many times while connected; every
  // ground-truth interval still gets exactly one delay, measured from its own start.
  const Scenario s = load_scenario(scenario_path("what-if/paper-relay-policy.yaml"));
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  for (const trains::FollowerSummary& f : sim.summary().followers) {
    EXPECT_EQ(f.detection_delays.size() + f.missed_detections, f.cut_off_intervals.size()) << f.train;
    std::uint64_t sets = 0;
    for (const net::BetaChange& b : f.beta_log) sets += b.beta ? 1 : 0;
    EXPECT_EQ(sets, f.true_alarms + f.false_alarms) << f.train;
    for (double delay : f.detection_delays) {
      EXPECT_GE(delay, 0.0);
      EXPECT_LE(delay, s.detector.period_s + s.detector.guard_s + s.simulation.sampling_period_s);
    }
  }
}

}  // namespace
}  // namespace railcosim::outputs
