#pragma once
// Latency distribution of delivered packet copies in bounded memory.
//
// BUCKETS (log-linear, as HdrHistogram does): a latency v in ns below 2^kSubBits has a bucket of
// its own (exact); above, v = m * 2^s with kSubBits significant bits in m, and the bucket is
// [m * 2^s, (m + 1) * 2^s). A bucket's width is at most v / 2^kSubBits.
// PERCENTILES are nearest-rank: the p-th percentile of n values is the value of rank
// ceil(p * n / 100) (1-based) in ascending order. The histogram answers with the midpoint of the
// bucket holding that rank, clamped to [min, max]: its relative error is at most
// 2^-(kSubBits + 1) = 1/512 (about 0.2 %); it is exact below 2^kSubBits ns. min and max are exact.
// MEMORY: one counter per bucket between the smallest and the largest bucket seen (at most
// (64 - kSubBits + 1) * 2^kSubBits counters; 256 per power of two of latency actually spanned);
// none allocated while a single bucket was seen.
#include <cstdint>
#include <memory>

namespace railcosim::net {

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 8;
  static constexpr double kMaxRelativeError = 1.0 / 512.0;  // 2^-(kSubBits + 1)

  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram& other);
  LatencyHistogram(LatencyHistogram&&) noexcept = default;
  LatencyHistogram& operator=(const LatencyHistogram& other);
  LatencyHistogram& operator=(LatencyHistogram&&) noexcept = default;

  // Adds one latency in ns (>= 0; negative values count as 0).
  void add(std::int64_t ns);
  void merge(const LatencyHistogram& other);

  std::uint64_t count() const { return count_; }
  std::int64_t min_ns() const { return count_ == 0 ? 0 : min_; }
  std::int64_t max_ns() const { return count_ == 0 ? 0 : max_; }
  // Nearest-rank percentile (see above); `percent` in [0, 100]; 0 with no values.
  std::int64_t percentile_ns(unsigned percent) const;

  // Bucket index of a value and the bounds [lower, lower + width) of a bucket.
  static std::uint32_t bucket_of(std::int64_t ns);
  static std::int64_t bucket_lower(std::uint32_t bucket);
  static std::int64_t bucket_width(std::uint32_t bucket);

 private:
  // Adds n values to `bucket` (count_ included).
  void add_to_bucket(std::uint32_t bucket, std::uint64_t n);

  // While every value lies in one bucket (as all do on an ideal network), that bucket is
  // first_, holding all count_ values, and counts_ is null: no allocation per histogram (a log
  // keeps three per train: issue 12, scale). Otherwise counts_ holds size_ buckets first_ ..
  // first_ + size_ - 1. An array and its size rather than a std::vector: 40 B a histogram
  // instead of 64.
  std::uint32_t first_ = 0;
  std::uint32_t size_ = 0;
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  std::unique_ptr<std::uint64_t[]> counts_;
};

}  // namespace railcosim::net
