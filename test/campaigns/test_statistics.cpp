// Campaign statistics: describe() against numbers worked out by hand (numpy's defaults), and
// compute_statistics / to_json on a small synthetic campaign whose means are easy to check.
#include "campaigns/statistics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace railcosim::campaigns {
namespace {

TEST(Describe, MatchesHandComputedNumbersForOneToFour) {
  const MetricStats s = describe({4, 1, 3, 2});  // order does not matter
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, 1.2909944487, 1e-9);  // sqrt(5 / 3)
  // Type 7: h = 3 p; q05 = 1 + 0.15, q95 = 3 + 0.85.
  EXPECT_NEAR(s.q05, 1.15, 1e-12);
  EXPECT_NEAR(s.q50, 2.5, 1e-12);
  EXPECT_NEAR(s.q95, 3.85, 1e-12);
  ASSERT_TRUE(s.ci95_low && s.ci95_high);
  const double half = 3.182446305 * 1.2909944487 / 2.0;  // t(0.975, 3) sd / sqrt(4)
  EXPECT_NEAR(*s.ci95_low, 2.5 - half, 1e-6);
  EXPECT_NEAR(*s.ci95_high, 2.5 + half, 1e-6);
}

TEST(Describe, QuantilesInterpolateLikeNumpy) {
  // numpy.quantile([10, 20, 30, 40, 50], [0.05, 0.5, 0.95]) = [12, 30, 48]
  const MetricStats s = describe({50, 10, 40, 20, 30});
  EXPECT_NEAR(s.q05, 12.0, 1e-12);
  EXPECT_NEAR(s.q50, 30.0, 1e-12);
  EXPECT_NEAR(s.q95, 48.0, 1e-12);
  // t(0.975, 4) = 2.776445
  EXPECT_NEAR(*s.ci95_high - s.mean, 2.776445105 * s.sd / std::sqrt(5.0), 1e-6);
}

TEST(Describe, OneValueHasNoConfidenceIntervalAndNoSd) {
  const MetricStats s = describe({7.5});
  EXPECT_EQ(s.n, 1u);
  EXPECT_DOUBLE_EQ(s.mean, 7.5);
  EXPECT_DOUBLE_EQ(s.q05, 7.5);
  EXPECT_DOUBLE_EQ(s.q95, 7.5);
  EXPECT_TRUE(std::isnan(s.sd));
  EXPECT_FALSE(s.ci95_low);
  EXPECT_FALSE(s.ci95_high);
}

TEST(Describe, NoValuesIsAllNaN) {
  const MetricStats s = describe({});
  EXPECT_EQ(s.n, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.q50));
  EXPECT_FALSE(s.ci95_low);
}

TEST(Describe, EqualValuesHaveAZeroWidthInterval) {
  const MetricStats s = describe({3, 3, 3});
  EXPECT_DOUBLE_EQ(s.sd, 0.0);
  EXPECT_DOUBLE_EQ(*s.ci95_low, 3.0);
  EXPECT_DOUBLE_EQ(*s.ci95_high, 3.0);
}

TrainRow train(std::uint64_t run_id, std::uint32_t id, double peak, double spacing, double suppressed,
               std::uint64_t dropped_attack, std::vector<double> delays = {}) {
  TrainRow t;
  t.run_id = run_id;
  t.numbers.id = id;
  t.numbers.peak_abs_position_error_m = peak;
  t.numbers.final_abs_position_error_m = peak / 10;
  t.numbers.min_spacing_m = spacing;
  t.numbers.suppressed_ratio = suppressed;
  t.numbers.packets_sent = 100;
  t.numbers.packets_dropped.attack = dropped_attack;
  t.numbers.detector.detection_delays_s = std::move(delays);
  return t;
}

RunRow run(std::uint64_t run_id, std::uint32_t point, std::uint32_t sample, std::string end, std::string gamma,
           RunStatus status, std::optional<OutcomeClass> outcome, double deviation, double wall) {
  RunRow r;
  r.run_id = run_id;
  r.point = point;
  r.sample = sample;
  r.seed = 1;
  // Statistics read the values' texts only.
  r.values = {{SweptValue::Kind::text, std::move(end)}, {SweptValue::Kind::text, std::move(gamma)}};
  r.status = status;
  r.outcome = outcome;
  if (status == RunStatus::failed) r.error = "validation: attacks[0].end < start";
  r.position_deviation_m = deviation;
  r.wall_time_s = wall;
  return r;
}

