// Behaviour of the GSM-R / RBC delivery model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <tuple>
#include <vector>

#include "core/random_stream.h"
#include "core/scheduler.h"
#include "net/gsmr_network.h"
#include "net/ideal_network.h"
#include "net/packet_log.h"

namespace railcosim::net {
namespace {

using core::milliseconds;
using core::Time;

struct Received {
  NodeId node;
  std::uint64_t id;
  Time at;
};

// Deterministic GSM-R: 4.8 kbit/s, fixed delays, no impairments.
GsmrConfig deterministic() {
  GsmrConfig c;  // defaults: 4800 bit/s, 6 B framing, 250 ms radio, 10 ms core, 1+500 ms RBC
  return c;
}

Message sample(NodeId from, Time t = Time::zero()) {
  Message m;
  m.kind = MessageKind::state_sample;
  m.source = from;
  m.sampled_at = t;
  return m;
}

TEST(GsmrNetwork, OneMessageArrivesAfterSerializationPropagationAndProcessing) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrNetwork net(s, streams, Topology::star(1), deterministic());
  std::vector<Received> got;
  net.attach(1, [&](const Message& m) { got.push_back({m.destination, m.id, s.now()}); });
  net.broadcast(sample(0));
  s.run();
  ASSERT_EQ(got.size(), 1u);
  // Hand computation: 33 B (ceil((74+114)/8) = 24 + 9 safety) + 6 B framing = 39 B = 312 bit.
  // 312 bit / 4800 bit/s = 65 ms per radio hop. Uplink 65 + 250 + 10, RBC 1 + 500,
  // downlink 65 + 250 + 10: 1151 ms.
  EXPECT_EQ(net.config().sizes.bytes(MessageKind::state_sample), 33u);
  EXPECT_EQ(got[0].at, milliseconds(1151));
  EXPECT_EQ(net.nominal_delay(0, 1, MessageKind::state_sample), milliseconds(1151));
}

TEST(GsmrNetwork, SerializationTimeRoundsToTheNearestNanosecond) {
  EXPECT_EQ(serialization_time(1, 4800), Time::from_ns(1'666'667));  // 1.6666..ms
  EXPECT_EQ(serialization_time(39, 4800), milliseconds(65));
  EXPECT_EQ(serialization_time(1000, 0), Time::zero());
}

TEST(GsmrNetwork, BurstIsDeliveredInFifoOrderAndOverflowIsDroppedWithCauseQueue) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrConfig c = deterministic();
  c.radio_queue_capacity = 3;
  GsmrNetwork net(s, streams, Topology::star(1), c);
  PacketLog log(1);
  net.set_packet_log(&log);
  std::vector<Received> got;
  net.attach(1, [&](const Message& m) { got.push_back({m.destination, m.id, s.now()}); });
  std::vector<std::uint64_t> ids;
  for (int k = 0; k < 6; ++k) ids.push_back(net.broadcast(sample(0)));  // all at t = 0
  s.run();
  // One in transmission + 3 waiting are admitted; the last two overflow the uplink FIFO.
  ASSERT_EQ(got.size(), 4u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].id, ids[k]);
    // Back to back on the uplink (65 ms apart); the downlink then sees them 65 ms apart too.
    EXPECT_EQ(got[k].at, milliseconds(1151 + 65 * static_cast<std::int64_t>(k)));
  }
  EXPECT_EQ(log.total().drops(DropCause::queue), 2u);
  EXPECT_EQ(log.copies()[4].cause, DropCause::queue);
  EXPECT_EQ(log.links()[static_cast<std::size_t>(log.copies()[4].link)], "radio_up:0");
  EXPECT_EQ(log.check(), "");
}

TEST(GsmrNetwork, PacketCrossingADeniedElementIsDroppedWithCauseAttack) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrNetwork net(s, streams, Topology::star(2), deterministic());
  PacketLog log(2);
  net.set_packet_log(&log);
  int delivered = 0;
  net.attach(1, [&](const Message&) { ++delivered; });
  net.attach(2, [&](const Message&) { ++delivered; });
  // Train 2's radio is denied from 0.5 s to 5 s. The leader's uplink (0..325 ms) and the RBC
  // (325..826 ms) are unaffected; the copy to train 2 reaches its downlink at 826 ms, finds the
  // radio denied and is dropped there, at the downlink entry.
  net.schedule_attacks({AttackWindow{AttackTarget::radio(2), milliseconds(500), core::whole_seconds(5)}});
  net.broadcast(sample(0));
  s.run();
  EXPECT_EQ(delivered, 1);
  ASSERT_EQ(log.copies().size(), 2u);
  EXPECT_TRUE(log.copies()[0].delivered);
  EXPECT_EQ(log.copies()[1].cause, DropCause::attack);
  EXPECT_EQ(log.copies()[1].resolved_at, milliseconds(826));
  EXPECT_EQ(log.links()[static_cast<std::size_t>(log.copies()[1].link)], "radio_down:2");
  EXPECT_EQ(log.copies()[1].attack, 0);
  EXPECT_EQ(log.attack_counts(0).drops(DropCause::attack), 1u);
  EXPECT_EQ(log.check(), "");
}

TEST(GsmrNetwork, InFlightMessageIsLostIfItsElementIsDeniedEvenBrieflyDuringTheStage) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrNetwork net(s, streams, Topology::star(1), deterministic());
  PacketLog log(1);
  net.set_packet_log(&log);
  int delivered = 0;
  net.attach(1, [&](const Message&) { ++delivered; });
  // The uplink stage lasts 0..325 ms; the cell is down for 100..110 ms only.
  net.schedule_attacks({AttackWindow{AttackTarget::cell(0), milliseconds(100), milliseconds(110)}});
  net.broadcast(sample(0));
  s.run();
  EXPECT_EQ(delivered, 0);
  EXPECT_EQ(log.copies()[0].cause, DropCause::attack);
  EXPECT_EQ(log.copies()[0].resolved_at, milliseconds(325));  // reported at the stage exit
}

