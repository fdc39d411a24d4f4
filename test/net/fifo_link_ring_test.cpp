// FifoLink keeps its finish times in a ring that grows on demand (issue 12, scale: a std::deque
// allocated 512 B per link up front). The FIFO rule must not depend on how the ring wraps or
// grows: every figure here follows from the rule in net/fifo_link.h alone.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <stdexcept>

#include "net/fifo_link.h"

namespace railcosim::net {
namespace {

using core::Time;

// 1 byte at 8e9 bit/s = 1 ns: packet k offered at t = 0 finishes at k + 1 ns.
TEST(FifoLinkRing, ABacklogGrowingPastEveryRingSizeKeepsFifoOrderAndCapacity) {
  FifoLink link(8'000'000'000u, Time::from_ns(3), 100);
  for (std::uint32_t k = 0; k < 101; ++k) {  // 1 in transmission + 100 waiting
    const auto a = link.offer(Time::zero(), 1);
    ASSERT_TRUE(a.has_value()) << k;
    EXPECT_EQ(a->start, Time::from_ns(k));
    EXPECT_EQ(a->finish, Time::from_ns(k + 1));
    EXPECT_EQ(a->arrival, Time::from_ns(k + 4));
  }
  EXPECT_EQ(link.waiting(Time::zero()), 100u);
  EXPECT_FALSE(link.offer(Time::zero(), 1).has_value());  // full
  EXPECT_EQ(link.overflows(), 1u);
  // At t = 50 ns packets finishing before 50 ns are gone: 0..48; 49 (finishes at 50) is in
  // transmission, 50..100 wait.
  EXPECT_EQ(link.waiting(Time::from_ns(50)), 51u);
  const auto late = link.offer(Time::from_ns(50), 1);
  ASSERT_TRUE(late.has_value());
  EXPECT_EQ(late->start, Time::from_ns(101));
  EXPECT_EQ(link.waiting(Time::from_ns(200)), 0u);
  EXPECT_EQ(link.admitted(), 102u);
}

// A link that holds one or two packets at a time (the common case) wraps its small ring over
// and over; the backlog it reports is that of the rule.
TEST(FifoLinkRing, WrappingManyTimesAroundASmallRingKeepsTheBacklog) {
  FifoLink link(8'000'000'000u, Time::zero(), 1000);
  for (std::int64_t t = 0; t < 10'000; t += 10) {
    // Three packets of 3 ns each at t: finish t + 3, t + 6, t + 9, all gone by the next batch.
    EXPECT_EQ(link.waiting(Time::from_ns(t)), 0u);
    for (int k = 0; k < 3; ++k) {
      const auto a = link.offer(Time::from_ns(t), 3);
      ASSERT_TRUE(a.has_value());
      EXPECT_EQ(a->finish, Time::from_ns(t + 3 * (k + 1))) << t << " " << k;
    }
    EXPECT_EQ(link.waiting(Time::from_ns(t)), 2u);
    EXPECT_EQ(link.waiting(Time::from_ns(t + 6)), 1u);  // the second ends at t + 6: still sending
    EXPECT_EQ(link.waiting(Time::from_ns(t + 7)), 0u);
  }
  EXPECT_EQ(link.admitted(), 3000u);
}

// An unlimited link keeps no backlog (the ideal network's): it admits every packet at the times
// a link of a capacity never reached gives, and has no waiting() to tell.
TEST(FifoLinkRing, AnUnlimitedLinkAdmitsAsALinkThatNeverFillsAndKeepsNoBacklog) {
  std::mt19937_64 rng(5);
  for (std::uint64_t rate : {std::uint64_t{0}, std::uint64_t{4800}, std::uint64_t{8'000'000'000}}) {
    FifoLink unlimited(rate, Time::from_ns(250), FifoLink::kUnlimited);
    FifoLink large(rate, Time::from_ns(250), 1'000'000);
    std::int64_t t = -1000;  // negative times too
    for (int i = 0; i < 20000; ++i) {
      t += static_cast<std::int64_t>(rng() % 3 == 0 ? rng() % 50'000'000 : 0);
      const std::uint64_t bytes = rng() % 64;
      const Time extra = Time::from_ns(static_cast<std::int64_t>(rng() % 1000));
      const auto a = unlimited.offer(Time::from_ns(t), bytes, extra);
      const auto b = large.offer(Time::from_ns(t), bytes, extra);
      ASSERT_TRUE(a && b);
      ASSERT_EQ(a->start, b->start) << rate << " " << i;
      ASSERT_EQ(a->finish, b->finish) << rate << " " << i;
      ASSERT_EQ(a->arrival, b->arrival) << rate << " " << i;
    }
    EXPECT_EQ(unlimited.admitted(), 20000u);
    EXPECT_EQ(unlimited.overflows(), 0u);
    EXPECT_THROW(unlimited.waiting(Time::from_ns(t)), std::logic_error);
  }
}

}  // namespace
}  // namespace railcosim::net