// Two points (attacks[0].end = 32, 38), three Monte-Carlo samples each with a drawn amets.gamma.
// Point 0: runs 1, 2 complete, run 3 fails. Point 1: runs 4, 6 complete, run 5 diverges.
CampaignData synthetic(double wall = 1.0) {
  CampaignData d;
  d.name = "duration";
  d.description = "attack end against gamma";
  d.campaign_file = "campaigns/duration.yaml";
  d.sha256 = "ab12";
  d.columns = {"attacks[0].end", "amets.gamma"};
  d.planned_runs = 6;
  using enum RunStatus;
  using enum OutcomeClass;
  const double nan = std::nan("");
  d.runs = {run(1, 0, 0, "32", "0.11", completed, negligible, 0.5, wall),
            run(2, 0, 1, "32", "0.09", completed, benign, 1.5, wall * 2),
            run(3, 0, 2, "32", "0.1", failed, std::nullopt, nan, wall * 3),
            run(4, 1, 0, "38", "0.12", completed, severe, 4.0, wall),
            run(5, 1, 1, "38", "0.08", diverged, severe, nan, wall),
            run(6, 1, 2, "38", "0.1", completed, benign, 2.0, wall)};
  // Two followers per run that ran; run 3 (failed) has none.
  d.trains = {train(1, 1, 1.0, 50, 0.2, 3, {0.5}), train(1, 2, 2.0, 40, 0.4, 1, {1.5}),
              train(2, 1, 3.0, 30, 0.6, 0),        train(2, 2, 1.0, 35, 0.8, 0),
              train(4, 1, 5.0, 20, 0.1, 10),       train(4, 2, 6.0, 25, 0.1, 0),
              train(5, 1, 9.0, -1, 0.3, 7),        train(5, 2, 8.0, nan, 0.5, 0),
              train(6, 1, 4.0, 22, 0.2, 0),        train(6, 2, 7.0, 24, 0.2, 2)};
  // Link view (sender unset) plus sender-view rows, which must not be counted twice.
  d.packets = {{1, 1u, "state", "attack", "", 4}, {1, std::nullopt, "", "attack", "radio_up:1", 3},
               {1, std::nullopt, "", "attack", "radio_up:2", 1}, {2, std::nullopt, "", "loss", "radio_up:1", 2},
               {4, std::nullopt, "", "attack", "radio_up:1", 10}, {6, std::nullopt, "", "attack", "radio_up:2", 2},
               {3, std::nullopt, "", "attack", "radio_up:9", 99}};  // a failed run's row: ignored
  return d;
}

TEST(ComputeStatistics, CountsRunsAndOutcomesPerPoint) {
  const CampaignStats s = compute_statistics(synthetic());
  ASSERT_EQ(s.points.size(), 2u);
  const PointStats& p0 = s.points[0];
  const PointStats& p1 = s.points[1];
  EXPECT_EQ(p0.point, 0u);
  EXPECT_EQ(p0.runs, 3u);
  EXPECT_EQ(p0.completed, 2u);
  EXPECT_EQ(p0.diverged, 0u);
  EXPECT_EQ(p0.failed, 1u);
  EXPECT_EQ(p1.runs, 3u);
  EXPECT_EQ(p1.completed, 2u);
  EXPECT_EQ(p1.diverged, 1u);
  EXPECT_EQ(p1.failed, 0u);
  const std::map<std::string, std::uint64_t> o0{{"non_effective", 0}, {"negligible", 1}, {"benign", 1}, {"severe", 0}};
  const std::map<std::string, std::uint64_t> o1{{"non_effective", 0}, {"negligible", 0}, {"benign", 1}, {"severe", 2}};
  EXPECT_EQ(p0.outcomes, o0);  // every class present, 0 when none
  EXPECT_EQ(p1.outcomes, o1);
}