TEST(GsmrNetwork, AttackOnARedundantCellIsMaintenanceAndOnTheOnlyCellIsInterruption) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  // Trains 0..2: cells 0 and 1 both cover the leader and train 1 (redundant); cell 2 alone
  // covers train 2.
  GsmrConfig c = deterministic();
  c.cells = {CellConfig{{0, 1}}, CellConfig{{0, 1}}, CellConfig{{2}}};
  GsmrNetwork net(s, streams, Topology::chain(2), c);
  PacketLog log(2);
  net.set_packet_log(&log);
  int delivered_to_1 = 0;
  net.attach(1, [&](const Message&) { ++delivered_to_1; });
  net.schedule_attacks({
      AttackWindow{AttackTarget::cell(0), core::whole_seconds(1), core::whole_seconds(2)},
      AttackWindow{AttackTarget::cell(2), core::whole_seconds(3), core::whole_seconds(4)},
  });
  // During the attack on cell 0 the leader's message goes up through cell 1 (1.1..1.425 s) and
  // comes down to train 1 through cell 1 (1.926..2.251 s: the cell chosen at the downlink entry,
  // while cell 0 is still denied). Cell 0 carries nothing.
  s.schedule_at(milliseconds(1100), [&] { net.broadcast(sample(0)); });
  s.run_until(milliseconds(1500));
  EXPECT_TRUE(net.reaches_leader(1));
  EXPECT_TRUE(net.reaches_leader(2));
  s.run_until(milliseconds(3500));
  EXPECT_FALSE(net.reaches_leader(2));
  EXPECT_TRUE(net.reaches_leader(1));
  s.run();
  ASSERT_EQ(net.attacks().size(), 2u);
  EXPECT_EQ(net.attacks()[0].classification, AttackClass::maintenance);
  EXPECT_TRUE(net.attacks()[0].cut_off.empty());
  EXPECT_EQ(net.attacks()[1].classification, AttackClass::interruption);
  EXPECT_EQ(net.attacks()[1].cut_off, std::vector<NodeId>{2});
  EXPECT_EQ(log.attacks()[1].classification, AttackClass::interruption);
  EXPECT_TRUE(net.cut_off_followers().empty());
  EXPECT_EQ(delivered_to_1, 1);
  const auto link_index = [&](const std::string& name) {
    const auto it = std::find(log.links().begin(), log.links().end(), name);
    EXPECT_NE(it, log.links().end()) << name;
    return static_cast<std::uint32_t>(it - log.links().begin());
  };
  EXPECT_EQ(log.link_entries(link_index("cell:1")), 2u);  // up and down
  EXPECT_EQ(log.link_passed(link_index("cell:1")), 2u);
  EXPECT_EQ(log.link_entries(link_index("cell:0")), 0u);
  EXPECT_EQ(log.check(), "");
}

TEST(GsmrNetwork, LinkUpFollowsTheDeniedRadiosAndRelaysOfOneLink) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrNetwork net(s, streams, Topology::chain(3), deterministic());
  net.schedule_attacks({
      AttackWindow{AttackTarget::radio(2), core::whole_seconds(1), core::whole_seconds(2)},
      AttackWindow{AttackTarget::relay(2, 3), core::whole_seconds(3), core::whole_seconds(4)},
  });
  EXPECT_TRUE(net.link_up(1, 2));
  EXPECT_TRUE(net.link_up(2, 3));
  EXPECT_FALSE(net.link_up(1, 3));  // train 3 does not listen to train 1 on a chain
  s.run_until(milliseconds(1500));
  EXPECT_FALSE(net.link_up(1, 2));  // train 2's radio is down: nothing in, nothing out
  EXPECT_FALSE(net.link_up(2, 1));
  EXPECT_FALSE(net.link_up(2, 3));
  EXPECT_TRUE(net.link_up(0, 1));
  s.run_until(milliseconds(3500));
  EXPECT_FALSE(net.link_up(2, 3));  // only the relay 2 -> 3
  EXPECT_TRUE(net.link_up(3, 2));
  EXPECT_TRUE(net.link_up(1, 2));
  s.run();
  EXPECT_TRUE(net.link_up(2, 3));
}

