// The outcome rule (campaigns/outcome.h) on hand-made records, and the default safety distance.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "campaign_test_support.h"
#include "campaigns/outcome.h"
#include "scenarios/scenario_loader.h"

namespace railcosim::campaigns {
namespace {

outputs::RunRecord record(double min_spacing, std::uint64_t missed = 0, bool diverged = false) {
  outputs::RunRecord r;
  outputs::TrainNumbers t;
  t.min_spacing_m = min_spacing;
  t.detector.missed_detections = missed;
  r.trains = {t};
  r.outcome = diverged ? outputs::Outcome::diverged : outputs::Outcome::completed;
  return r;
}

const OutcomeThresholds kThresholds{1.0, 0.1, std::nullopt};
const GoldenFacts kSafeGolden{false, 7900.0};

TEST(Outcome, BreachesTheGoldenRunDoesNotHaveAreSevere) {
  const Deviation small{0.01, 0.001, false};
  EXPECT_EQ(classify(record(3000.0), kSafeGolden, small, kThresholds, 3500.0).outcome, OutcomeClass::severe);
  EXPECT_EQ(classify(record(3000.0), kSafeGolden, small, kThresholds, 3500.0).severe_reason, "spacing");
  // The golden run is below the safety distance too: the scenario's breach, not the attack's.
  EXPECT_EQ(classify(record(3000.0), GoldenFacts{false, 3200.0}, small, kThresholds, 3500.0).outcome,
            OutcomeClass::negligible);
  const Classification all = classify(record(3000.0, 2, true), kSafeGolden, small, kThresholds, 3500.0);
  EXPECT_EQ(all.outcome, OutcomeClass::severe);
  EXPECT_EQ(all.severe_reason, "spacing,diverged,missed_detection");
  EXPECT_EQ(classify(record(7000.0, 0, true), GoldenFacts{true, 7000.0}, small, kThresholds, 3500.0).outcome,
            OutcomeClass::negligible);
  // An undefined spacing is no breach.
  EXPECT_EQ(classify(record(std::numeric_limits<double>::quiet_NaN()), kSafeGolden, small, kThresholds, 3500.0).outcome,
            OutcomeClass::negligible);
}

TEST(Outcome, NoDifferenceThenThresholds) {
  EXPECT_EQ(classify(record(7900.0), kSafeGolden, {0.0, 0.0, true}, kThresholds, 3500.0).outcome,
            OutcomeClass::non_effective);
  // Equal within the thresholds but not bit for bit: negligible, not non_effective.
  EXPECT_EQ(classify(record(7900.0), kSafeGolden, {0.0, 0.0, false}, kThresholds, 3500.0).outcome,
            OutcomeClass::negligible);
  EXPECT_EQ(classify(record(7900.0), kSafeGolden, {1.0, 0.1, false}, kThresholds, 3500.0).outcome,
            OutcomeClass::negligible);
  EXPECT_EQ(classify(record(7900.0), kSafeGolden, {1.01, 0.0, false}, kThresholds, 3500.0).outcome,
            OutcomeClass::benign);
  EXPECT_EQ(classify(record(7900.0), kSafeGolden, {0.0, 0.11, false}, kThresholds, 3500.0).outcome,
            OutcomeClass::benign);
}

TEST(Outcome, DefaultSafetyDistanceIsTheBrakingDistanceOfTheFastestTrain) {
  const scenarios::Scenario s = scenarios::load_scenario(campaign_testing::paper("attack-train3.yaml"));
  // Follower 3 starts at 70 m/s; service braking 0.7 m/s^2: 70^2 / 1.4.
  EXPECT_DOUBLE_EQ(safety_distance_m(kThresholds, s), 3500.0);
  OutcomeThresholds given = kThresholds;
  given.safety_distance_m = 1200.0;
  EXPECT_DOUBLE_EQ(safety_distance_m(given, s), 1200.0);
}

}  // namespace
}  // namespace railcosim::campaigns