TEST(ComputeStatistics, SampledColumnIsNotAPointColumn) {
  const CampaignStats s = compute_statistics(synthetic());
  EXPECT_EQ(s.point_columns, std::vector<std::string>{"attacks[0].end"});
  EXPECT_EQ(s.points[0].values, std::vector<std::string>{"32"});
  EXPECT_EQ(s.points[1].values, std::vector<std::string>{"38"});
}

TEST(ComputeStatistics, MetricsPoolTheRunsThatRanAndSkipFailedOnes) {
  const CampaignStats s = compute_statistics(synthetic());
  const auto& m0 = s.points[0].metrics;
  const auto& m1 = s.points[1].metrics;
  // Point 0: runs 1 and 2 only (run 3 failed). Max peaks 2 and 3; min spacings 40 and 30.
  EXPECT_EQ(m0.at("max_peak_abs_position_error_m").n, 2u);
  EXPECT_DOUBLE_EQ(m0.at("max_peak_abs_position_error_m").mean, 2.5);
  EXPECT_DOUBLE_EQ(m0.at("max_final_abs_position_error_m").mean, 0.25);
  EXPECT_DOUBLE_EQ(m0.at("min_spacing_m").mean, 35.0);
  EXPECT_DOUBLE_EQ(m0.at("mean_suppressed_ratio").mean, (0.3 + 0.7) / 2);
  EXPECT_DOUBLE_EQ(m0.at("packets_sent").mean, 200.0);
  EXPECT_DOUBLE_EQ(m0.at("packets_dropped_attack").mean, 2.0);  // (4 + 0) / 2
  EXPECT_DOUBLE_EQ(m0.at("position_deviation_m").mean, 1.0);
  // Detections only in run 1: one run, mean of its delays.
  EXPECT_EQ(m0.at("mean_detection_delay_s").n, 1u);
  EXPECT_DOUBLE_EQ(m0.at("mean_detection_delay_s").mean, 1.0);
  // Point 1: three runs; run 5's NaN spacing is skipped, its -1 is not (min is -1); no deviation in run 5.
  EXPECT_EQ(m1.at("max_peak_abs_position_error_m").n, 3u);
  EXPECT_DOUBLE_EQ(m1.at("max_peak_abs_position_error_m").mean, (6.0 + 9.0 + 7.0) / 3);
  EXPECT_DOUBLE_EQ(m1.at("min_spacing_m").mean, (20.0 - 1.0 + 22.0) / 3);
  EXPECT_EQ(m1.at("position_deviation_m").n, 2u);
  EXPECT_DOUBLE_EQ(m1.at("position_deviation_m").mean, 3.0);
  EXPECT_EQ(m1.count("mean_detection_delay_s"), 0u);
}

TEST(ComputeStatistics, DropsPerRunFromTheLinkViewOnly) {
  const CampaignStats s = compute_statistics(synthetic());
  const PointStats& p0 = s.points[0];
  // Runs 1 and 2: attack 4 and 0, loss 0 and 2; the sender-view row and failed run 3 do not count.
  EXPECT_EQ(p0.drops_by_cause.at("attack").n, 2u);
  EXPECT_DOUBLE_EQ(p0.drops_by_cause.at("attack").mean, 2.0);
  EXPECT_DOUBLE_EQ(p0.drops_by_cause.at("loss").mean, 1.0);
  EXPECT_DOUBLE_EQ(p0.drops_by_cause.at("queue").mean, 0.0);
  EXPECT_DOUBLE_EQ(p0.drops_by_cause.at("failure").mean, 0.0);
  EXPECT_DOUBLE_EQ(p0.drops_by_link.at("radio_up:1").mean, 2.5);  // 3 + 2 over two runs
  EXPECT_DOUBLE_EQ(p0.drops_by_link.at("radio_up:2").mean, 0.5);
  EXPECT_EQ(p0.drops_by_link.count("radio_up:9"), 0u);
  const PointStats& p1 = s.points[1];
  EXPECT_EQ(p1.drops_by_cause.at("attack").n, 3u);  // the diverged run counts, with 0
  EXPECT_DOUBLE_EQ(p1.drops_by_cause.at("attack").mean, 4.0);
  EXPECT_DOUBLE_EQ(p1.drops_by_link.at("radio_up:1").q50, 0.0);
}