TEST(GsmrNetwork, EachAttackIsJudgedByItselfAndReJudgedAtEveryLinkStateChange) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrConfig c = deterministic();
  c.cells = {CellConfig{{0, 1}}, CellConfig{{0, 1}}, CellConfig{{2}}};
  GsmrNetwork net(s, streams, Topology::chain(2), c);
  PacketLog log(2);
  net.set_packet_log(&log);
  AttackWindow failure{AttackTarget::cell(1), core::whole_seconds(6), core::whole_seconds(8)};
  failure.failure = true;  // a scheduled outage of the redundant cell: the baseline
  net.schedule_attacks({
      // Overlapping: train 2's radio is denied, then its only cell is attacked too.
      AttackWindow{AttackTarget::radio(2), core::whole_seconds(1), core::whole_seconds(5)},
      AttackWindow{AttackTarget::cell(2), core::whole_seconds(2), core::whole_seconds(4)},
      failure,
      // Cell 0 is redundant (cell 1) except while cell 1 has failed: 7..8 s.
      AttackWindow{AttackTarget::cell(0), core::whole_seconds(7), core::whole_seconds(10)},
  });
  s.run_until(milliseconds(7500));
  EXPECT_FALSE(net.reaches_leader(1));
  EXPECT_EQ(net.attacks()[3].classification, AttackClass::interruption);  // already, mid-interval
  s.run_until(milliseconds(8500));
  EXPECT_TRUE(net.reaches_leader(1));
  EXPECT_TRUE(net.reaches_leader(2));
  s.run();
  using CutOff = AttackRow::CutOff;
  const auto& a = net.attacks();
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a[0].classification, AttackClass::interruption);
  EXPECT_EQ(a[0].cut_off_intervals, (std::vector<CutOff>{{2, core::whole_seconds(1), core::whole_seconds(5)}}));
  // The attack on the only cell of train 2 cuts it off by itself, although the radio attack
  // already had: interruption (was: maintenance with an empty list, judged at the onset only).
  EXPECT_EQ(a[1].classification, AttackClass::interruption);
  EXPECT_EQ(a[1].cut_off, std::vector<NodeId>{2});
  EXPECT_EQ(a[1].cut_off_intervals, (std::vector<CutOff>{{2, core::whole_seconds(2), core::whole_seconds(4)}}));
  // The failure of the redundant cell cuts nobody off by itself.
  EXPECT_EQ(a[2].classification, AttackClass::maintenance);
  EXPECT_TRUE(a[2].cut_off_intervals.empty());
  // The attack on cell 0 cuts trains 1 and 2 off while cell 1 has failed, and no longer once the
  // failure ends (re-judged at the end of another window).
  EXPECT_EQ(a[3].classification, AttackClass::interruption);
  EXPECT_EQ(a[3].cut_off, (std::vector<NodeId>{1, 2}));
  EXPECT_EQ(a[3].cut_off_intervals,
            (std::vector<CutOff>{{1, core::whole_seconds(7), core::whole_seconds(8)},
                                 {2, core::whole_seconds(7), core::whole_seconds(8)}}));
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(log.attacks()[k].classification, a[k].classification) << k;
    EXPECT_EQ(log.attacks()[k].cut_off_intervals, a[k].cut_off_intervals) << k;
  }
}

TEST(GsmrNetwork, TwoAttacksOnTheTwoCellsOfATrainAreEachMaintenanceButCutItOff) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrConfig c = deterministic();
  c.cells = {CellConfig{{0, 1}}, CellConfig{{0, 1}}};
  GsmrNetwork net(s, streams, Topology::star(1), c);
  net.schedule_attacks({
      AttackWindow{AttackTarget::cell(0), core::whole_seconds(1), core::whole_seconds(3)},
      AttackWindow{AttackTarget::cell(1), core::whole_seconds(2), core::whole_seconds(4)},
  });
  s.run_until(milliseconds(2500));
  EXPECT_FALSE(net.reaches_leader(1));  // ground truth: both cells down
  s.run();
  EXPECT_EQ(net.attacks()[0].classification, AttackClass::maintenance);
  EXPECT_EQ(net.attacks()[1].classification, AttackClass::maintenance);
}

TEST(GsmrNetwork, CutOffUpstreamTrainDisconnectsEveryTrainBehindIt) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrNetwork net(s, streams, Topology::chain(3), deterministic());
  net.schedule_attacks({AttackWindow{AttackTarget::relay(0, 1), Time::zero(), core::whole_seconds(1)}});
  s.run_until(milliseconds(1));
  EXPECT_EQ(net.cut_off_followers(), (std::vector<NodeId>{1, 2, 3}));
  EXPECT_EQ(net.attacks()[0].classification, AttackClass::interruption);
}

TEST(GsmrNetwork, SecondCoreLinkKeepsTrainsConnectedAndCarriesTraffic) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrConfig c = deterministic();
  c.core_links = {CoreLinkConfig{0}, CoreLinkConfig{0}};
  GsmrNetwork net(s, streams, Topology::star(1), c);
  int delivered = 0;
  net.attach(1, [&](const Message&) { ++delivered; });
  net.schedule_attacks({AttackWindow{AttackTarget::core_link(0), Time::zero(), core::whole_seconds(10)}});
  s.schedule_at(milliseconds(1), [&] { net.broadcast(sample(0)); });
  s.run();
  EXPECT_EQ(delivered, 1);
  EXPECT_EQ(net.attacks()[0].classification, AttackClass::maintenance);
}

