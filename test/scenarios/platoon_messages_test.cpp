// A bad key inside a platoons[] entry is named by its whole path, platoons[p].<key>, as a
// top-level key is by its own: with 20 platoons the message says which one (the messages named
// the key as if it were at the top level, e.g. `trains.spacing = -5`, and only the file:line:col
// told the platoons apart). Without platoons the messages are unchanged.
#include <gtest/gtest.h>

#include <string>

#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::scenarios {
namespace {

// Lines 1-7; the entries after platoon a (platoons[1], platoons[2], ...) start at line 8.
const std::string kHead =
    "simulation: {duration: 6, sampling_period: 0.1}\n"
    "amets: {attack_period: 0.25}\n"
    "detector: {period: 0.5}\n"
    "network: {model: ideal}\n"
    "platoons:\n"
    "  - name: a\n"
    "    trains: {leader: {position: 30000, velocity: 80}, followers: [{position: 28000, velocity: 80.5}]}\n";

// Platoon b's trains at lines 9-11 (platoons[1]): the leader at line 10, the followers at line 11.
const std::string kB =
    "  - name: b\n"
    "    trains:\n"
    "      leader: {position: 10000, velocity: 80}\n"
    "      followers: [{position: 8000, velocity: 80.5}, {position: 6000, velocity: 79.5}]\n";

std::string error_of(const std::string& entries) {
  try {
    load_scenario_text(kHead + entries, "bad.yaml");
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlatoonMessages, TheGoodScenarioIsAccepted) {
  EXPECT_EQ(error_of(kB), "(no error)");
  EXPECT_EQ(error_of(kB + "  - name: c\n    trains: {leader: {position: 0, velocity: 80}, followers: [{position: -2000, velocity: 80}]}\n"),
            "(no error)");
}

TEST(PlatoonMessages, ATrainsKeyIsNamedWithItsPlatoon) {
  EXPECT_EQ(error_of(kB + "      spacing: -5\n"),
            "bad.yaml:12:16: error: platoons[1].trains.spacing = -5 is out of range; expected a number > 0 (m)");
  EXPECT_EQ(error_of(kB + "  - name: c\n    trains: {mode: fast, leader: {position: 0, velocity: 80}, followers: "
                          "[{position: -2000, velocity: 80}]}\n"),
            "bad.yaml:13:20: error: platoons[2].trains.mode = 'fast' is not known; expected one of: ideal, realistic");
  EXPECT_EQ(error_of(kB + "      speed: 3\n"),
            "bad.yaml:12:7: error: unknown key 'speed' in platoons[1].trains; expected one of: mode, spacing, vehicle, "
            "leader, followers");
  EXPECT_EQ(error_of(kB + "      vehicle: {davis: {c0: -1}}\n"),
            "bad.yaml:12:29: error: platoons[1].trains.vehicle.davis.c0 = -1 is out of range; expected a number >= 0 (N)");
  EXPECT_EQ(error_of("  - name: b\n    trains:\n      leader: {position: 10000, velocity: 160}\n      followers: []\n"),
            "bad.yaml:10:43: error: platoons[1].trains.leader.velocity = 160 is out of range; expected a number in "
            "[0, 150] (m/s)");
  EXPECT_EQ(error_of("  - name: b\n    trains:\n      leader: {position: 10000, velocity: 80}\n      followers: []\n"),
            "bad.yaml:11:18: error: platoons[1].trains.followers has 0 entries; expected at least one follower");
  EXPECT_EQ(error_of("  - name: b\n    trains:\n      leader: {position: 10000, velocity: 80}\n"
                     "      followers: [{position: 8000, velocity: 80.5}, {position: 6000}]\n"),
            "bad.yaml:11:53: error: missing required key 'velocity' in platoons[1].trains.followers[1]; expected a "
            "number in [0, 150] (m/s)");
}

TEST(PlatoonMessages, ATopologyIsNamedWithItsPlatoon) {
  EXPECT_EQ(error_of(kB + "    topology: ring\n"),
            "bad.yaml:12:15: error: platoons[1].topology = 'ring' is not known; expected one of: chain, star, "
            "all-listen-to-leader");
  EXPECT_EQ(error_of(kB + "    topology: {adjacency: [[1, 0, 0]]}\n"),
            "bad.yaml:12:27: error: platoons[1].topology.adjacency has 1 rows; expected one row per follower (2)");
  EXPECT_EQ(error_of(kB + "    topology: {adjacency: [[1, 0, 0], [1, 0, 2]]}\n"),
            "bad.yaml:12:46: error: platoons[1].topology.adjacency[1][2] = 2 is out of range; expected an integer in "
            "[0, 1]");
  // The messages that name no key say which platoon's topology they are about.
  EXPECT_EQ(error_of(kB + "    topology: {adjacency: [[1, 0, 0], [1, 0, 1]]}\n"),
            "bad.yaml:12:46: error: follower 2 listens to itself in platoons[1].topology; expected 0 on the diagonal");
  EXPECT_EQ(error_of(kB + "    topology: {adjacency: [[1, 0, 0], [0, 0, 0]]}\n"),
            "bad.yaml:12:27: error: in platoons[1].topology the leader cannot reach follower(s) 2; expected every "
            "follower to have a path from the leader (a 1 in column 0 or in the column of a reachable follower)");
}

TEST(PlatoonMessages, GainsAmetsAndControllerAreNamedWithTheirPlatoon) {
  EXPECT_EQ(error_of(kB + "    gains: {K: [0.04, 0.4]}\n"),
            "bad.yaml:12:12: error: missing required key 'L' in platoons[1].gains; expected the observer gain L, two "
            "numbers");
  EXPECT_EQ(error_of(kB + "    gains: {K: [0.04], L: [0.5, 0.5]}\n"),
            "bad.yaml:12:16: error: platoons[1].gains.K has 1 entries; expected a list of 2 numbers");
  EXPECT_EQ(error_of(kB + "    gains: compute\n"),
            "bad.yaml:12:12: error: platoons[1].gains = 'compute' is not known; expected one of: synthesize");
  EXPECT_EQ(error_of(kB + "    amets: {rho_min: 0.5, rho_max: 0.2}\n"),
            "bad.yaml:12:22: error: platoons[1].amets.rho_min is above platoons[1].amets.rho_max; expected 0 < rho_min "
            "<= rho_max <= 1");
  EXPECT_EQ(error_of(kB + "    amets: {weights: [0.5, 0.2]}\n"),
            "bad.yaml:12:22: error: platoons[1].amets.weights sum to 0.700000; expected positive weights that sum to 1");
  EXPECT_EQ(error_of(kB + "    amets: {gamma: -1}\n"),
            "bad.yaml:12:20: error: platoons[1].amets.gamma = -1 is out of range; expected a number > 0");
  EXPECT_EQ(error_of(kB + "    controller: {C: [1]}\n"),
            "bad.yaml:12:21: error: platoons[1].controller.C has 1 entries; expected a list of 2 numbers");
  EXPECT_EQ(error_of(kB + "    controller: {leader_heartbeat: 1e-10}\n"),
            "bad.yaml:12:36: error: platoons[1].controller.leader_heartbeat = 1e-10 s rounds to 0 ns (simulated time is "
            "whole nanoseconds); expected a time >= 1e-9 s");
}

TEST(PlatoonMessages, ALeaderProfileIsNamedWithItsPlatoon) {
  EXPECT_EQ(error_of(kB + "    leader_profile: {phases: [], speed_table: []}\n"),
            "bad.yaml:12:34: error: platoons[1].leader_profile has both phases and speed_table; expected exactly one "
            "of them");
  EXPECT_EQ(error_of(kB + "    leader_profile: {phases: [{phase: cruise}]}\n"),
            "bad.yaml:12:31: error: missing required key 'duration' in platoons[1].leader_profile.phases[0]; expected "
            "a number in (0, 1e+09] (s)");
  EXPECT_EQ(error_of(kB + "    leader_profile: {phases: [{phase: coast, duration: 10, accel: -1}]}\n"),
            "bad.yaml:12:67: error: platoons[1].leader_profile.phases[0].accel = -1 is out of range; expected a number "
            "in [-0.5, 0] (m/s^2)");
  // A key the message refers to is the platoon's too (its own leader's velocity).
  EXPECT_EQ(error_of(kB + "    leader_profile: {speed_table: [[0, 70]]}\n"),
            "bad.yaml:12:36: error: platoons[1].leader_profile.speed_table[0] is not [0, "
            "platoons[1].trains.leader.velocity]; expected the table to start at t = 0 with the leader's initial "
            "velocity");
}

TEST(PlatoonMessages, GustsAndNamesAreNamedWithTheirPlatoon) {
  EXPECT_EQ(error_of(kB + "    gusts: [{train: 3, frequency: 1, state: [0, 0]}]\n"),
            "bad.yaml:12:21: error: platoons[1].gusts[0].train = 3 is out of range; expected an integer in [1, 2]");
  EXPECT_EQ(error_of(kB + "    gusts: [{train: 2, frequency: 1, state: [0, 0]}, {train: 2, frequency: 2, state: [0, 0]}]\n"),
            "bad.yaml:12:62: error: train 2 already has a harmonic gust in platoons[1].gusts; expected at most one "
            "harmonic gust per train (its disturbance observer is built for one frequency)");
  EXPECT_EQ(error_of("  - name: [b]\n" + kB.substr(kB.find('\n') + 1)),
            "bad.yaml:8:11: error: platoons[1].name is a list; expected text");
}

// A platoon's controller section without the heartbeats the top level gives inherits them: their
// 1 ns check is the top level's (it read a key the section does not have through a null pointer).
TEST(PlatoonMessages, APlatoonsControllerInheritsTheTopLevelsHeartbeats) {
  const std::string head = kHead.substr(0, kHead.find("platoons:")) +
                           "controller: {leader_heartbeat: 1, max_sample_age: 2, follower_heartbeat: 0.5}\n" +
                           kHead.substr(kHead.find("platoons:"));
  const Scenario s = load_scenario_text(head + kB + "    controller: {leader_acceleration: unknown_input}\n", "ok.yaml");
  ASSERT_EQ(s.platoons.size(), 2u);
  EXPECT_EQ(s.platoons[1].controller.leader_heartbeat_s, 1.0);
  EXPECT_EQ(s.platoons[1].controller.max_sample_age_s, 2.0);
  EXPECT_EQ(s.platoons[1].controller.follower_heartbeat_s, 0.5);
}

// Every platoon's amets.attack_period (ϑ) is checked against simulation.sampling_period and
// detector.period at the key that gives it: only the first platoon's was, at the top level's key
// (a bad ϑ in platoons[1] passed validate and failed the run; one in platoons[0] was reported at
// the top level's amets.attack_period, whose 0.25 s fits).
TEST(PlatoonMessages, EveryPlatoonsAttackPeriodIsCheckedAtItsOwnKey) {
  EXPECT_EQ(error_of(kB + "    amets: {attack_period: 0.05}\n"),
            "bad.yaml:12:28: error: platoons[1].amets.attack_period (0.05 s) is shorter than "
            "simulation.sampling_period (0.1 s); expected attack_period >= sampling_period (s)");
  EXPECT_EQ(error_of(kB + "    amets: {attack_period: 0.6}\n"),
            "bad.yaml:12:28: error: platoons[1].amets.attack_period is not below detector.period; expected "
            "attack_period < period (the paper's vartheta < tau_I)");
  std::string first = kHead;
  first.insert(first.find("    trains:"), "    amets: {attack_period: 0.5}\n");
  try {
    load_scenario_text(first + kB, "bad.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(std::string(e.what()),
              "bad.yaml:7:28: error: platoons[0].amets.attack_period is not below detector.period; expected "
              "attack_period < period (the paper's vartheta < tau_I)");
  }
  // A platoon's amets without attack_period inherits the top level's, reported where it is given.
  const std::string slow = kHead.substr(0, kHead.find("amets:")) + "amets: {attack_period: 0.5}\n" +
                           kHead.substr(kHead.find("detector:"));
  try {
    load_scenario_text(slow + kB + "    amets: {rho_max: 0.2}\n", "bad.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ValidationError& e) {
    EXPECT_EQ(std::string(e.what()),
              "bad.yaml:2:24: error: amets.attack_period is not below detector.period; expected attack_period < "
              "period (the paper's vartheta < tau_I)");
  }
  EXPECT_EQ(error_of(kB + "    amets: {attack_period: 0.1}\n"), "(no error)");
}

// The messages the platoon paths are added to, without platoons: as they were.
TEST(PlatoonMessages, WithoutPlatoonsTheMessagesAreUnchanged) {
  const std::string trains =
      "simulation: {duration: 6, sampling_period: 0.1}\n"
      "trains:\n"
      "  leader: {position: 10000, velocity: 80}\n"
      "  followers: [{position: 8000, velocity: 80.5}, {position: 6000, velocity: 79.5}]\n";
  const auto error = [&](const std::string& more) {
    try {
      load_scenario_text(trains + more, "bad.yaml");
    } catch (const ValidationError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error("topology: {adjacency: [[1, 0, 0], [1, 0, 1]]}\n"),
            "bad.yaml:5:42: error: follower 2 listens to itself; expected 0 on the diagonal");
  EXPECT_EQ(error("gusts: [{train: 2, frequency: 1, state: [0, 0]}, {train: 2, frequency: 2, state: [0, 0]}]\n"),
            "bad.yaml:5:58: error: train 2 already has a harmonic gust; expected at most one harmonic gust per train "
            "(its disturbance observer is built for one frequency)");
  EXPECT_EQ(error("amets: {rho_min: 0.5, rho_max: 0.2}\n"),
            "bad.yaml:5:18: error: amets.rho_min is above amets.rho_max; expected 0 < rho_min <= rho_max <= 1");
  EXPECT_EQ(error("leader_profile: {speed_table: [[0, 70]]}\n"),
            "bad.yaml:5:32: error: leader_profile.speed_table[0] is not [0, trains.leader.velocity]; expected the "
            "table to start at t = 0 with the leader's initial velocity");
  EXPECT_EQ(error("gains: {K: [0.04], L: [0.5, 0.5]}\n"),
            "bad.yaml:5:12: error: gains.K has 1 entries; expected a list of 2 numbers");
}

}  // namespace
}  // namespace railcosim::scenarios
