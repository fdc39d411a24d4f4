// The delivery models on fleets far beyond the paper's three trains: 10^4 followers in a chain,
// built in O(N + E), delivering to exactly the listeners and tracking reachability under denials.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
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

constexpr std::size_t kFollowers = 10'000;

Message sample(NodeId from) {
  Message m;
  m.kind = MessageKind::state_sample;
  m.source = from;
  return m;
}

// Counts deliveries per node on any DeliveryModel.
struct Tally {
  std::vector<int> per_node;
  std::vector<Time> last_at;
  template <class Network>
  Tally(Network& net, core::Scheduler& s) : per_node(kFollowers + 1, 0), last_at(kFollowers + 1) {
    for (NodeId n = 0; n <= kFollowers; ++n) {
      net.attach(n, [this, &s, n](const Message& m) {
        EXPECT_EQ(m.destination, n);
        ++per_node[n];
        last_at[n] = s.now();
      });
    }
  }
  std::vector<NodeId> receivers() const {
    std::vector<NodeId> out;
    for (NodeId n = 0; n <= kFollowers; ++n) {
      if (per_node[n] > 0) out.push_back(n);
    }
    return out;
  }
  void clear() { std::fill(per_node.begin(), per_node.end(), 0); }
};

TEST(SparseNetwork, IdealGsmrOnATenThousandFollowerChainDeliversToExactlyTheListeners) {
  core::Scheduler s;
  core::RandomStreams streams(7);
  GsmrNetwork net(s, streams, Topology::chain(kFollowers), GsmrConfig::ideal());
  Tally tally(net, s);
  for (NodeId source : {NodeId{0}, NodeId{1}, NodeId{5000}, NodeId{kFollowers}}) {
    tally.clear();
    net.broadcast(sample(source));
    s.run();
    const std::vector<NodeId> listeners = net.topology().listeners_of(source);
    EXPECT_EQ(tally.receivers(), listeners) << "from " << source;
    for (NodeId n : listeners) {
      EXPECT_EQ(tally.per_node[n], 1) << n;
      EXPECT_EQ(tally.last_at[n], s.now()) << n;  // instant: nothing else is pending
    }
  }
  EXPECT_EQ(net.cut_off_followers(), std::vector<NodeId>{});
  EXPECT_TRUE(net.reaches_leader(kFollowers));
}

TEST(SparseNetwork, IdealNetworkOnATenThousandFollowerChainDeliversToExactlyTheListeners) {
  core::Scheduler s;
  IdealNetwork net(s, Topology::chain(kFollowers));
  Tally tally(net, s);
  net.broadcast(sample(4321));
  s.run();
  EXPECT_EQ(tally.receivers(), (std::vector<NodeId>{4320, 4322}));
  EXPECT_EQ(tally.per_node[4320], 1);
  EXPECT_EQ(tally.per_node[4322], 1);
}

TEST(SparseNetwork, RealisticGsmrOnATenThousandFollowerChainSendsOneCopyPerListener) {
  core::Scheduler s;
  core::RandomStreams streams(7);
  GsmrConfig c = GsmrConfig::realistic();
  c.cells = GsmrConfig::interleaved_cells(kFollowers + 1);
  GsmrNetwork net(s, streams, Topology::chain(kFollowers), c);
  PacketLog log(kFollowers);
  net.set_packet_log(&log);
  Tally tally(net, s);
  // Relay links exist for the 2N - 1 edges only (plus radios, cells, the core link and the RBC).
  const auto relays = std::count_if(log.links().begin(), log.links().end(), [](const std::string& l) {
    return l.rfind("relay:", 0) == 0;
  });
  EXPECT_EQ(relays, 0);  // registered lazily, at the first broadcast
  net.broadcast(sample(5000));
  s.run();
  EXPECT_EQ(std::count_if(log.links().begin(), log.links().end(),
                          [](const std::string& l) { return l.rfind("relay:", 0) == 0; }),
            static_cast<std::ptrdiff_t>(2 * kFollowers - 1));
  ASSERT_EQ(log.copies().size(), 2u);
  std::vector<NodeId> destinations;
  for (const CopyRow& row : log.copies()) {
    destinations.push_back(row.destination);
    EXPECT_TRUE(row.resolved);
    EXPECT_EQ(row.source, 5000u);
    if (row.delivered) {
      EXPECT_EQ(tally.per_node[row.destination], 1);
      // Queues are empty, so only the random extra delays add to the nominal time.
      EXPECT_GE(row.latency(), net.nominal_delay(5000, row.destination, MessageKind::state_sample));
    } else {
      EXPECT_EQ(tally.per_node[row.destination], 0);
      EXPECT_EQ(row.cause, DropCause::loss);  // only the channel can lose it here
    }
  }
  EXPECT_EQ(destinations, (std::vector<NodeId>{4999, 5001}));
  for (NodeId n : tally.receivers()) EXPECT_TRUE(n == 4999 || n == 5001) << n;
  EXPECT_EQ(log.check(), "");
}