TEST(GsmrNetwork, IdealConfigurationReproducesIdealNetworkEventForEvent) {
  auto run = [](bool gsmr) {
    core::Scheduler s;
    core::RandomStreams streams(7);
    Topology topo = Topology::chain(3);
    IdealNetwork ideal(s, topo);
    GsmrNetwork real(s, streams, topo, GsmrConfig::ideal());
    DeliveryModel& net = gsmr ? static_cast<DeliveryModel&>(real) : ideal;
    std::vector<std::pair<std::uint64_t, std::int64_t>> trace;
    for (NodeId n = 0; n <= 3; ++n) {
      net.attach(n, [&trace, &s, n](const Message& m) {
        trace.emplace_back(m.id * 10 + n, s.now().ns());
      });
    }
    for (int k = 0; k < 20; ++k) {
      s.schedule_at(milliseconds(k * 7), [&net, k] {
        Message m;
        m.source = static_cast<NodeId>(k % 4);
        net.broadcast(m);
        m.source = static_cast<NodeId>((k + 1) % 4);
        net.broadcast(m);
      });
    }
    s.run();
    return trace;
  };
  const auto a = run(false);
  const auto b = run(true);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(GsmrNetwork, JammingRaisesLossWithoutCuttingTheTrain) {
  core::Scheduler s;
  core::RandomStreams streams(3);
  GsmrNetwork net(s, streams, Topology::star(1), GsmrConfig::ideal());
  PacketLog log(1);
  net.set_packet_log(&log);
  net.schedule_attacks({jamming(AttackTarget::cell(0), Time::zero(), core::whole_seconds(100), 0.5)});
  for (int k = 0; k < 2000; ++k) {
    s.schedule_at(milliseconds(10 * k + 1), [&] { net.broadcast(sample(0)); });
  }
  s.run();
  EXPECT_TRUE(net.reaches_leader(1));
  EXPECT_EQ(net.attacks()[0].classification, AttackClass::jamming);
  // Each copy crosses the cell twice (up and down): loss = 1 - 0.5^2 = 0.75; sd ~ 0.01.
  const double loss = static_cast<double>(log.total().drops(DropCause::loss)) / 2000.0;
  EXPECT_NEAR(loss, 0.75, 0.04);
  // Every jamming loss is charged to the jamming interval.
  EXPECT_EQ(log.attack_counts(0).drops(DropCause::loss), log.total().drops(DropCause::loss));
  EXPECT_EQ(log.attack_counts(0).dropped_total(), log.total().drops(DropCause::loss));
  EXPECT_EQ(log.check(), "");
}

TEST(GsmrNetwork, JammingLossesAreChargedToTheirOwnIntervalIncludingARelay) {
  core::Scheduler s;
  core::RandomStreams streams(4);
  GsmrNetwork net(s, streams, Topology::star(2), GsmrConfig::ideal());
  PacketLog log(2);
  net.set_packet_log(&log);
  net.schedule_attacks({jamming(AttackTarget::cell(0), Time::zero(), core::whole_seconds(10), 0.3),
                        jamming(AttackTarget::relay(0, 2), core::whole_seconds(10),
                                core::whole_seconds(20), 0.5)});
  for (int k = 0; k < 2000; ++k) {
    s.schedule_at(milliseconds(10 * k + 1), [&] { net.broadcast(sample(0)); });
  }
  s.run();
  std::uint64_t by_attack[2] = {0, 0};
  for (const CopyRow& r : log.copies()) {
    if (r.resolved && !r.delivered) {
      EXPECT_EQ(r.cause, DropCause::loss);
      ASSERT_GE(r.attack, 0);
      ++by_attack[r.attack];
    }
  }
  EXPECT_EQ(log.attack_counts(0).drops(DropCause::loss), by_attack[0]);
  EXPECT_EQ(log.attack_counts(1).drops(DropCause::loss), by_attack[1]);
  // 1000 broadcasts x 2 copies in each window. Cell: the uplink loss drops both copies
  // (1 - 0.7 = 0.3 of the broadcasts), the downlink one copy: 2000 x (1 - 0.7^2) = 1020 expected.
  // Relay 0 -> 2: 1000 x 0.5 = 500 expected. Bounds 4.5 SD: per broadcast X = 2U + (1-U)(D1+D2)
  // has variance 0.7056, so SD = sqrt(705.6) = 26.6; binomial SD sqrt(250) = 15.8.
  EXPECT_NEAR(static_cast<double>(by_attack[0]), 1020.0, 120.0);
  EXPECT_NEAR(static_cast<double>(by_attack[1]), 500.0, 72.0);
  EXPECT_EQ(log.check(), "");
}

TEST(GsmrNetwork, JammingHitsAMessageWhoseStageOverlapsTheWindowNotOnlyOneEnteringDuringIt) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrNetwork net(s, streams, Topology::star(1), deterministic());
  PacketLog log(1);
  net.set_packet_log(&log);
  // The uplink stage lasts 0..325 ms; the cell is jammed for 100..110 ms only, p = 0.999.
  net.schedule_attacks({jamming(AttackTarget::cell(0), milliseconds(100), milliseconds(110), 0.999)});
  net.broadcast(sample(0));
  s.run();
  ASSERT_EQ(log.copies().size(), 1u);
  EXPECT_EQ(log.copies()[0].cause, DropCause::loss);
  EXPECT_EQ(log.copies()[0].attack, 0);
  EXPECT_EQ(log.copies()[0].resolved_at, milliseconds(325));
  EXPECT_EQ(log.links()[static_cast<std::size_t>(log.copies()[0].link)], "cell:0");
  EXPECT_EQ(log.check(), "");
}

TEST(GsmrNetwork, RealisticOneWayDelayOfA30ByteBlockMeetsSubset093) {
  // SUBSET-093 via [N2]: a 30-byte user data block crosses the radio one way in <= 0.5 s for
  // 99 %. Measured through the model: the leader's uplink uses GsmrConfig::realistic(); the
  // downlink is made deterministic, so one-way = latency - RBC - nominal downlink hop.
  core::Scheduler s;
  core::RandomStreams streams(2024);
  GsmrConfig c = GsmrConfig::realistic();
  c.downlink = ChannelConfig{};
  GsmrNetwork net(s, streams, Topology::star(1), c);
  const std::uint64_t bytes = 30 + c.framing_overhead_bytes;
  const Time downlink = serialization_time(bytes, c.radio_rate_bps) + c.radio_delay + c.core_latency;
  const Time rest = c.rbc_service + c.rbc_processing + downlink;
  std::vector<double> one_way;
  net.attach(1, [&](const Message& m) { one_way.push_back((s.now() - m.sent_at - rest).seconds()); });
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    s.schedule_at(core::whole_seconds(2 * k), [&] {
      Message m = sample(0);
      m.size_bytes = 30;
      net.broadcast(m);
    });
  }
  s.run();
  // Interference periods lose a few blocks; delay is measured over delivered ones.
  ASSERT_GT(one_way.size(), static_cast<std::size_t>(0.99 * n));
  std::sort(one_way.begin(), one_way.end());
  const double p99 = one_way[static_cast<std::size_t>(0.99 * static_cast<double>(one_way.size()))];
  std::printf("one-way 30-byte block: min %.4f s, p99 %.4f s, max %.4f s over %zu blocks\n",
              one_way.front(), p99, one_way.back(), one_way.size());
  EXPECT_NEAR(one_way.front(), 0.320, 1e-6);  // 60 ms serialization + 250 ms + 10 ms
  // Model: 0.320 + Exp(35 ms): p99 = 0.320 + 0.035 ln 100 = 0.4812 s (sample SD ~ 1 ms).
  EXPECT_LE(p99, 0.5);
}