TEST(ComputeStatistics, APointOfFailedRunsOnlyHasCountsButNoMetrics) {
  CampaignData d = synthetic();
  for (RunRow& r : d.runs) {
    if (r.point == 1) r.status = RunStatus::failed, r.outcome.reset();
  }
  const PointStats p1 = compute_statistics(d).points[1];
  EXPECT_EQ(p1.failed, 3u);
  EXPECT_TRUE(p1.metrics.empty());
  EXPECT_TRUE(p1.drops_by_cause.empty());
  EXPECT_EQ(p1.outcomes.at("severe"), 0u);
}

TEST(ToJson, HasTheCampaignRunsOutcomesFailuresAndPoints) {
  const CampaignData d = synthetic();
  const nlohmann::ordered_json j = to_json(d, compute_statistics(d));
  EXPECT_EQ(j["campaign"]["name"], "duration");
  EXPECT_EQ(j["campaign"]["file"], "campaigns/duration.yaml");
  EXPECT_EQ(j["campaign"]["planned_runs"], 6);
  EXPECT_EQ(j["campaign"]["columns"].size(), 2u);
  EXPECT_EQ(j["runs"]["recorded"], 6);
  EXPECT_EQ(j["runs"]["completed"], 4);
  EXPECT_EQ(j["runs"]["diverged"], 1);
  EXPECT_EQ(j["runs"]["failed"], 1);
  EXPECT_EQ(j["outcomes"]["severe"], 2);
  EXPECT_EQ(j["outcomes"]["non_effective"], 0);
  ASSERT_EQ(j["failures"].size(), 1u);
  EXPECT_EQ(j["failures"][0]["run_id"], 3);
  EXPECT_EQ(j["failures"][0]["error"], "validation: attacks[0].end < start");
  ASSERT_EQ(j["points"].size(), 2u);
  const auto& p0 = j["points"][0];
  EXPECT_EQ(p0["values"]["attacks[0].end"], "32");
  EXPECT_FALSE(p0["values"].contains("amets.gamma"));
  EXPECT_EQ(p0["failed"], 1);
  EXPECT_DOUBLE_EQ(p0["metrics"]["min_spacing_m"]["mean"].get<double>(), 35.0);
  EXPECT_EQ(p0["metrics"]["min_spacing_m"]["ci95"].size(), 2u);
  // One run with detections: sd undefined and no interval, written as null.
  EXPECT_TRUE(p0["metrics"]["mean_detection_delay_s"]["sd"].is_null());
  EXPECT_TRUE(p0["metrics"]["mean_detection_delay_s"]["ci95"].is_null());
  EXPECT_DOUBLE_EQ(p0["drops_by_link"]["radio_up:1"]["mean"].get<double>(), 2.5);
  // Metrics in the header's order, not alphabetical.
  EXPECT_EQ(p0["metrics"].begin().key(), "max_peak_abs_position_error_m");
  EXPECT_EQ(j.begin().key(), "campaign");
}

TEST(ToJson, IsByteIdenticalWhenOnlyWallTimesDiffer) {
  const CampaignData a = synthetic(1.0), b = synthetic(123.456);
  EXPECT_EQ(to_json(a, compute_statistics(a)).dump(2), to_json(b, compute_statistics(b)).dump(2));
  EXPECT_EQ(to_json(a, compute_statistics(a)).dump(2).find("wall"), std::string::npos);
}

TEST(ToJson, KeepsTheFirstHundredFailuresByRunId) {
  CampaignData d;
  for (std::uint64_t id = 150; id >= 1; --id) {  // out of order on purpose
    RunRow r;
    r.run_id = id;
    r.error = "boom " + std::to_string(id);
    d.runs.push_back(r);
  }
  const nlohmann::ordered_json j = to_json(d, compute_statistics(d));
  EXPECT_EQ(j["runs"]["failed"], 150);
  ASSERT_EQ(j["failures"].size(), 100u);
  EXPECT_EQ(j["failures"][0]["run_id"], 1);
  EXPECT_EQ(j["failures"][99]["run_id"], 100);
}

}  // namespace
}  // namespace railcosim::campaigns
