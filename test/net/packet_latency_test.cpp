// Latency percentiles in bounded memory against an exact sort.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "net/packet_latency.h"

namespace railcosim::net {
namespace {

// Nearest rank on sorted data: the value of rank ceil(p n / 100).
std::int64_t exact_percentile(const std::vector<std::int64_t>& sorted, unsigned p) {
  const std::size_t n = sorted.size();
  const std::size_t rank = std::max<std::size_t>(1, (p * n + 99) / 100);
  return sorted[rank - 1];
}

void expect_within_bound(const LatencyHistogram& h, std::vector<std::int64_t> values) {
  std::sort(values.begin(), values.end());
  for (unsigned p : {0u, 1u, 10u, 50u, 90u, 99u, 100u}) {
    const auto exact = static_cast<double>(exact_percentile(values, p));
    const auto got = static_cast<double>(h.percentile_ns(p));
    EXPECT_LE(std::abs(got - exact), LatencyHistogram::kMaxRelativeError * exact)
        << "p" << p << ": " << got << " vs exact " << exact;
  }
  EXPECT_EQ(h.max_ns(), values.back());
  EXPECT_EQ(h.min_ns(), values.front());
  EXPECT_EQ(h.count(), values.size());
}

TEST(LatencyHistogram, EveryValueLiesInItsBucketAndBucketsAreAtMostValueOver256Wide) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100000; ++i) {
    const auto v = static_cast<std::int64_t>((rng() >> 1) >> (rng() % 63));
    const std::uint32_t b = LatencyHistogram::bucket_of(v);
    EXPECT_LE(LatencyHistogram::bucket_lower(b), v);
    EXPECT_LT(v - LatencyHistogram::bucket_lower(b), LatencyHistogram::bucket_width(b));
    EXPECT_LE(LatencyHistogram::bucket_width(b) * 256, std::max<std::int64_t>(v, 256));
  }
  EXPECT_EQ(LatencyHistogram::bucket_of(255), 255u);
  EXPECT_EQ(LatencyHistogram::bucket_of(256), 256u);
  EXPECT_EQ(LatencyHistogram::bucket_of(512), LatencyHistogram::bucket_of(513));
}

TEST(LatencyHistogram, PercentilesBelow256NanosecondsAreExact) {
  LatencyHistogram h;
  std::vector<std::int64_t> v;
  for (std::int64_t x = 200; x >= 1; --x) {
    h.add(x);
    v.push_back(x);
  }
  std::sort(v.begin(), v.end());
  for (unsigned p = 0; p <= 100; ++p) EXPECT_EQ(h.percentile_ns(p), exact_percentile(v, p)) << p;
}

TEST(LatencyHistogram, PercentilesOfGsmrLikeLatenciesAreWithinTheDocumentedRelativeError) {
  // 320 ms plus an exponential extra delay of mean 35 ms, and a tail of queueing delays up to 5 s.
  std::mt19937_64 rng(11);
  std::exponential_distribution<double> extra(1.0 / 0.035);
  std::uniform_real_distribution<double> queue(0.0, 5.0);
  LatencyHistogram h;
  std::vector<std::int64_t> v;
  for (int i = 0; i < 200000; ++i) {
    const double s = 0.32 + extra(rng) + (i % 10 == 0 ? queue(rng) : 0.0);
    const auto ns = static_cast<std::int64_t>(std::llround(s * 1e9));
    h.add(ns);
    v.push_back(ns);
  }
  expect_within_bound(h, v);
}

TEST(LatencyHistogram, MergingEqualsAddingEveryValueToOneHistogram) {
  std::mt19937_64 rng(2);
  LatencyHistogram a, b, all;
  std::vector<std::int64_t> v;
  for (int i = 0; i < 5000; ++i) {
    const auto ns = static_cast<std::int64_t>(rng() % 4'000'000'000ULL);
    (i % 3 ? a : b).add(ns);
    all.add(ns);
    v.push_back(ns);
  }
  a.merge(b);
  for (unsigned p : {50u, 90u, 99u, 100u}) EXPECT_EQ(a.percentile_ns(p), all.percentile_ns(p));
  EXPECT_EQ(a.count(), all.count());
  expect_within_bound(a, v);
}

TEST(LatencyHistogram, AnEmptyHistogramAnswersZero) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile_ns(50), 0);
  EXPECT_EQ(h.max_ns(), 0);
  EXPECT_THROW((void)h.percentile_ns(101), std::invalid_argument);
}