TEST(GsmrNetwork, CountersAddUpPerCauseUnderAttacksLossAndQueueing) {
  core::Scheduler s;
  core::RandomStreams streams(11);
  GsmrConfig c = GsmrConfig::realistic();
  c.radio_queue_capacity = 2;
  c.uplink.bernoulli_loss = 0.05;
  c.cells = GsmrConfig::interleaved_cells(4);
  GsmrNetwork net(s, streams, Topology::chain(3), c);
  PacketLog log(3);
  net.set_packet_log(&log);
  core::RandomStream attack_stream = streams.stream("test/attacks");
  net.schedule_attacks(poisson_attack(AttackTarget::radio(2), 0.05, 3.0, core::whole_seconds(200),
                                      attack_stream));
  net.schedule_attacks(periodic_attack(AttackTarget::cell(1), core::whole_seconds(5),
                                       core::whole_seconds(30), core::whole_seconds(4),
                                       core::whole_seconds(200)));
  core::RandomStream trig = streams.stream("test/trigger");
  for (int k = 0; k < 2000; ++k) {
    const Time t = milliseconds(100 * k);
    s.schedule_at(t, [&, t] {
      for (NodeId i = 0; i <= 3; ++i) {
        const bool send = trig.bernoulli(0.3);
        std::uint64_t id = 0;
        if (send) id = net.broadcast(sample(i, t));
        log.record_sample(t, i, MessageKind::state_sample, send, id);
      }
    });
  }
  s.run_until(core::whole_seconds(150));  // stop while some copies are still in flight
  EXPECT_EQ(log.check(), "");
  s.run();
  EXPECT_EQ(log.check(), "");
  const Counts total = log.total();
  EXPECT_EQ(total.in_flight, 0u);
  EXPECT_EQ(total.copies, total.delivered + total.drops(DropCause::attack) +
                              total.drops(DropCause::loss) + total.drops(DropCause::queue));
  EXPECT_GT(total.drops(DropCause::attack), 0u);
  EXPECT_GT(total.drops(DropCause::loss), 0u);
  EXPECT_GT(total.drops(DropCause::queue), 0u);
  Counts by_train;
  for (NodeId i = 0; i <= 3; ++i) by_train += log.train(i);
  EXPECT_EQ(by_train.copies, total.copies);
  EXPECT_EQ(by_train.delivered, total.delivered);
  // Per link, per copy: entered = passed + dropped (by cause). Every copy enters its source's
  // uplink once; every drop happens on some link.
  std::uint64_t uplink_entries = 0;
  Counts link_drops;
  for (std::uint32_t l = 0; l < log.links().size(); ++l) {
    const Counts& k = log.link(l);
    EXPECT_EQ(k.copies, k.delivered + k.drops(DropCause::attack) + k.drops(DropCause::loss) +
                            k.drops(DropCause::queue))
        << log.links()[l];
    EXPECT_EQ(k.in_flight, 0u) << log.links()[l];
    if (log.links()[l].rfind("radio_up:", 0) == 0) uplink_entries += log.link_entries(l);
    link_drops += k;
  }
  EXPECT_EQ(uplink_entries, total.copies);
  EXPECT_EQ(link_drops.dropped, total.dropped);
  std::ostringstream csv;
  log.write_copies_csv(csv);
  log.write_summary_csv(csv);
  log.write_attacks_csv(csv);
  log.write_samples_csv(csv);
  EXPECT_NE(csv.str().find("delivered"), std::string::npos);
}

TEST(GsmrNetwork, InconsistentLayoutIsRejectedWithAMessageNamingTheTrain) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrConfig c = deterministic();
  c.cells = {CellConfig{{0, 1}}};
  try {
    GsmrNetwork net(s, streams, Topology::star(2), c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "gsmr: no cell covers train 2; every train needs at least one cell");
  }
}

}  // namespace
// Issue 12 (scale): radio links without a rate limit, unlimited and with an ideal channel keep
// no FIFO: every copy, also of a burst, arrives radio_delay after it was offered, as a FIFO of
// that kind would deliver it.
TEST(GsmrNetwork, UnlimitedRadioWithoutFifoDeliversABurstAfterTheFixedDelays) {
  GsmrConfig c = GsmrConfig::ideal();
  c.radio_delay = milliseconds(250);
  c.core_latency = milliseconds(10);
  c.rbc_processing = milliseconds(500);
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrNetwork net(s, streams, Topology::star(2), c);
  PacketLog log(2);
  net.set_packet_log(&log);
  std::vector<Received> got;
  for (NodeId n : {NodeId{1}, NodeId{2}}) {
    net.attach(n, [&, n](const Message& m) { got.push_back({n, m.id, s.now()}); });
  }
  for (int k = 0; k < 3; ++k) net.broadcast(sample(0));  // a burst at t = 0
  s.schedule_at(milliseconds(100), [&] { net.broadcast(sample(0)); }, "later");
  s.run();
  ASSERT_EQ(got.size(), 8u);
  for (const Received& r : got) {
    EXPECT_EQ(r.at, (r.id == 4 ? milliseconds(100) : Time::zero()) + milliseconds(2 * 260 + 500)) << r.id;
  }
  EXPECT_EQ(net.nominal_delay(0, 1, MessageKind::state_sample), milliseconds(1020));
  EXPECT_EQ(log.total().delivered, 8u);
  EXPECT_EQ(log.check(), "");
}

