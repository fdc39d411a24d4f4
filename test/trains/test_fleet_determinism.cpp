// Same scenario, same seed: bit-identical tables, also when runs execute in parallel threads.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/scheduler.h"
#include "core/sim_context.h"
#include "net/ideal_network.h"
#include "trains/fleet.h"

namespace railcosim::trains {
namespace {

std::vector<std::int64_t> run_bits(std::uint64_t seed, FleetShared* shared = nullptr,
                                   const Eigen::MatrixXd** part = nullptr) {
  FleetConfig config = FleetConfig::paper_example();
  config.duration = core::whole_seconds(20);
  config.mode = TrainMode::realistic;
  config.record_period = core::milliseconds(10);
  core::SimContext ctx(seed);
  net::IdealNetwork network(ctx.scheduler, config.topology);
  Fleet fleet(ctx, network, config, shared);
  fleet.run();
  if (part != nullptr) *part = &fleet.model(2).system_matrix();
  std::vector<std::int64_t> bits;
  for (const char* name : {"series", "events"}) {
    const core::RecordTable* t = ctx.recorder.find(name);
    for (std::size_t r = 0; r < t->rows(); ++r) {
      for (std::size_t c = 0; c < t->columns().size(); ++c) bits.push_back(t->at(r, c).integer);
    }
  }
  return bits;
}

TEST(FleetDeterminism, TwoRunsOfTheSameScenarioAreBitIdentical) {
  const std::vector<std::int64_t> a = run_bits(11);
  const std::vector<std::int64_t> b = run_bits(11);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

// What a fleet shares with another fleet (the platoons of a simulation) changes nothing but
// where the linear parts live: the second fleet reuses the first one's, bit for bit.
TEST(FleetDeterminism, AFleetOnASharedModelCacheRunsBitIdenticallyAndReusesItsParts) {
  FleetShared shared;
  const Eigen::MatrixXd* first = nullptr;
  const Eigen::MatrixXd* second = nullptr;
  const std::vector<std::int64_t> a = run_bits(11, &shared, &first);
  const std::size_t parts = shared.models.size();
  const std::vector<std::int64_t> b = run_bits(11, &shared, &second);
  EXPECT_EQ(shared.models.size(), parts);  // nothing new built for the second fleet
  EXPECT_TRUE(shared.outbox.empty());
  EXPECT_EQ(first, second);
  EXPECT_EQ(a, run_bits(11));
  EXPECT_EQ(a, b);
}

// The fleets' prefetch hints (FleetShared::prefetch_above_bytes) change nothing: two platoons
// ticking with them give the tables they give without; a fleet destroyed while the others run
// leaves no span to its agents behind.
TEST(FleetDeterminism, PlatoonsThatPrefetchTheirAgentsRunBitIdentically) {
  const auto two_platoons = [](std::size_t prefetch_above) {
    FleetConfig config = FleetConfig::paper_example();
    config.duration = core::whole_seconds(5);
    config.record_period = core::milliseconds(10);
    core::SimContext ctx(4);
    FleetShared shared;
    shared.prefetch_above_bytes = prefetch_above;
    net::IdealNetwork first_net(ctx.scheduler, config.topology);
    net::IdealNetwork second_net(ctx.scheduler, config.topology);
    Fleet first(ctx, first_net, config, &shared);
    std::vector<std::int64_t> bits;
    {
      Fleet second(ctx, second_net, config, &shared);
      EXPECT_EQ(shared.agents_by_fleet.size(), 2u);
      EXPECT_EQ(shared.agents_by_fleet[1].size(), config.followers.size());
      ctx.scheduler.run_until(core::whole_seconds(2));
    }
    EXPECT_TRUE(shared.agents_by_fleet[1].empty());
    ctx.scheduler.run_until(core::whole_seconds(5));
    const core::RecordTable* t = ctx.recorder.find("series");
    for (std::size_t r = 0; r < t->rows(); ++r) {
      for (std::size_t c = 0; c < t->columns().size(); ++c) bits.push_back(t->at(r, c).integer);
    }
    return bits;
  };
  const std::vector<std::int64_t> without = two_platoons(std::numeric_limits<std::size_t>::max());
  ASSERT_GT(without.size(), 1000u);
  EXPECT_EQ(two_platoons(0), without);
}

// An ideal network that records the sender of every broadcast and throws at its `fail_at`-th.
class RecordingNetwork final : public net::DeliveryModel {
 public:
  RecordingNetwork(core::Scheduler& s, const net::Topology& topology, int fail_at = -1)
      : inner_(s, topology), fail_at_(fail_at) {}
  void attach(net::NodeId node, Receiver receiver) override { inner_.attach(node, std::move(receiver)); }
  std::uint64_t broadcast(net::Message m) override {
    if (++broadcasts_ == fail_at_) throw std::runtime_error("broadcast failed");
    senders.push_back(m.source);
    return inner_.broadcast(std::move(m));
  }
  std::vector<net::NodeId> senders;

 private:
  net::IdealNetwork inner_;
  int fail_at_;
  int broadcasts_ = 0;
};

// Fleets sharing an outbox: when one fleet's tick throws in the middle of its flush, the
// messages it had queued must not go out as the next fleet's (with its train ids, on its
// network).
TEST(FleetDeterminism, WhatAThrowingTickLeftInTheSharedOutboxIsNotSentByTheNextFleet) {
  FleetConfig config = FleetConfig::paper_example();
  config.duration = core::whole_seconds(1);
  core::SimContext ctx(3);
  FleetShared shared;
  RecordingNetwork failing(ctx.scheduler, config.topology, 2);
  RecordingNetwork next(ctx.scheduler, config.topology);
  Fleet first(ctx, failing, config, &shared);
  Fleet second(ctx, next, config, &shared);
  EXPECT_THROW(ctx.scheduler.run_until(core::Time::zero()), core::EventError);  // first's tick at t_0
  ctx.scheduler.run_until(core::Time::zero());                                  // second's tick at t_0
  core::SimContext alone_ctx(3);
  RecordingNetwork alone(alone_ctx.scheduler, config.topology);
  Fleet fleet(alone_ctx, alone, config);
  alone_ctx.scheduler.run_until(core::Time::zero());
  ASSERT_GT(alone.senders.size(), 2u);  // the leader's state and every follower's hello
  EXPECT_EQ(next.senders, alone.senders);
}

TEST(FleetDeterminism, ARunInOneThreadEqualsTheSameRunsInTwoParallelThreads) {
  const std::vector<std::int64_t> serial = run_bits(5);
  std::vector<std::int64_t> p1, p2;
  std::thread t1([&] { p1 = run_bits(5); });
  std::thread t2([&] { p2 = run_bits(5); });
  t1.join();
  t2.join();
  EXPECT_EQ(serial, p1);
  EXPECT_EQ(serial, p2);
}

}  // namespace
}  // namespace railcosim::trains