// Issue 12 (scale): a histogram that has seen one bucket only keeps it without a bucket vector;
// its percentiles, and those after it spreads to other buckets or is merged either way, are the
// ones of the values (the same bound as above).
TEST(LatencyHistogram, OneBucketThenManyAndMergesEitherWayKeepTheBound) {
  LatencyHistogram one;
  std::vector<std::int64_t> values;
  for (int i = 0; i < 5; ++i) {
    one.add(1'000'000);  // one bucket, 5 values
    values.push_back(1'000'000);
  }
  expect_within_bound(one, values);
  LatencyHistogram spread = one;
  std::vector<std::int64_t> spread_values = values;
  for (std::int64_t v : {std::int64_t{999'000}, std::int64_t{5}, std::int64_t{3'000'000'000}, std::int64_t{1'000'000}}) {  // below, far below, above, same
    spread.add(v);
    spread_values.push_back(v);
  }
  expect_within_bound(spread, spread_values);
  EXPECT_EQ(spread.percentile_ns(0), 5);
  EXPECT_EQ(spread.percentile_ns(100), 3'000'000'000);
  LatencyHistogram a = one;  // one-bucket into one-bucket (same bucket), then into many
  a.merge(one);
  std::vector<std::int64_t> a_values = values;
  a_values.insert(a_values.end(), values.begin(), values.end());
  expect_within_bound(a, a_values);
  LatencyHistogram other;
  other.add(42);  // a one-bucket histogram of another bucket
  a.merge(other);
  a_values.push_back(42);
  expect_within_bound(a, a_values);
  EXPECT_EQ(a.percentile_ns(0), 42);
  LatencyHistogram b = spread;  // many into empty, one into many
  LatencyHistogram c;
  c.merge(spread);
  c.merge(one);
  b.merge(one);
  std::vector<std::int64_t> bc_values = spread_values;
  bc_values.insert(bc_values.end(), values.begin(), values.end());
  expect_within_bound(b, bc_values);
  expect_within_bound(c, bc_values);
  for (unsigned p = 0; p <= 100; ++p) EXPECT_EQ(b.percentile_ns(p), c.percentile_ns(p)) << p;
}

}  // namespace
// Issue 12 (scale): the buckets live in an array the histogram owns; a copy (construction or
// assignment) owns its own, so adding to the original changes no copy.
TEST(LatencyHistogram, ACopyKeepsItsBucketsWhenTheOriginalChanges) {
  LatencyHistogram h;
  for (std::int64_t v : {std::int64_t{10}, std::int64_t{1'000'000}, std::int64_t{2'000'000'000}}) h.add(v);
  const LatencyHistogram copy = h;
  LatencyHistogram assigned;
  assigned.add(7);
  assigned = h;
  for (int i = 0; i < 100; ++i) h.add(3);  // below every bucket of the copies
  for (const LatencyHistogram* c : std::initializer_list<const LatencyHistogram*>{&copy, &assigned}) {
    EXPECT_EQ(c->count(), 3u);
    EXPECT_EQ(c->min_ns(), 10);
    EXPECT_EQ(c->percentile_ns(0), 10);
    EXPECT_EQ(c->percentile_ns(100), 2'000'000'000);
    expect_within_bound(*c, {10, 1'000'000, 2'000'000'000});
  }
  EXPECT_EQ(h.count(), 103u);
  EXPECT_EQ(h.percentile_ns(50), 3);
  LatencyHistogram moved = std::move(assigned);
  EXPECT_EQ(moved.count(), 3u);
  EXPECT_EQ(moved.percentile_ns(100), 2'000'000'000);
}

}  // namespace railcosim::net
