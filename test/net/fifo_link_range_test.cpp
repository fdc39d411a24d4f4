// Issue 10: FifoLink's arithmetic for every rate a uint64 can hold. Before, a rate >= 2^63 bit/s
// (a scenario's 1e19 or 1e30 bit/s, cast from double) made 2 * rate wrap to 0 and offer() died
// of SIGFPE; rates above 9 Gbit/s overflowed 2 * rem * 1e9.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>

#include "net/fifo_link.h"

namespace railcosim::net {
namespace {

using core::Time;

TEST(FifoLinkRange, HugeRatesGiveAZeroOrOneNanosecondTransmissionInsteadOfADivisionByZero) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(serialization_time(100, kMax), Time::zero());
  EXPECT_EQ(serialization_time(100, std::uint64_t{1} << 63), Time::zero());
  // 800 bits at 1.6e12 bit/s = 0.5 ns: rounded half up to 1 ns.
  EXPECT_EQ(serialization_time(100, 1'600'000'000'000u), Time::from_ns(1));
  // Above 9.2 Gbit/s 2 * rem * 1e9 no longer fits in 64 bits: 8 bits short of a whole second at
  // 10 Gbit/s (rem = 1e10 - 8) is 999999999.2 ns, rounded to 999999999 ns.
  EXPECT_EQ(serialization_time(1'249'999'999, 10'000'000'000u), Time::from_ns(999'999'999));
  FifoLink link(kMax, Time::from_ns(5), 4);
  const auto a = link.offer(Time::from_ns(10), 1000);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->finish, Time::from_ns(10));
  EXPECT_EQ(a->arrival, Time::from_ns(15));
}

TEST(FifoLinkRange, ATransmissionLongerThanSimulatedTimeThrowsInsteadOfWrapping) {
  // 2^61 bytes at 1 bit/s: 2^64 s, far beyond the +-292 years of core::Time.
  EXPECT_THROW(serialization_time(std::uint64_t{1} << 61, 1), std::overflow_error);
  EXPECT_THROW(serialization_time(std::numeric_limits<std::uint64_t>::max(), 1), std::overflow_error);
  // The largest one that fits is exact.
  EXPECT_EQ(serialization_time(1'000'000'000, 8), Time::from_ns(1'000'000'000'000'000'000));
}

}  // namespace
}  // namespace railcosim::net