// Runs `net` until just after `at` (link-state changes at `at` applied).
void run_to(core::Scheduler& s, Time at) { s.run_until(at + milliseconds(1)); }

std::vector<NodeId> range(NodeId first, NodeId last) {
  std::vector<NodeId> out;
  for (NodeId i = first; i <= last; ++i) out.push_back(i);
  return out;
}

TEST(SparseNetwork, RadioDenialOnALargeChainCutsOffEveryTrainBehindIt) {
  core::Scheduler s;
  core::RandomStreams streams(7);
  GsmrConfig c = GsmrConfig::ideal();
  c.cells = GsmrConfig::interleaved_cells(kFollowers + 1);
  GsmrNetwork net(s, streams, Topology::chain(kFollowers), c);
  net.schedule_attacks({AttackWindow{AttackTarget::radio(5000), core::whole_seconds(1),
                                     core::whole_seconds(2)}});
  EXPECT_TRUE(net.reaches_leader(5000));
  run_to(s, core::whole_seconds(1));
  EXPECT_TRUE(net.denied(AttackTarget::radio(5000)));
  EXPECT_TRUE(net.reaches_leader(4999));
  EXPECT_TRUE(net.reaches_leader(1));
  EXPECT_FALSE(net.reaches_leader(5000));
  EXPECT_FALSE(net.reaches_leader(5001));
  EXPECT_FALSE(net.reaches_leader(kFollowers));
  EXPECT_EQ(net.cut_off_followers(), range(5000, kFollowers));
  s.run();
  EXPECT_TRUE(net.cut_off_followers().empty());
  EXPECT_TRUE(net.reaches_leader(kFollowers));
  ASSERT_EQ(net.attacks().size(), 1u);
  EXPECT_EQ(net.attacks()[0].classification, AttackClass::interruption);
  EXPECT_EQ(net.attacks()[0].cut_off, range(5000, kFollowers));
  ASSERT_EQ(net.attacks()[0].cut_off_intervals.size(), kFollowers - 4999);
  const AttackRow::CutOff& first = net.attacks()[0].cut_off_intervals.front();
  EXPECT_EQ(first.follower, 5000u);
  EXPECT_EQ(first.start, core::whole_seconds(1));
  EXPECT_EQ(first.end, core::whole_seconds(2));
}

TEST(SparseNetwork, CellDenialsOnALargeChainWithRedundantCoverage) {
  core::Scheduler s;
  core::RandomStreams streams(7);
  GsmrConfig c = GsmrConfig::ideal();
  c.cells = GsmrConfig::interleaved_cells(kFollowers + 1);  // train n: cells n and n + 1
  GsmrNetwork net(s, streams, Topology::chain(kFollowers), c);
  net.schedule_attacks({
      AttackWindow{AttackTarget::cell(7000), core::whole_seconds(1), core::whole_seconds(3)},
      AttackWindow{AttackTarget::cell(7001), core::whole_seconds(2), core::whole_seconds(4)},
      AttackWindow{AttackTarget::relay(0, 5), core::whole_seconds(1), core::whole_seconds(4)},
  });
  run_to(s, core::whole_seconds(1));
  EXPECT_TRUE(net.cut_off_followers().empty());  // cell 7001 still serves train 7000
  EXPECT_TRUE(net.denied(AttackTarget::relay(0, 5)));  // no edge: denied, but carries nothing
  run_to(s, core::whole_seconds(2));
  EXPECT_TRUE(net.reaches_leader(6999));
  EXPECT_FALSE(net.reaches_leader(7000));  // both its cells are down
  EXPECT_EQ(net.cut_off_followers(), range(7000, kFollowers));
  run_to(s, core::whole_seconds(3));
  EXPECT_TRUE(net.reaches_leader(7000));  // cell 7000 is back
  s.run();
  // Each cell attack alone leaves train 7000 covered: both maintenance (CLASSIFICATION).
  ASSERT_EQ(net.attacks().size(), 3u);
  EXPECT_EQ(net.attacks()[0].classification, AttackClass::maintenance);
  EXPECT_EQ(net.attacks()[1].classification, AttackClass::maintenance);
  EXPECT_EQ(net.attacks()[2].classification, AttackClass::maintenance);
  EXPECT_FALSE(net.denied(AttackTarget::relay(0, 5)));
}

TEST(SparseNetwork, SingleCellDenialOnALargeChainCutsOffEveryFollower) {
  core::Scheduler s;
  core::RandomStreams streams(7);
  GsmrNetwork net(s, streams, Topology::chain(kFollowers), GsmrConfig::realistic());
  net.schedule_attacks({AttackWindow{AttackTarget::cell(0), core::whole_seconds(1),
                                     core::whole_seconds(2)}});
  run_to(s, core::whole_seconds(1));
  EXPECT_EQ(net.cut_off_followers(), range(1, kFollowers));
  s.run();
  EXPECT_TRUE(net.cut_off_followers().empty());
  EXPECT_EQ(net.attacks()[0].classification, AttackClass::interruption);
  EXPECT_EQ(net.attacks()[0].cut_off.size(), kFollowers);
}

}  // namespace
}  // namespace railcosim::net
