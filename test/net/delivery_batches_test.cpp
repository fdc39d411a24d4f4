// DeliveryBatches must run every delivery where its own event would have run
// (net/delivery_batches.h).
#include "net/delivery_batches.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scheduler.h"

namespace railcosim::net {
namespace {

using core::Phase;
using core::Time;

// A random run: events and deliveries that schedule events (at now() or later, any phase), add
// deliveries (at now() or later), cancel events, and at times throw. `batched` sends the
// deliveries through DeliveryBatches, else each is its own Phase::delivery event. The trace is
// everything that ran, with its time.
struct RandomRun {
  explicit RandomRun(bool batched, std::uint64_t seed) : rng(seed) {
    if (batched) {
      batches = std::make_unique<DeliveryBatches>(s, [this](std::uint32_t i) { deliver(i); },
                                                  "delivery");
    }
  }

  void add(Time at) {
    const auto item = next_item++;
    if (batches) {
      batches->add(at, item);
    } else {
      s.schedule_at(at, [this, item] { deliver(item); }, "delivery", Phase::delivery);
    }
  }
  Time when() {
    return std::uniform_int_distribution<int>(0, 2)(rng) == 0
               ? s.now() + core::milliseconds(std::uniform_int_distribution<int>(1, 3)(rng))
               : s.now();
  }
  // What a handler does: 0-3 actions.
  void act() {
    const int n = std::uniform_int_distribution<int>(0, 3)(rng);
    for (int k = 0; k < n; ++k) {
      const int what = std::uniform_int_distribution<int>(0, 9)(rng);
      if (what < 5) {
        add(when());
      } else if (what < 8) {
        const auto phase = static_cast<Phase>(std::uniform_int_distribution<int>(0, 3)(rng));
        const int id = next_event++;
        ids.push_back(s.schedule_at(when(), [this, id] { event(id); }, "event", phase));
      } else if (what == 8 && !ids.empty()) {
        s.cancel(ids[std::uniform_int_distribution<std::size_t>(0, ids.size() - 1)(rng)]);
      } else if (what == 9 && budget > 0) {
        --budget;
        throw std::runtime_error("thrown");
      } else if (what == 9 && stops > 0) {
        --stops;
        s.stop();
      }
    }
  }
  void deliver(std::uint32_t item) {
    trace.push_back(std::to_string(s.now().ns()) + " d" + std::to_string(item));
    if (trace.size() < 4000) act();
  }
  void event(int id) {
    trace.push_back(std::to_string(s.now().ns()) + " e" + std::to_string(id));
    if (trace.size() < 4000) act();
  }
  std::vector<std::string> run() {
    for (int i = 0; i < 20; ++i) add(core::milliseconds(i % 4));
    // Runs, resumed after each error or stop, alternating with a few single steps.
    for (int resumes = 0; resumes < 200 && s.pending() > 0; ++resumes) {
      try {
        if (resumes % 3 == 1) {
          for (int k = 0; k < 3; ++k) s.step();
          trace.push_back("stepped");
        } else {
          s.run();
          trace.push_back("returned");
        }
      } catch (const core::EventError&) {
        trace.push_back("error");
      }
    }
    return trace;
  }

  core::Scheduler s;
  std::mt19937_64 rng;
  std::unique_ptr<DeliveryBatches> batches;
  std::vector<core::EventId> ids;
  std::vector<std::string> trace;
  std::uint32_t next_item = 0;
  int next_event = 0;
  int budget = 5;  // exceptions
  int stops = 5;   // stop() calls, after the exceptions
};

TEST(DeliveryBatches, EverythingRunsInTheOrderOfSeparateEvents) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    RandomRun separate(false, seed), batched(true, seed);
    const std::vector<std::string> expected = separate.run();
    ASSERT_EQ(batched.run(), expected) << "seed " << seed;
    ASSERT_GT(expected.size(), 20u);
  }
}

TEST(DeliveryBatches, DeliveriesAddedBackToBackAtOneInstantAreOneEvent) {
  core::Scheduler s;
  std::vector<std::uint32_t> got;
  DeliveryBatches b(s, [&](std::uint32_t i) { got.push_back(i); }, "d");
  for (std::uint32_t i = 0; i < 100; ++i) b.add(core::milliseconds(5), i);
  b.add(core::milliseconds(6), 100);  // another instant
  s.schedule_at(core::milliseconds(6), [] {});
  b.add(core::milliseconds(6), 101);  // something was scheduled since
  EXPECT_EQ(b.batches_scheduled(), 3u);
  EXPECT_EQ(s.run(), 4u);
  ASSERT_EQ(got.size(), 102u);
  for (std::uint32_t i = 0; i < 102; ++i) EXPECT_EQ(got[i], i);
}

TEST(DeliveryBatches, ADeliveryThatSchedulesAnEarlierPhaseEventLetsItRunBeforeTheNext) {
  core::Scheduler s;
  std::vector<std::string> order;
  DeliveryBatches b(s, [&](std::uint32_t i) {
    order.push_back("copy " + std::to_string(i));
    if (i == 0) {
      s.schedule_at(s.now(), [&] { order.push_back("link down"); }, "l", Phase::link_state);
    }
  }, "d");
  b.add(Time::zero(), 0);
  b.add(Time::zero(), 1);
  s.run();
  EXPECT_THAT(order, ::testing::ElementsAre("copy 0", "link down", "copy 1"));
}

// step() and stop() act per copy, as they did on separate events (Simulation's paced loop steps).
TEST(DeliveryBatches, StepRunsOneCopyAndStopEndsTheRunAfterTheCopyThatAskedForIt) {
  core::Scheduler s;
  std::vector<std::uint32_t> got;
  DeliveryBatches b(s, [&](std::uint32_t i) {
    got.push_back(i);
    if (i == 3) s.stop();
  }, "d");
  for (std::uint32_t i = 0; i < 6; ++i) b.add(Time::zero(), i);
  EXPECT_TRUE(s.step());
  EXPECT_THAT(got, ::testing::ElementsAre(0u));
  EXPECT_TRUE(s.step());
  EXPECT_THAT(got, ::testing::ElementsAre(0u, 1u));
  s.run();
  EXPECT_THAT(got, ::testing::ElementsAre(0u, 1u, 2u, 3u));
  EXPECT_EQ(s.pending(), 1u);
  s.run();
  EXPECT_THAT(got, ::testing::ElementsAre(0u, 1u, 2u, 3u, 4u, 5u));
}

}  // namespace
}  // namespace railcosim::net
