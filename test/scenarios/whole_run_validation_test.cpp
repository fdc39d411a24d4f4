// Issue 10: `validate` rejects everything `run` would reject, and checks the whole run, not just
// t = 0: defaults that do not fit the scenario, the speed the leader profile reaches, radio rates,
// periods on the sampling grid, times that fit simulated time. Every case failed (crash, accepted
// or a run-time exception) before the loader checked it.
#include <gtest/gtest.h>

#include <string>

#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"
#include "scenarios/validation_error.h"

namespace railcosim::scenarios {
namespace {

const std::string kTrains =
    "trains:\n"
    "  leader: {position: 24000, velocity: 60}\n"
    "  followers:\n"
    "    - {position: 16000, velocity: 55}\n";

std::string error_of(const std::string& text) {
  try {
    load_scenario_text(text, "bad.yaml");
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

// ---- 1. defaults that do not fit -------------------------------------------------------------

TEST(WholeRunValidation, ADefaultSamplingPeriodLongerThanTheRunIsRejectedAtTheSimulationMapping) {
  EXPECT_EQ(error_of("simulation:\n  duration: 0.0005\n" + kTrains),
            "bad.yaml:2:3: error: the default simulation.sampling_period 0.001 s is longer than simulation.duration "
            "(0.0005 s); give simulation.sampling_period (s, >= 1e-6 and <= duration)");
}

TEST(WholeRunValidation, ADefaultRecordPeriodThatIsNotAMultipleOfHIsRejectedNotReplacedByH) {
  // No outputs section: before, record_period silently became h.
  EXPECT_EQ(error_of("simulation:\n  duration: 10\n  sampling_period: 0.03\n" + kTrains + "detector: {enabled: false}\n"),
            "bad.yaml:3:20: error: the default outputs.record_period 0.1 s is not a whole multiple of "
            "simulation.sampling_period (0.03 s); give outputs.record_period (k * sampling_period, k >= 1)");
  // An outputs section without record_period: at that mapping.
  EXPECT_EQ(error_of("simulation:\n  duration: 10\n  sampling_period: 0.2\n" + kTrains +
                     "detector: {enabled: false}\namets: {attack_period: 0.2}\noutputs:\n  files: [timeseries]\n"),
            "bad.yaml:11:3: error: the default outputs.record_period 0.1 s is shorter than "
            "simulation.sampling_period (0.2 s); give outputs.record_period (k * sampling_period, k >= 1)");
}

TEST(WholeRunValidation, AGivenRecordPeriodMustBeAnExactMultipleOfHOnTheNanosecondGrid) {
  EXPECT_EQ(error_of("simulation:\n  duration: 10\n  sampling_period: 0.5\n" + kTrains +
                     "detector: {enabled: false}\namets: {attack_period: 0.5}\noutputs: {record_period: 1.0000001}\n"),
            "bad.yaml:10:26: error: outputs.record_period (1.0000001 s) is not a whole multiple of "
            "simulation.sampling_period (0.5 s); expected k * sampling_period with k >= 1");
}

// ---- 4. the leader's speed over the whole profile --------------------------------------------

TEST(WholeRunValidation, ASpeedTableAbove150MpsIsRejectedAtItsRow) {
  EXPECT_EQ(error_of("simulation: {duration: 10}\n" + kTrains + "leader_profile:\n  speed_table: [[0, 60], [5, 260]]\n"),
            "bad.yaml:7:26: error: leader_profile.speed_table[1] takes the leader's speed to 260 m/s (above 150 m/s "
            "from t = 2.25 s); expected the leader's speed in [0, 150] m/s during the whole profile");
}

TEST(WholeRunValidation, ALongTractionPhaseIsRejectedAtThePhase) {
  EXPECT_EQ(error_of("simulation: {duration: 10}\n" + kTrains +
                     "leader_profile:\n  phases:\n    - {phase: cruise, duration: 10}\n"
                     "    - {phase: traction, duration: 50000, accel: 2}\n"),
            "bad.yaml:9:7: error: leader_profile.phases[1] takes the leader's speed to 100060 m/s (above 150 m/s "
            "from t = 55 s); expected the leader's speed in [0, 150] m/s during the whole profile");
}

TEST(WholeRunValidation, ATimelineBrakeCutsTheProfileSoTheSpeedAfterItCounts) {
  // Traction to 300 m/s, but a brake at t = 10 s replaces the rest of the profile: accepted.
  const std::string text = "simulation: {duration: 20}\n" + kTrains +
                           "leader_profile:\n  phases: [{phase: traction, duration: 120, accel: 2}]\n"
                           "timeline:\n  - {at: 10, action: leader_brake, speed: 50, decel: 1}\n";
  EXPECT_EQ(error_of(text), "(no error)");
}

TEST(WholeRunValidation, ALeaderBrakeToAHigherSpeedIsRejectedWithTheSpeedAtThatTime) {
  EXPECT_EQ(error_of("simulation: {duration: 20}\n" + kTrains +
                     "timeline:\n  - {at: 5, action: leader_brake, speed: 80, decel: 1}\n"),
            "bad.yaml:7:42: error: timeline[0] brakes the leader to 80 m/s, but at t = 5 s the leader runs at 60 m/s; "
            "expected a speed <= 60 m/s (leader_brake only slows the leader down)");
}

// ---- 2, 3. radio rates -----------------------------------------------------------------------

TEST(WholeRunValidation, AnUnphysicalRadioRateIsOutOfRange) {
  EXPECT_EQ(error_of("simulation: {duration: 2}\n" + kTrains + "network: {model: gsmr, radio_rate: 1e30}\n"),
            "bad.yaml:6:36: error: network.radio_rate = 1e30 is out of range; expected a number in [0, 1e+10] (bit/s)");
}

TEST(WholeRunValidation, ARadioRateBelowOneBitPerSecondIsRejectedNotMadeUnlimited) {
  EXPECT_EQ(error_of("simulation: {duration: 2}\n" + kTrains + "network: {model: gsmr, radio_rate: 0.3}\n"),
            "bad.yaml:6:36: error: network.radio_rate = 0.3 bit/s rounds to 0, which means unlimited; expected 0 "
            "(unlimited) or a rate >= 1 bit/s");
}

// ---- 7. what the Simulation constructor rejects, validate rejects ----------------------------

TEST(WholeRunValidation, AnAttackPeriodBelowHIsRejected) {
  EXPECT_EQ(error_of("simulation: {duration: 2, sampling_period: 0.01}\n" + kTrains +
                     "amets: {attack_period: 0.005}\noutputs: {record_period: 0.1}\n"),
            "bad.yaml:6:24: error: amets.attack_period (0.005 s) is shorter than simulation.sampling_period (0.01 s); "
            "expected attack_period >= sampling_period (s)");
  // The default attack_period (0.04 s) below a given h: at the simulation mapping's key.
  EXPECT_EQ(error_of("simulation: {duration: 2, sampling_period: 0.05}\n" + kTrains +
                     "detector: {period: 0.5}\noutputs: {record_period: 0.1}\n"),
            "bad.yaml:1:44: error: the default amets.attack_period 0.04 s is shorter than simulation.sampling_period "
            "(0.05 s); give amets.attack_period (s, >= sampling_period)");
}

TEST(WholeRunValidation, ADetectorPeriodThatIsNotAMultipleOfHIsRejected) {
  EXPECT_EQ(error_of("simulation: {duration: 2, sampling_period: 0.02}\n" + kTrains +
                     "detector: {period: 0.05}\noutputs: {record_period: 0.1}\n"),
            "bad.yaml:6:20: error: detector.period (0.05 s) is not a whole multiple of simulation.sampling_period "
            "(0.02 s); expected period = k * sampling_period (the followers relay at sampling instants)");
}

TEST(WholeRunValidation, AnAttackWindowShorterThanOneNanosecondIsRejected) {
  EXPECT_EQ(error_of("simulation: {duration: 2}\n" + kTrains +
                     "attacks: [{target: 'radio:1', start: 1, end: 1.0000000001}]\n"),
            "bad.yaml:6:46: error: attacks[0] is shorter than 1 ns (simulated time is whole nanoseconds); "
            "expected end - start >= 1e-9 s");
}

TEST(WholeRunValidation, ATimelineAttackThatEndsWhereItStartsIsRejected) {
  EXPECT_EQ(error_of("simulation: {duration: 2}\n" + kTrains +
                     "timeline:\n  - {at: 1, action: attack_start, target: 'radio:1'}\n"
                     "  - {at: 1, action: attack_end, target: 'radio:1'}\n"),
            "bad.yaml:8:10: error: timeline[1] ends the attack on 'radio:1' at the instant it started; expected "
            "attack_end after its attack_start");
  EXPECT_EQ(error_of("simulation: {duration: 2}\n" + kTrains +
                     "timeline:\n  - {at: 2, action: attack_start, target: 'radio:1'}\n"),
            "bad.yaml:7:10: error: timeline[0] starts an attack at the end of the run; expected at < simulation.duration");
}

TEST(WholeRunValidation, AHeartbeatThatRoundsToZeroNanosecondsIsRejected) {
  EXPECT_EQ(error_of("simulation: {duration: 2}\n" + kTrains + "controller: {leader_heartbeat: 1e-12}\n"),
            "bad.yaml:6:32: error: controller.leader_heartbeat = 1e-12 s rounds to 0 ns (simulated time is whole "
            "nanoseconds); expected a time >= 1e-9 s");
}

// Everything the loader accepts builds a Simulation (the constructor's checks never fire).
TEST(WholeRunValidation, AcceptedEdgeCasesBuildASimulation) {
  const std::string edge = "simulation: {duration: 2, sampling_period: 0.01}\n" + kTrains +
                           "amets: {attack_period: 0.01}\ndetector: {period: 0.02}\noutputs: {record_period: 0.01}\n"
                           "network: {model: gsmr, radio_rate: 1e10}\n"
                           "attacks: [{target: 'radio:1', start: 1, end: 1.000000001}]\n";
  const Scenario s = load_scenario_text(edge, "edge.yaml");
  EXPECT_NO_THROW(Simulation(s, 1));
}

// ---- 8. times that fit simulated time --------------------------------------------------------

TEST(WholeRunValidation, AHugeTimeIsOutOfRangeAndPrintedAsWritten) {
  EXPECT_EQ(error_of("simulation: {duration: 10}\n" + kTrains + "attacks: [{target: 'radio:1', start: 1, end: 1e300}]\n"),
            "bad.yaml:6:46: error: attacks[0].end = 1e300 is out of range; expected a number in [0, 1e+09] (s)");
  EXPECT_EQ(error_of("simulation: {duration: 10}\n" + kTrains + "detector: {period: 1e300}\n"),
            "bad.yaml:6:20: error: detector.period = 1e300 is out of range; expected a number in (0, 1e+09] (s)");
  EXPECT_EQ(error_of("simulation: {duration: 10}\n" + kTrains + "amets: {attack_period: 1e300}\n"),
            "bad.yaml:6:24: error: amets.attack_period = 1e300 is out of range; expected a number in (0, 1e+09] (s)");
  EXPECT_EQ(error_of("simulation: {duration: 10}\n" + kTrains +
                     "gusts: [{train: 1, model: one_minus_cos, amplitude: 1, start: 1, end: 1e300}]\n"),
            "bad.yaml:6:71: error: gusts[0].end = 1e300 is out of range; expected a number in [0, 1e+09] (s)");
  EXPECT_EQ(error_of("simulation: {duration: 10}\n" + kTrains +
                     "leader_profile: {phases: [{phase: cruise, duration: 1e300}]}\n"),
            "bad.yaml:6:53: error: leader_profile.phases[0].duration = 1e300 is out of range; expected a number in "
            "(0, 1e+09] (s)");
}

}  // namespace
}  // namespace railcosim::scenarios
