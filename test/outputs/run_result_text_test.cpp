// The five-line result `railcosim run` prints (outputs/run_result_text.h), on hand-built run
// records: the exact text a reader sees for a plain run, a diverged one, a run with warnings, with
// cut-offs detected, missed or absent, with non-finite errors and with counts at their edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "outputs/run.h"
#include "outputs/run_record.h"
#include "outputs/run_result_text.h"
#include "scenarios/scenario_loader.h"

namespace railcosim::outputs {
namespace {

TrainNumbers train(std::uint32_t id, double final_position, double peak_position, double final_velocity,
                   double peak_velocity) {
  TrainNumbers t;
  t.id = id;
  t.samples = 100000;
  t.packets_suppressed = 99000;
  t.packets_sent = 1001;
  t.packets_copies = 3000;
  t.final_abs_position_error_m = final_position;
  t.peak_abs_position_error_m = peak_position;
  t.final_abs_velocity_error_mps = final_velocity;
  t.peak_abs_velocity_error_mps = peak_velocity;
  return t;
}

// Three followers, 100 s, ideal network, the attack on train 3 detected after 2 ms.
RunRecord attack_on_train3() {
  RunRecord r;
  r.duration_s = 100;
  r.network = "ideal";
  r.trains = {train(1, 0.0853, 5.52, 0.032, 5.02), train(2, 0.146, 10.5, 0.0576, 5.0),
              train(3, 0.172, 18.48, 0.0643, 10.0)};
  r.trains[2].packets_dropped.attack = 280;
  r.trains[2].detector.detection_delays_s = {0.002};
  r.trains[2].detector.true_alarms = 1;
  r.trains[1].packets_dropped.attack = 220;
  r.trains[1].packets_suppressed = 98500;  // the lowest share
  r.leader.packets_copies = 2102;
  return r;
}

std::string line(const std::string& text, int n) {
  std::size_t start = 0;
  for (int i = 0; i < n; ++i) start = text.find('\n', start) + 1;
  return text.substr(start, text.find('\n', start) - start);
}

TEST(RunResultText, ACompletedRunWithAnAttackIsFiveLines) {
  EXPECT_EQ(run_result_text(attack_on_train3()),
            "outcome: completed, 100 s simulated, 3 followers, ideal network; warnings: none\n"
            "errors: |position| final 0.172 m (train 3), peak 18.5 m (train 3); "
            "|velocity| final 0.0643 m/s (train 3), peak 10 m/s (train 3)\n"
            "packets: 300 000 samples, 98.8 % suppressed (lowest 98.5 %, train 2); 3 003 sent\n"
            "drops: 500 of 11 102 copies (4.5 %): attack 500, loss 0, queue 0, failure 0\n"
            "detection: 1 of 1 cut-off detected (delay 0.002 s), 0 missed; 0 false alarms\n");
}

TEST(RunResultText, ADivergedRunSaysWhenAndListsItsWarningCodesOnTheFirstLine) {
  RunRecord r = attack_on_train3();
  r.network = "gsmr";
  r.outcome = Outcome::diverged;
  r.diverged_at_s = 45.2731;
  r.warnings = {{"diverged", "The run diverged at t = 45.27 s: ..."}, {"queue_drops", "More than half ..."}};
  EXPECT_EQ(line(run_result_text(r), 0),
            "outcome: diverged at t = 45.27 s of 100 s, 3 followers, gsmr network; warnings: diverged, queue_drops");
}

TEST(RunResultText, AWarningOfACompletedRunIsOnTheFirstLine) {
  RunRecord r = attack_on_train3();
  r.warnings = {{"condition31_violated", "Condition (31) is violated: ..."}};
  EXPECT_EQ(line(run_result_text(r), 0),
            "outcome: completed, 100 s simulated, 3 followers, ideal network; warnings: condition31_violated");
}

TEST(RunResultText, ARunWithoutACutOffSaysSoAndCountsTheFalseAlarmsWithTheirTrains) {
  RunRecord r = attack_on_train3();
  r.trains[2].detector = {};
  r.trains[0].detector.false_alarms = 2;
  r.trains[2].detector.false_alarms = 1;
  EXPECT_EQ(line(run_result_text(r), 4), "detection: no train was cut off; 3 false alarms (trains 1, 3)");
}

// With the detector off its numbers are all 0: the line said "no train was cut off" of a run
// whose attack cut train 3 off (summary.json: cut_off [3]).
TEST(RunResultText, WithTheDetectorOffTheLineSaysSoAndNamesWhomTheAttacksCutOff) {
  RunRecord r = attack_on_train3();
  r.trains[2].detector = {};
  r.detector_enabled = false;
  AttackNumbers a;
  a.cut_off = {3};
  r.attacks = {a, a};
  EXPECT_EQ(line(run_result_text(r), 4), "detection: off (detector.enabled: false); the attacks cut off train 3");
  r.attacks.clear();
  EXPECT_EQ(line(run_result_text(r), 4), "detection: off (detector.enabled: false)");
}

TEST(RunResultText, CutOffsThatNoTrainDetectedAreAllMissedWithTheirTrains) {
  RunRecord r = attack_on_train3();
  r.trains[2].detector = {};
  r.trains[2].detector.missed_detections = 1;
  r.trains[1].detector.missed_detections = 1;
  EXPECT_EQ(line(run_result_text(r), 4), "detection: 0 of 2 cut-offs detected, 2 missed (trains 2, 3); 0 false alarms");
}

TEST(RunResultText, SeveralDetectionsGiveTheRangeAndMeanOfTheirDelays) {
  RunRecord r = attack_on_train3();
  r.trains[1].detector.detection_delays_s = {0.05, 0.2};
  r.trains[2].detector.missed_detections = 1;
  r.trains[2].detector.false_alarms = 1;
  EXPECT_EQ(line(run_result_text(r), 4),
            "detection: 3 of 4 cut-offs detected (delays 0.002-0.2 s, mean 0.084 s), 1 missed (train 3); "
            "1 false alarm (train 3)");
}

TEST(RunResultText, AManyTrainListNamesThreeAndCountsTheRest) {
  RunRecord r;
  r.duration_s = 10;
  r.network = "ideal";
  for (std::uint32_t i = 1; i <= 50; ++i) {
    r.trains.push_back(train(i, 0.01 * i, 0.1 * i, 0.001, 0.01));
    r.trains.back().detector.false_alarms = 1;
  }
  const std::string text = run_result_text(r);
  EXPECT_EQ(line(text, 0), "outcome: completed, 10 s simulated, 50 followers, ideal network; warnings: none");
  EXPECT_EQ(line(text, 1), "errors: |position| final 0.5 m (train 50), peak 5 m (train 50); "
                           "|velocity| final 0.001 m/s (train 1), peak 0.01 m/s (train 1)");
  EXPECT_EQ(line(text, 4), "detection: no train was cut off; 50 false alarms (trains 1, 2, 3 and 47 more)");
}

TEST(RunResultText, ANonFiniteErrorIsTheLargestAndSaysSo) {
  RunRecord r = attack_on_train3();
  r.trains[0].peak_abs_position_error_m = std::nan("");
  r.trains[1].final_abs_velocity_error_mps = INFINITY;
  EXPECT_EQ(line(run_result_text(r), 1),
            "errors: |position| final 0.172 m (train 3), peak non-finite (train 1); "
            "|velocity| final non-finite (train 2), peak 10 m/s (train 3)");
}

TEST(RunResultText, LargeErrorsAreWholeNumbersAndLargeCountsAreGroupedInThrees) {
  RunRecord r = attack_on_train3();
  r.trains[2].peak_abs_position_error_m = 123456.7;
  r.trains[2].packets_dropped.queue = 1234567;
  r.leader.packets_copies = 10000000;
  EXPECT_EQ(line(run_result_text(r), 1), "errors: |position| final 0.172 m (train 3), peak 123457 m (train 3); "
                                         "|velocity| final 0.0643 m/s (train 3), peak 10 m/s (train 3)");
  EXPECT_EQ(line(run_result_text(r), 3),
            "drops: 1 235 067 of 10 009 000 copies (12.3 %): attack 500, loss 0, queue 1 234 567, failure 0");
}

TEST(RunResultText, ASuppressedShareBelowOneHundredPercentIsNeverShownAsOneHundred) {
  RunRecord r;
  r.duration_s = 1;
  r.trains = {train(1, 0, 0, 0, 0)};
  r.trains[0].samples = 100000;
  r.trains[0].packets_suppressed = 99999;
  r.trains[0].packets_sent = 1;
  EXPECT_EQ(line(run_result_text(r), 2), "packets: 100 000 samples, > 99.9 % suppressed; 1 sent");
  r.trains[0].packets_suppressed = 100000;
  r.trains[0].packets_sent = 0;
  EXPECT_EQ(line(run_result_text(r), 2), "packets: 100 000 samples, 100.0 % suppressed; 0 sent");
}

TEST(RunResultText, ARecordWithoutFollowersOrCopiesStillHasFiveLines) {
  RunRecord r;
  r.duration_s = 1;
  const std::string text = run_result_text(r);
  EXPECT_EQ(text,
            "outcome: completed, 1 s simulated, 0 followers; warnings: none\n"
            "errors: no followers\n"
            "packets: 0 samples; 0 sent\n"
            "drops: 0 of 0 copies: attack 0, loss 0, queue 0, failure 0\n"
            "detection: no train was cut off; 0 false alarms\n");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);
}

TEST(RunResultText, OneFollowerHasNoLowestShareAndIsSingular) {
  RunRecord r;
  r.duration_s = 20;
  r.network = "ideal";
  r.trains = {train(1, 0.5, 2, 0.1, 1)};
  r.trains[0].packets_copies = 1;
  const std::string text = run_result_text(r);
  EXPECT_EQ(line(text, 0), "outcome: completed, 20 s simulated, 1 follower, ideal network; warnings: none");
  EXPECT_EQ(line(text, 2), "packets: 100 000 samples, 99.0 % suppressed; 1 001 sent");
  EXPECT_EQ(line(text, 3), "drops: 0 of 1 copy (0.0 %): attack 0, loss 0, queue 0, failure 0");
}

TEST(RunResultText, IsTheSameFromTheRunsRecordAndFromItsSummaryJsonReadBack) {
  namespace fs = std::filesystem;
  scenarios::Scenario s =
      scenarios::load_scenario((fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios/paper/attack-train3.yaml").string());
  s.simulation.duration_s = 40;
  scenarios::RunOptions o;
  o.out_dir = (fs::path(RAILCOSIM_BINARY_DIR) / "test-run-result-text").string();
  o.force = true;
  o.write_report = false;
  const RunRecord r = run_scenario(s, o);
  std::ifstream in(fs::path(r.out_dir) / "summary.json");
  const std::string text = run_result_text(r);
  EXPECT_EQ(run_result_text(run_record_from_json(nlohmann::json::parse(in))), text);
  EXPECT_EQ(line(text, 4), "detection: 1 of 1 cut-off detected (delay 0.002 s), 0 missed; 0 false alarms");
  // The drops line is the run's one packet accounting (summary.json `packets`).
  ASSERT_TRUE(r.packets.has_value());
  const CopyCounts& totals = r.packets->totals;
  const std::string copies = std::to_string(totals.copies);
  const std::string dropped = std::to_string(totals.dropped.total());
  ASSERT_EQ(copies.size(), 5u);  // 10 000 to 99 999 copies in 40 s (11 376): grouped as "dd ddd"
  EXPECT_EQ(line(text, 3).substr(0, line(text, 3).find(" (")),
            "drops: " + dropped + " of " + copies.substr(0, 2) + " " + copies.substr(2) + " copies");
}

}  // namespace
}  // namespace railcosim::outputs