// A train's covering cells, kept inline up to two and on the heap beyond, read back in order.
TEST(GsmrNetwork, CellsOfATrainReadBackInOrderForOneTwoAndMoreCells) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrConfig c = deterministic();
  c.cells = {CellConfig{{0, 1, 2}}, CellConfig{{1, 2}}, CellConfig{{2}}, CellConfig{{2}}};
  GsmrNetwork net(s, streams, Topology::chain(2), c);
  EXPECT_EQ(std::vector<std::uint32_t>(net.cells_of(0).begin(), net.cells_of(0).end()), (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(std::vector<std::uint32_t>(net.cells_of(1).begin(), net.cells_of(1).end()), (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(std::vector<std::uint32_t>(net.cells_of(2).begin(), net.cells_of(2).end()),
            (std::vector<std::uint32_t>{0, 1, 2, 3}));
  net.serve(2, {3});
  EXPECT_EQ(std::vector<std::uint32_t>(net.cells_of(2).begin(), net.cells_of(2).end()), (std::vector<std::uint32_t>{3}));
  net.serve(1, {3, 2, 1});
  EXPECT_EQ(std::vector<std::uint32_t>(net.cells_of(1).begin(), net.cells_of(1).end()),
            (std::vector<std::uint32_t>{3, 2, 1}));
  // Denying cell 3 cuts train 2 off (its only cell) but not train 1, which still has 2 and 1.
  net.schedule_attacks({AttackWindow{AttackTarget::cell(3), milliseconds(10), milliseconds(20)}});
  s.run_until(milliseconds(15));
  EXPECT_TRUE(net.reaches_leader(1));
  EXPECT_FALSE(net.reaches_leader(2));
}

// A section attack on a line of many cells: one window per cell, all at once, and only cell 0
// covers a train. A window on a cell no train uses cuts nobody off (GsmrNetwork::reclassify), so
// each link-state change searches for the baseline and the one used cell at most: the searches
// grow with the windows, not with their square (was: every onset searched once per active
// window, ~windows^2 / 2 in all).
TEST(GsmrNetwork, SectionAttackOnCellsNoTrainUsesCostsSearchesLinearInTheWindows) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  constexpr std::size_t kCells = 2000;
  GsmrConfig c = deterministic();
  c.cells.assign(kCells, CellConfig{});
  c.cells[0].covers = {0, 1, 2};
  GsmrNetwork net(s, streams, Topology::chain(2), c);
  std::vector<AttackWindow> windows;
  for (std::uint32_t k = kCells; k-- > 0;) {  // cell 0 last: every other window is active then
    windows.push_back(AttackWindow{AttackTarget::cell(k), core::whole_seconds(1), core::whole_seconds(2)});
  }
  net.schedule_attacks(windows);
  s.run_until(milliseconds(1500));
  EXPECT_FALSE(net.reaches_leader(1));
  EXPECT_FALSE(net.reaches_leader(2));
  s.run();
  const std::size_t changes = 2 * kCells;  // an onset and an end per window
  EXPECT_LE(net.reach_searches(), 2 * changes + 2) << "searches per link-state change must stay O(1)";
  const auto& a = net.attacks();
  ASSERT_EQ(a.size(), kCells);
  using CutOff = AttackRow::CutOff;
  EXPECT_EQ(a.back().target, "cell:0");
  EXPECT_EQ(a.back().classification, AttackClass::interruption);
  EXPECT_EQ(a.back().cut_off, (std::vector<NodeId>{1, 2}));
  EXPECT_EQ(a.back().cut_off_intervals,
            (std::vector<CutOff>{{1, core::whole_seconds(1), core::whole_seconds(2)},
                                 {2, core::whole_seconds(1), core::whole_seconds(2)}}));
  for (std::size_t k = 0; k + 1 < kCells; ++k) {
    EXPECT_EQ(a[k].classification, AttackClass::maintenance) << a[k].target;
    EXPECT_TRUE(a[k].cut_off_intervals.empty()) << a[k].target;
  }
}

// The shortcut's edge cases: a window on a cell no train uses starts to cut a train off when the
// train moves into that cell alone (serve), and stops when it leaves; a window on the same cell
// with a failure window alongside is judged against the failure's baseline.
TEST(GsmrNetwork, WindowOnACellNoTrainUsesCutsOffATrainOnceItMovesIntoIt) {
  core::Scheduler s;
  core::RandomStreams streams(1);
  GsmrConfig c = deterministic();
  c.cells = {CellConfig{{0, 1, 2}}, CellConfig{{2}}, CellConfig{}, CellConfig{}};
  GsmrNetwork net(s, streams, Topology::chain(2), c);
  AttackWindow failure{AttackTarget::cell(1), core::whole_seconds(5), core::whole_seconds(9)};
  failure.failure = true;
  net.schedule_attacks({
      AttackWindow{AttackTarget::cell(2), core::whole_seconds(1), core::whole_seconds(10)},
      AttackWindow{AttackTarget::cell(3), core::whole_seconds(1), core::whole_seconds(10)},
      failure,
      AttackWindow{AttackTarget::cell(1), core::whole_seconds(6), core::whole_seconds(7)},
  });
  s.schedule_at(core::whole_seconds(2), [&] { net.serve(2, {2}); });     // into denied cell 2 alone
  s.schedule_at(core::whole_seconds(3), [&] { net.serve(2, {0}); });     // back to cell 0
  s.schedule_at(core::whole_seconds(4), [&] { net.serve(2, {1, 3}); });  // cell 1, and denied 3
  s.run();
  using CutOff = AttackRow::CutOff;
  const auto& a = net.attacks();
  EXPECT_EQ(a[0].cut_off_intervals, (std::vector<CutOff>{{2, core::whole_seconds(2), core::whole_seconds(3)}}));
  EXPECT_EQ(a[0].classification, AttackClass::interruption);
  // Cell 3 cuts train 2 off while cell 1, its other cell, has failed (5..9 s).
  EXPECT_EQ(a[1].cut_off_intervals, (std::vector<CutOff>{{2, core::whole_seconds(5), core::whole_seconds(9)}}));
  // The failure of cell 1 cuts nobody off by itself (cell 3 is attacked, not failed: not in the
  // baseline), and the attack on cell 1 during the failure neither: the baseline lacks cell 1.
  EXPECT_TRUE(a[2].cut_off_intervals.empty());
  EXPECT_EQ(a[3].classification, AttackClass::maintenance);
  EXPECT_TRUE(a[3].cut_off_intervals.empty());
}

// The classification rule (net/gsmr_network.h, CLASSIFICATION) evaluated literally: every active
// denial window re-judged at every link-state change with its own searches. What GsmrNetwork's
// shortcuts (only windows on used elements, shared searches) must reproduce exactly.
class ReferenceJudge {
 public:
  using Key = std::tuple<int, std::uint32_t, std::uint32_t>;
  static Key key(const AttackTarget& t) { return {static_cast<int>(t.kind), t.a, t.b}; }

  ReferenceJudge(const Topology& topology, std::vector<std::vector<std::uint32_t>> cells_of,
                 std::vector<std::uint32_t> rbc_of, std::vector<std::vector<std::uint32_t>> core_of,
                 std::vector<AttackWindow> windows)
      : topology_(topology), cells_of_(std::move(cells_of)), rbc_of_(std::move(rbc_of)),
        core_of_(std::move(core_of)), windows_(std::move(windows)), rows_(windows_.size()),
        cutting_(windows_.size(), std::vector<bool>(nodes(), false)),
        since_(windows_.size(), std::vector<Time>(nodes())) {}

  std::size_t nodes() const { return cells_of_.size(); }
  void onset(std::size_t a, Time now) {
    ++denied_[key(windows_[a].target)];
    if (windows_[a].failure) ++failed_[key(windows_[a].target)];
    active_.push_back(a);
    judge_all(now);
  }
  void finish(std::size_t a, Time now) {
    --denied_[key(windows_[a].target)];
    if (windows_[a].failure) --failed_[key(windows_[a].target)];
    for (std::size_t i = 1; i < nodes(); ++i) close(a, i, now);
    active_.erase(std::find(active_.begin(), active_.end(), a));
    judge_all(now);
  }
  void serve(NodeId n, std::vector<std::uint32_t> cells, Time now) {
    cells_of_[n] = std::move(cells);
    if (!active_.empty()) judge_all(now);
  }
  void set_rbc(NodeId n, std::uint32_t r, Time now) {
    rbc_of_[n] = r;
    if (!active_.empty()) judge_all(now);
  }
  const std::vector<AttackRow::CutOff>& intervals(std::size_t a) const { return rows_[a]; }

 private:
  template <class Down>
  std::vector<bool> reach(const Down& down) const {
    std::vector<bool> ok(nodes(), false);
    for (std::size_t n = 0; n < nodes(); ++n) {
      const std::uint32_t r = rbc_of_[n];
      const bool cell = std::any_of(cells_of_[n].begin(), cells_of_[n].end(),
                                    [&](std::uint32_t c) { return !down(key(AttackTarget::cell(c))); });
      const bool core = std::any_of(core_of_[r].begin(), core_of_[r].end(),
                                    [&](std::uint32_t k) { return !down(key(AttackTarget::core_link(k))); });
      ok[n] = !down(key(AttackTarget::radio(static_cast<NodeId>(n)))) && cell && core &&
              !down(key(AttackTarget::rbc(r)));
    }
    std::vector<bool> reached(nodes(), false);
    std::vector<NodeId> frontier;
    if (ok[0]) {
      reached[0] = true;
      frontier.push_back(0);
    }
    while (!frontier.empty()) {
      const NodeId j = frontier.back();
      frontier.pop_back();
      for (NodeId i : topology_.listeners(j)) {
        if (!reached[i] && ok[i] && !down(key(AttackTarget::relay(j, i)))) {
          reached[i] = true;
          frontier.push_back(i);
        }
      }
    }
    return reached;
  }
  int count(const std::map<Key, int>& m, const Key& k) const {
    const auto it = m.find(k);
    return it == m.end() ? 0 : it->second;
  }
  void judge_all(Time now) {
    for (std::size_t a : active_) {
      const Key e = key(windows_[a].target);
      const bool f = windows_[a].failure;
      const auto without = reach([&](const Key& k) { return count(failed_, k) - (f && k == e) > 0; });
      const auto with = reach([&](const Key& k) { return count(failed_, k) - (f && k == e) > 0 || k == e; });
      for (std::size_t i = 1; i < nodes(); ++i) {
        const bool cut = without[i] && !with[i];
        if (cut == cutting_[a][i]) continue;
        if (cut) {
          cutting_[a][i] = true;
          since_[a][i] = now;
        } else {
          close(a, i, now);
        }
      }
    }
  }
  void close(std::size_t a, std::size_t i, Time now) {
    if (!cutting_[a][i]) return;
    cutting_[a][i] = false;
    if (since_[a][i] < now) rows_[a].push_back({static_cast<NodeId>(i), since_[a][i], now});
  }

  const Topology& topology_;
  std::vector<std::vector<std::uint32_t>> cells_of_;
  std::vector<std::uint32_t> rbc_of_;
  std::vector<std::vector<std::uint32_t>> core_of_;
  std::vector<AttackWindow> windows_;
  std::vector<std::vector<AttackRow::CutOff>> rows_;
  std::vector<std::vector<bool>> cutting_;
  std::vector<std::vector<Time>> since_;
  std::map<Key, int> denied_, failed_;
  std::vector<std::size_t> active_;
};

// Random layouts (cells covering one, two or no train; two RBCs, one with a redundant core link),
// windows on every kind of element (some on the same element, failures among them, a relay that
// is no edge) and trains moving between cells and RBCs: the judgements, cut-off intervals and
// classifications equal the literal rule's, seed for seed.
TEST(GsmrNetwork, ClassificationEqualsTheLiteralRuleOnRandomLayoutsWindowsAndMoves) {
  constexpr std::size_t kFollowers = 5, kNodes = kFollowers + 1, kCells = 9;
  std::size_t intervals = 0, interruptions = 0, of_failures = 0;  // what the seeds exercised
  for (std::uint32_t seed = 1; seed <= 150; ++seed) {
    std::mt19937 rng(seed);
    const auto pick = [&rng](std::size_t n) { return static_cast<std::uint32_t>(rng() % n); };
    const auto random_cells = [&] {
      std::vector<std::uint32_t> cells{pick(kCells)};
      if (pick(2) == 0 && cells[0] + 1 < kCells) cells.push_back(cells[0] + 1);
      return cells;
    };
    const Topology topology = Topology::chain(kFollowers);
    std::vector<std::vector<std::uint32_t>> cells_of(kNodes);
    GsmrConfig c = deterministic();
    c.cells.assign(kCells, CellConfig{});
    for (std::size_t n = 0; n < kNodes; ++n) {
      cells_of[n] = random_cells();
      for (std::uint32_t cell : cells_of[n]) c.cells[cell].covers.push_back(static_cast<NodeId>(n));
    }
    c.core_links = {CoreLinkConfig{0}, CoreLinkConfig{0}, CoreLinkConfig{1}};
    c.rbc_count = 2;
    c.rbc_of.resize(kNodes);
    for (auto& r : c.rbc_of) r = pick(2);
    const std::vector<std::uint32_t> rbc_of = c.rbc_of;
    // Distinct instants (ms) for every change, so no two changes share an instant.
    std::vector<int> instants(19999);
    std::iota(instants.begin(), instants.end(), 1);
    std::shuffle(instants.begin(), instants.end(), rng);
    std::size_t next = 0;
    std::vector<AttackWindow> windows;
    for (int k = 0; k < 40; ++k) {
      AttackTarget t;
      switch (pick(6)) {
        case 0: t = AttackTarget::radio(pick(kNodes)); break;
        case 1: case 2: t = AttackTarget::cell(pick(4) == 0 ? 0 : pick(kCells)); break;
        case 3: t = AttackTarget::core_link(pick(3)); break;
        case 4: t = AttackTarget::rbc(pick(2)); break;
        default: {
          const NodeId j = pick(kNodes);
          const auto listeners = topology.listeners(j);
          t = listeners.empty() || pick(5) == 0 ? AttackTarget::relay(0, kFollowers)
                                                : AttackTarget::relay(j, listeners[pick(listeners.size())]);
        }
      }
      int a = instants[next++], b = instants[next++];
      if (a > b) std::swap(a, b);
      AttackWindow w{t, milliseconds(a), milliseconds(b)};
      w.failure = pick(4) == 0;
      windows.push_back(w);
    }
    struct Move {
      int at;
      NodeId node;
      std::vector<std::uint32_t> cells;  // empty: a change of RBC
      std::uint32_t rbc;
    };
    std::vector<Move> moves;
    for (int k = 0; k < 15; ++k) moves.push_back({instants[next++], pick(kNodes), pick(3) == 0 ? std::vector<std::uint32_t>{} : random_cells(), pick(2)});

    core::Scheduler s;
    core::RandomStreams streams(seed);
    GsmrNetwork net(s, streams, topology, c);
    PacketLog log(kFollowers);
    net.set_packet_log(&log);
    net.schedule_attacks(windows);
    ReferenceJudge ref(topology, cells_of, rbc_of, {{0, 1}, {2}}, windows);
    struct Change {
      int at;
      std::function<void()> apply;
    };
    std::vector<Change> changes;
    for (std::size_t a = 0; a < windows.size(); ++a) {
      changes.push_back({static_cast<int>(windows[a].start.ns() / 1000000), [&ref, &windows, a] { ref.onset(a, windows[a].start); }});
      changes.push_back({static_cast<int>(windows[a].end.ns() / 1000000), [&ref, &windows, a] { ref.finish(a, windows[a].end); }});
    }
    for (const Move& m : moves) {
      s.schedule_at(milliseconds(m.at), [&net, m] {
        if (m.cells.empty()) net.set_rbc(m.node, m.rbc); else net.serve(m.node, m.cells);
      }, "move", core::Phase::link_state);
      changes.push_back({m.at, [&ref, m] {
        if (m.cells.empty()) ref.set_rbc(m.node, m.rbc, milliseconds(m.at)); else ref.serve(m.node, m.cells, milliseconds(m.at));
      }});
    }
    std::sort(changes.begin(), changes.end(), [](const Change& x, const Change& y) { return x.at < y.at; });
    for (const Change& ch : changes) ch.apply();
    s.run();
    for (std::size_t a = 0; a < windows.size(); ++a) {
      const AttackRow& row = net.attacks()[a];
      ASSERT_EQ(row.cut_off_intervals, ref.intervals(a)) << "seed " << seed << ", window " << a << " " << row.target;
      std::vector<NodeId> cut;
      for (const auto& i : ref.intervals(a)) cut.push_back(i.follower);
      std::sort(cut.begin(), cut.end());
      cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
      ASSERT_EQ(row.cut_off, cut) << "seed " << seed << ", window " << a;
      EXPECT_EQ(row.classification, cut.empty() ? AttackClass::maintenance : AttackClass::interruption);
      EXPECT_EQ(log.attacks()[a].cut_off_intervals, row.cut_off_intervals);
      intervals += row.cut_off_intervals.size();
      interruptions += !cut.empty();
      of_failures += !cut.empty() && windows[a].failure;
    }
  }
  // The seeds do exercise the rule (8421 intervals, 2069 interruptions, 525 of them failures).
  EXPECT_GT(intervals, 4000u);
  EXPECT_GT(interruptions, 1000u);
  EXPECT_GT(of_failures, 200u);
}

}  // namespace railcosim::net
