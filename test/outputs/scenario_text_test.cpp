// The scenario in words (outputs/scenario_text.h): the network line and each timeline action.
#include <gtest/gtest.h>

#include <string>

#include "outputs/scenario_text.h"
#include "scenarios/scenario_loader.h"

namespace railcosim::outputs {
namespace {
using scenarios::TimelineAction;

scenarios::Scenario scenario(const char* rel) {
  return scenarios::load_scenario(std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/" + rel);
}

TEST(NetworkSummary, TheIdealNetworkSaysItDeliversEveryCopyAtOnce) {
  EXPECT_EQ(network_summary(scenario("paper/attack-train3.yaml")),
            "ideal: every copy delivered at once, no loss (attacks still deny elements)");
}

TEST(NetworkSummary, TheRealisticGsmrNetworkListsItsLayoutRatesLatenciesQueuesAndImpairments) {
  EXPECT_EQ(network_summary(scenario("what-if/realistic-gsmr.yaml")),
            "gsmr (preset realistic): 1 cell (single), 1 RBC, 1 core link; radio 4.8 kbit/s + 6 B framing, queue 16 "
            "messages; latencies radio 0.25 s, core 0.01 s, RBC 0.5 s + 0.001 s service, RBC-RBC 0.005 s; RBC queue 256 "
            "messages; messages 33 B (state sample), 33 B (estimate), 25 B (identification); loss 0 per radio hop, "
            "interference periods (mean 0.2 s, error-free mean 750 s), extra delay Exp(mean 0.035 s)");
}

TEST(NetworkSummary, TheScenariosKeysAndLayoutAreThoseTheRunUses) {
  scenarios::Scenario s = scenario("what-if/realistic-gsmr.yaml");
  s.network.preset = "ideal";
  s.network.cell_layout = "interleaved";  // 3 followers + leader: 5 cells
  s.network.rbc_of = {0, 0, 1, 1};
  s.network.radio_rate_bps = 9600;
  s.network.radio_delay_s = 0.1;
  s.network.loss_probability = 0.01;
  s.network.radio_queue_capacity = 4;
  EXPECT_EQ(network_summary(s),
            "gsmr (preset ideal): 5 cells (interleaved), 2 RBCs, 2 core links; radio 9.6 kbit/s + 0 B framing, queue 4 "
            "messages; latencies radio 0.1 s, core 0 s, RBC 0 s + 0 s service, RBC-RBC 0 s; RBC queue unlimited; "
            "messages 33 B (state sample), 33 B (estimate), 25 B (identification); loss 0.01 per radio hop");
}

// A line layout's RBCs are its areas, not those the trains start in (a train is handed over to
// RBC 1 as it runs, and rbc:1 is a target); the layout is said to be a line.
TEST(NetworkSummary, ALineLayoutCountsItsRbcAreasAndSaysItIsALine) {
  scenarios::Scenario s = scenario("what-if/realistic-gsmr.yaml");
  s.network.line.enabled = true;
  s.network.line.length_m = 20000;  // 5 cells of 4 km
  s.network.line.rbc_borders_m = {10000};
  s.leader.position_m = 9000;  // every train starts in RBC 0's area
  for (std::size_t i = 0; i < s.followers.size(); ++i) s.followers[i].position_m = 7000.0 - 2000.0 * static_cast<double>(i);
  EXPECT_EQ(network_summary(s).substr(0, 63), "gsmr (preset realistic): line of 5 cells, 2 RBCs, 2 core links;");
  s.network.line.rbc_borders_m = {};
  EXPECT_EQ(network_summary(s).substr(0, 61), "gsmr (preset realistic): line of 5 cells, 1 RBC, 1 core link;");
}

TEST(TimelineDetail, EachActionIsSaidInWordsWithUnits) {
  TimelineAction brake;
  brake.kind = TimelineAction::Kind::leader_brake;
  brake.speed_mps = 30;
  brake.decel_mps2 = 0.9;
  EXPECT_EQ(timeline_detail(brake), "to 30 m/s at 0.9 m/s^2");
  TimelineAction gust;
  gust.kind = TimelineAction::Kind::gust;
  gust.train = 3;
  gust.amplitude_n = 30000;
  gust.duration_s = 4;
  EXPECT_EQ(timeline_detail(gust), "train 3, 30000 N for 4 s");
  TimelineAction set;
  set.kind = TimelineAction::Kind::set;
  set.parameter = "amets.weights";
  set.value_text = "0.5 0.5";
  EXPECT_EQ(timeline_detail(set), "amets.weights = 0.5 0.5");
  for (TimelineAction::Kind k : {TimelineAction::Kind::attack_start, TimelineAction::Kind::attack_end,
                                 TimelineAction::Kind::link_fail, TimelineAction::Kind::link_recover}) {
    TimelineAction a;
    a.kind = k;
    a.target = "relay:2->3";
    EXPECT_EQ(timeline_detail(a), "relay:2->3") << to_string(k);
  }
}

TEST(TimelineDetail, TheActionNamesAreTheScenariosWords) {
  EXPECT_STREQ(to_string(TimelineAction::Kind::leader_brake), "leader_brake");
  EXPECT_STREQ(to_string(TimelineAction::Kind::attack_start), "attack_start");
  EXPECT_STREQ(to_string(TimelineAction::Kind::attack_end), "attack_end");
  EXPECT_STREQ(to_string(TimelineAction::Kind::gust), "gust");
  EXPECT_STREQ(to_string(TimelineAction::Kind::link_fail), "link_fail");
  EXPECT_STREQ(to_string(TimelineAction::Kind::link_recover), "link_recover");
  EXPECT_STREQ(to_string(TimelineAction::Kind::set), "set");
}

}  // namespace
}  // namespace railcosim::outputs
