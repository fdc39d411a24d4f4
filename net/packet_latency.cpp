#include "net/packet_latency.h"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace railcosim::net {

namespace {
constexpr std::uint64_t kSub = std::uint64_t{1} << LatencyHistogram::kSubBits;
}  // namespace

std::uint32_t LatencyHistogram::bucket_of(std::int64_t ns) {
  const std::uint64_t v = ns < 0 ? 0 : static_cast<std::uint64_t>(ns);
  if (v < kSub) return static_cast<std::uint32_t>(v);
  const int shift = std::bit_width(v) - 1 - kSubBits;  // >= 0
  const std::uint64_t mantissa = v >> shift;           // in [kSub, 2 kSub)
  return static_cast<std::uint32_t>((static_cast<std::uint64_t>(shift) + 1) * kSub + (mantissa - kSub));
}

std::int64_t LatencyHistogram::bucket_lower(std::uint32_t bucket) {
  if (bucket < kSub) return bucket;
  const std::uint64_t shift = bucket / kSub - 1;
  const std::uint64_t mantissa = kSub + bucket % kSub;
  return static_cast<std::int64_t>(mantissa << shift);
}

std::int64_t LatencyHistogram::bucket_width(std::uint32_t bucket) {
  if (bucket < kSub) return 1;
  return std::int64_t{1} << (bucket / kSub - 1);
}

LatencyHistogram::LatencyHistogram(const LatencyHistogram& o)
    : first_(o.first_), size_(o.size_), count_(o.count_), min_(o.min_), max_(o.max_) {
  if (o.counts_) {
    counts_ = std::make_unique<std::uint64_t[]>(size_);
    std::copy(o.counts_.get(), o.counts_.get() + size_, counts_.get());
  }
}

LatencyHistogram& LatencyHistogram::operator=(const LatencyHistogram& o) {
  if (this != &o) *this = LatencyHistogram(o);
  return *this;
}

void LatencyHistogram::add_to_bucket(std::uint32_t bucket, std::uint64_t n) {
  if (!counts_) {
    if (count_ == 0 || bucket == first_) {  // still one bucket
      first_ = bucket;
      count_ += n;
      return;
    }
    counts_ = std::make_unique<std::uint64_t[]>(1);  // bucket first_; the new one is added below
    counts_[0] = count_;
    size_ = 1;
  }
  if (bucket < first_ || bucket - first_ >= size_) {
    const std::uint32_t lo = std::min(bucket, first_);
    const std::uint32_t hi = std::max(bucket, first_ + size_ - 1);
    auto grown = std::make_unique<std::uint64_t[]>(hi - lo + 1);  // zeroed
    std::copy(counts_.get(), counts_.get() + size_, grown.get() + (first_ - lo));
    counts_ = std::move(grown);
    first_ = lo;
    size_ = hi - lo + 1;
  }
  counts_[bucket - first_] += n;
  count_ += n;
}

void LatencyHistogram::add(std::int64_t ns) {
  ns = std::max<std::int64_t>(ns, 0);
  min_ = count_ == 0 ? ns : std::min(min_, ns);
  max_ = count_ == 0 ? ns : std::max(max_, ns);
  add_to_bucket(bucket_of(ns), 1);
}

void LatencyHistogram::merge(const LatencyHistogram& other) {
  if (other.count_ == 0) return;
  min_ = count_ == 0 ? other.min_ : std::min(min_, other.min_);
  max_ = count_ == 0 ? other.max_ : std::max(max_, other.max_);
  if (!other.counts_) add_to_bucket(other.first_, other.count_);
  for (std::uint32_t i = 0; i < other.size_; ++i) {
    if (other.counts_[i] != 0) add_to_bucket(other.first_ + i, other.counts_[i]);
  }
}

std::int64_t LatencyHistogram::percentile_ns(unsigned percent) const {
  if (percent > 100) throw std::invalid_argument("LatencyHistogram: percentile above 100");
  if (count_ == 0) return 0;
  // Nearest rank, in integers: ceil(percent * n / 100), at least 1.
  const std::uint64_t rank = std::max<std::uint64_t>(1, (percent * count_ + 99) / 100);
  if (rank == count_) return max_;
  if (!counts_) return std::clamp(bucket_lower(first_) + bucket_width(first_) / 2, min_, max_);
  std::uint64_t seen = 0;
  for (std::uint32_t i = 0; i < size_; ++i) {
    seen += counts_[i];
    if (seen >= rank) {
      const auto b = first_ + i;
      const std::int64_t mid = bucket_lower(b) + bucket_width(b) / 2;
      return std::clamp(mid, min_, max_);
    }
  }
  return max_;
}

}  // namespace railcosim::net
