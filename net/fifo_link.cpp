#include "net/fifo_link.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace railcosim::net {

core::Time serialization_time(std::uint64_t bytes, std::uint64_t rate_bps) {
  if (rate_bps == 0) return core::Time::zero();
  // bits * 1e9 / rate, rounded half up, exactly, in 128-bit arithmetic: bits < 2^67, so
  // bits * 1e9 < 2^97 and 2 * (that) + rate < 2^99, for every uint64 rate (no wrap of 2 * rate
  // to 0, which divided by zero for rates >= 2^63 bit/s, and no overflow of 2 * rem * 1e9 above
  // 9.2 Gbit/s). A result beyond core::Time's range throws instead of wrapping.
  __extension__ using u128 = unsigned __int128;
  const u128 scaled = static_cast<u128>(bytes) * 8u * 1'000'000'000u;
  const u128 ns = (2u * scaled + rate_bps) / (2u * static_cast<u128>(rate_bps));
  if (ns > static_cast<u128>(std::numeric_limits<std::int64_t>::max())) {
    throw std::overflow_error("serialization_time: " + std::to_string(bytes) + " bytes at " + std::to_string(rate_bps) +
                              " bit/s take longer than simulated time can hold (+-292 years)");
  }
  return core::Time::from_ns(static_cast<std::int64_t>(ns));
}

void FifoLink::expire(core::Time now) {
  // A packet finishing exactly at `now` is still in transmission (see the header).
  const std::size_t mask = ring_.size() - 1;
  while (count_ > 0 && ring_[head_] < now) {
    head_ = static_cast<std::uint32_t>((head_ + 1) & mask);
    --count_;
  }
}

void FifoLink::push_finish(core::Time t) {
  if (count_ == ring_.size()) {  // full (or never used): double, oldest first
    std::vector<core::Time> grown(ring_.empty() ? 2 : 2 * ring_.size());
    for (std::uint32_t i = 0; i < count_; ++i) grown[i] = ring_[(head_ + i) & (ring_.size() - 1)];
    ring_ = std::move(grown);
    head_ = 0;
  }
  ring_[(head_ + count_) & (ring_.size() - 1)] = t;
  ++count_;
}

std::uint32_t FifoLink::waiting(core::Time now) {
  if (capacity_ == kUnlimited) throw std::logic_error("FifoLink::waiting: a link of unlimited capacity keeps no backlog");
  expire(now);
  return count_ == 0 ? 0u : count_ - 1;
}

std::optional<FifoLink::Admitted> FifoLink::offer(core::Time now, std::uint64_t bytes,
                                                  core::Time extra) {
  if (capacity_ != kUnlimited) {
    expire(now);
    if (count_ > 0 && count_ - 1 >= capacity_) {
      ++overflows_;
      return std::nullopt;
    }
  }
  // Offers come in non-decreasing time, so with nothing in the link last_finish_ < now: the
  // start is the same with or without the backlog at hand.
  Admitted a;
  a.start = std::max(now, last_finish_);
  a.finish = a.start + serialization_time(bytes, rate_bps_) + extra;
  a.arrival = a.finish + propagation_;
  last_finish_ = a.finish;
  if (capacity_ != kUnlimited) push_finish(a.finish);
  ++admitted_;
  return a;
}

}  // namespace railcosim::net
