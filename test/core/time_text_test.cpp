// Time::format (to_string's text without a string) and Time::decimal_seconds (the double a CSV
// reader gets back from that text, without the text): the CSV and report writers rely on both
// giving exactly what to_string and strtod give.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/time.h"

namespace railcosim::core {
namespace {

constexpr std::int64_t kMin = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t k2p53 = std::int64_t{1} << 53;

// What a reader of the text gets: the reference decimal_seconds must equal bit for bit.
double parsed(Time t) { return std::strtod(t.to_string().c_str(), nullptr); }

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

std::string formatted(Time t) {
  char buf[Time::kMaxChars];
  return std::string(buf, t.format(buf));
}

// Edge values: zero, the smallest steps, whole seconds, the 2^53 boundary on both sides, the
// ends of the range.
std::vector<std::int64_t> edges() {
  std::vector<std::int64_t> v{0, 1, -1, 999'999'999, 1'000'000'000, 1'000'000'001, kMin, kMin + 1, kMax, kMax - 1};
  for (std::int64_t d = -3; d <= 3; ++d) {
    v.push_back(k2p53 + d);
    v.push_back(-k2p53 + d);
  }
  return v;
}

TEST(TimeText, FormatWritesExactlyTheTextOfToString) {
  EXPECT_EQ(formatted(Time::from_ns(0)), "0");
  EXPECT_EQ(formatted(Time::from_ns(12'500'000'000)), "12.5");
  EXPECT_EQ(formatted(Time::from_ns(-1)), "-0.000000001");
  EXPECT_EQ(formatted(Time::from_ns(kMin)), "-9223372036.854775808");
  EXPECT_EQ(formatted(Time::from_ns(kMax)), "9223372036.854775807");
  for (std::int64_t ns : edges()) EXPECT_EQ(formatted(Time::from_ns(ns)), Time::from_ns(ns).to_string()) << ns;
}

// The same text by other means: printf's nine decimals, the trailing zeros (and a bare point) cut.
std::string reference(std::int64_t ns) {
  const std::uint64_t v = ns < 0 ? 0 - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s%llu.%09llu", ns < 0 ? "-" : "", static_cast<unsigned long long>(v / 1'000'000'000),
                static_cast<unsigned long long>(v % 1'000'000'000));
  std::string s = buf;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s;
}

TEST(TimeText, FormatAgreesWithPrintfForRandomTimes) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> any(kMin, kMax);
  std::uniform_int_distribution<std::int64_t> small(-100'000'000'000, 100'000'000'000);
  for (std::int64_t ns : edges()) EXPECT_EQ(formatted(Time::from_ns(ns)), reference(ns)) << ns;
  for (int i = 0; i < 100'000; ++i) {
    // Any resolution from 1 ns to 1 s: every count of trailing zeros.
    std::int64_t step = 1;
    for (int k = static_cast<int>(rng() % 10); k > 0; --k) step *= 10;
    for (const std::int64_t ns : {any(rng), small(rng) / step * step}) {
      ASSERT_EQ(formatted(Time::from_ns(ns)), reference(ns)) << ns;
    }
  }
}

TEST(TimeText, FormatNeverWritesMoreThanMaxChars) {
  for (std::int64_t ns : edges()) {
    char buf[Time::kMaxChars];
    EXPECT_LE(static_cast<std::size_t>(Time::from_ns(ns).format(buf) - buf), Time::kMaxChars) << ns;
  }
}

TEST(TimeText, DecimalSecondsIsStrtodOfTheTextAtTheEdges) {
  for (std::int64_t ns : edges()) {
    const Time t = Time::from_ns(ns);
    EXPECT_EQ(bits(t.decimal_seconds()), bits(parsed(t))) << ns;
  }
}

TEST(TimeText, DecimalSecondsIsStrtodOfTheTextForRandomTimes) {
  std::mt19937_64 rng(20261224);
  // Small times (the CSV files' own: up to hours, at ns, us and ms resolution), times up to and
  // just beyond 2^53 ns, and the whole range (where the text is parsed).
  std::uniform_int_distribution<std::int64_t> small(-10'000'000'000'000, 10'000'000'000'000);
  std::uniform_int_distribution<std::int64_t> near(-2 * k2p53, 2 * k2p53);
  std::uniform_int_distribution<std::int64_t> any(kMin, kMax);
  for (int i = 0; i < 100'000; ++i) {
    for (const std::int64_t ns : {small(rng), small(rng) / 1000 * 1000, small(rng) / 1'000'000 * 1'000'000, near(rng),
                                  any(rng)}) {
      const Time t = Time::from_ns(ns);
      ASSERT_EQ(bits(t.decimal_seconds()), bits(parsed(t))) << ns;
    }
  }
}

TEST(TimeText, DecimalSecondsIsSecondsWhereThatIsExact) {
  for (std::int64_t ns : {std::int64_t{0}, std::int64_t{1}, std::int64_t{-123'456'789}, k2p53, -k2p53}) {
    EXPECT_EQ(bits(Time::from_ns(ns).decimal_seconds()), bits(Time::from_ns(ns).seconds())) << ns;
  }
}

TEST(TimeText, BeyondTwoToThe53NanosecondsTheTextIsParsedNotDividedTwice) {
  // double(ns) rounds here before the division rounds again, and lands on another double than
  // the decimal text's: the reason decimal_seconds does not use seconds() out there.
  const Time t = Time::from_ns(4'998'610'596'122'538'100);
  EXPECT_NE(bits(t.seconds()), bits(parsed(t)));
  EXPECT_EQ(bits(t.decimal_seconds()), bits(parsed(t)));
}

}  // namespace
}  // namespace railcosim::core
