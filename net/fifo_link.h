#pragma once
// A point-to-point link: a finite FIFO in front of a transmitter of fixed data rate, followed by
// a fixed propagation delay. This is the building block of every GSM-R radio hop and it is the
// model validated against ns-3's PointToPointNetDevice + DropTail queue (test/net/ns3_*).
//
// For a packet of b bytes offered at time a (offers in non-decreasing time):
//   tx(b)       = round_half_up(b * 8 * 1e9 / rate_bps) ns   (0 if rate_bps == 0: unlimited)
//   start       = max(a, finish of the previous admitted packet)
//   finish      = start + tx(b) + extra             (extra: optional per-packet service extension)
//   arrival     = finish + propagation               (when the far end has received it)
// Admission: the packet is dropped (queue overflow) if `capacity` packets are already waiting,
// i.e. admitted, not finished and not in transmission. The packet in transmission does not count
// (ns-3 dequeues it before transmitting). A packet offered at exactly the finish instant of the
// one in transmission sees it still in transmission (ns-3 order when the send was scheduled
// first). capacity == kUnlimited disables the limit.
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "core/time.h"

namespace railcosim::net {

// round_half_up(bytes * 8e9 / rate_bps) ns; zero when rate_bps == 0 (unlimited rate). Exact for
// every uint64 bytes and rate (128-bit intermediate); throws std::overflow_error when the result
// does not fit core::Time (int64 ns).
core::Time serialization_time(std::uint64_t bytes, std::uint64_t rate_bps);

class FifoLink {
 public:
  static constexpr std::uint32_t kUnlimited = std::numeric_limits<std::uint32_t>::max();

  FifoLink(std::uint64_t rate_bps, core::Time propagation, std::uint32_t capacity)
      : rate_bps_(rate_bps), propagation_(propagation), capacity_(capacity) {}

  struct Admitted {
    core::Time start;    // transmission start
    core::Time finish;   // transmission end (last bit on the wire)
    core::Time arrival;  // finish + propagation
  };
  // Offers a packet at time `now`; nullopt = dropped by the full queue.
  std::optional<Admitted> offer(core::Time now, std::uint64_t bytes,
                                core::Time extra = core::Time::zero());

  // Packets waiting (not in transmission) at `now` (non-decreasing across calls with offer()).
  // Only a link of finite capacity keeps its backlog (an unlimited one needs none to admit a
  // packet: the ideal network's links, two per train); on an unlimited link this throws
  // std::logic_error.
  std::uint32_t waiting(core::Time now);
  std::uint64_t rate_bps() const { return rate_bps_; }
  core::Time propagation() const { return propagation_; }
  std::uint32_t capacity() const { return capacity_; }
  std::uint64_t admitted() const { return admitted_; }
  std::uint64_t overflows() const { return overflows_; }

 private:
  void expire(core::Time now);
  void push_finish(core::Time t);

  std::uint64_t rate_bps_;
  core::Time propagation_;
  std::uint32_t capacity_;
  // Finish times of the admitted packets not yet finished, FIFO order: a ring of ring_.size()
  // slots (a power of two, empty until the first offer), `count_` of them from `head_`; kept only
  // with a finite capacity. Not a std::deque, which allocates 512 B when constructed: a network
  // has two links per train and most hold one packet at a time (issue 12, scale).
  std::vector<core::Time> ring_;
  std::uint32_t head_ = 0;
  std::uint32_t count_ = 0;
  core::Time last_finish_ = core::Time::from_ns(std::numeric_limits<std::int64_t>::min());  // none yet
  std::uint64_t admitted_ = 0;
  std::uint64_t overflows_ = 0;
};

}  // namespace railcosim::net
