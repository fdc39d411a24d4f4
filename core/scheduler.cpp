#include "core/scheduler.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace railcosim::core {

namespace {
const char* name_or_default(const char* label) { return label ? label : "event"; }
}  // namespace

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::link_state: return "link_state";
    case Phase::delivery: return "delivery";
    case Phase::control: return "control";
    case Phase::record: return "record";
  }
  return "unknown";
}

EventError::EventError(Time time, std::string label, const std::string& cause)
    : std::runtime_error("event '" + label + "' at t=" + time.to_string() + " s failed: " + cause),
      time_(time),
      label_(std::move(label)) {}

Scheduler::Scheduler() : heap_(kHeapOffset, Entry{0, 0}) {}
Scheduler::~Scheduler() = default;

// --- slots ----------------------------------------------------------------------------------
// A slot holds one event's handler from schedule_at() until its heap record is popped (run or
// discarded as a tombstone) or compacted away. Freeing it only then means no heap record ever
// points to a reused slot, so records need no generation of their own.

inline std::uint32_t Scheduler::allocate_slot() {
  if (free_slots_.empty()) return new_slot();
  const std::uint32_t index = free_slots_.back();
  free_slots_.pop_back();
  return index;
}

std::uint32_t Scheduler::new_slot() {
  if (slot_count_ > kSlotMask) {
    throw std::length_error("Scheduler: more than 2^26 events pending at once");
  }
  if ((slot_count_ & (kChunkSize - 1)) == 0) chunks_.push_back(std::make_unique<Slot[]>(kChunkSize));
  states_.push_back(SlotState::free);
  return slot_count_++;
}

inline void Scheduler::free_slot(std::uint32_t index) {
  Slot& s = slot(index);
  s.handler.reset();
  states_[index] = SlotState::free;
  ++s.generation;
  free_slots_.push_back(index);
}

const Scheduler::Slot* Scheduler::find(EventId id) const {
  if (!id.valid()) return nullptr;
  const auto index = static_cast<std::uint32_t>(id.value & kSlotMask);
  if (index >= slot_count_) return nullptr;
  const Slot& s = slot(index);
  return s.generation == (id.value >> kSlotBits) ? &s : nullptr;
}

// --- scheduling -----------------------------------------------------------------------------

EventId Scheduler::schedule_at(Time at, Handler&& handler, const char* label, Phase phase) {
  if (at < now_) {
    throw std::invalid_argument(std::string("schedule_at('") + name_or_default(label) +
                                "', t=" + at.to_string() + " s): the time is before now()=" +
                                now_.to_string() + " s; schedule at now() or later");
  }
  if (!handler) {
    throw std::invalid_argument(std::string("schedule_at('") + name_or_default(label) +
                                "'): the handler is empty");
  }
  if (sequence_ == kSequenceLimit) {
    settle_running_top();
    renumber_sequences();
  }
  const std::uint32_t index = allocate_slot();
  Slot& s = slot(index);
  s.handler = std::move(handler);
  s.label = label;
  states_[index] = SlotState::pending;
  const Entry e{at.ns(), (static_cast<std::uint64_t>(phase) << kPhaseShift) |
                             (sequence_++ << kSlotBits) | index};
  ++scheduled_;
  if (top_is_running_) {
    // The running event's record is still at the root: the new record takes its place.
    top_is_running_ = false;
    sift_down(0, e);
  } else {
    push(e);
  }
  ++live_;
  return EventId{(s.generation << kSlotBits) | index};
}

void Scheduler::reject_negative_delay(Time delay, const char* label) {
  throw std::invalid_argument(std::string("schedule_after('") + name_or_default(label) +
                              "', delay=" + delay.to_string() +
                              " s): the delay is negative; use a delay >= 0");
}

bool Scheduler::is_pending(EventId id) const {
  const Slot* s = find(id);
  return s != nullptr && states_[id.value & kSlotMask] == SlotState::pending;
}

bool Scheduler::cancel(EventId id) {
  Slot* s = const_cast<Slot*>(find(id));
  const auto index = static_cast<std::uint32_t>(id.value & kSlotMask);
  if (s == nullptr || states_[index] != SlotState::pending) return false;
  s->handler.reset();  // release what the handler holds now, not when its record pops
  states_[index] = SlotState::cancelled;
  --live_;
  ++tombstones_;
  if (tombstones_ > 4096 && tombstones_ > live_) {
    settle_running_top();
    compact();
  }
  return true;
}

// --- the 4-ary heap -------------------------------------------------------------------------

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
}  // namespace

void* Scheduler::allocate_records(std::size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes, std::align_val_t{64});
  void* p = ::operator new(bytes, std::align_val_t{kHugePage});
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, bytes, MADV_HUGEPAGE);  // only advice: without huge pages it just runs slower
#endif
  return p;
}

void Scheduler::release_records(void* p, std::size_t bytes) {
  ::operator delete(p, std::align_val_t{bytes < kHugePage ? 64 : kHugePage});
}

// Children of i are 4i+1 .. 4i+4. The storage is 64-byte aligned and records are 16 bytes, so
// the four children of any node share one cache line.

void Scheduler::push(Entry e) {
  std::size_t hole = heap_size();
  heap_.push_back(e);
  Entry* h = heap();
  while (hole > 0) {
    const std::size_t parent = (hole - 1) >> 2;
    if (!before(e, h[parent])) break;
    h[hole] = h[parent];
    hole = parent;
  }
  h[hole] = e;
}

// Bottom-up: walk the hole down to a leaf along the smallest children, then let `e` (usually a
// large key taken from the end) climb back, which it rarely does far. Fewer comparisons than the
// classic sift-down, since `e` is not compared at every level.
namespace {
// Heaps smaller than this (in records, 64 KiB, twice the L1 data cache) stay in L1: prefetching
// the grandchildren there only costs instructions (measured: from 4096 on it pays at 10^4).
constexpr std::size_t kPrefetchFrom = 4096;
}  // namespace

template <bool kPrefetch>
std::size_t Scheduler::descend(Entry* h, std::size_t n, std::size_t hole) {
  for (;;) {
    const std::size_t first = 4 * hole + 1;
    if (first + 4 > n) break;
    if constexpr (kPrefetch) {
      // The four grandchild groups are four cache lines, one of which the next level reads:
      // fetching all of them now overlaps the misses of a large heap.
      const std::size_t grand = 4 * first + 1;
      if (grand < n) {
        for (std::size_t g = 0; g < 4; ++g) __builtin_prefetch(h + grand + 4 * g);
      }
    }
    // A tournament of the four children without branches: two independent comparisons, then
    // one. Keys are unique, so the minimum is one record whatever the order of the comparisons.
    const Order c0 = order_of(h[first]), c1 = order_of(h[first + 1]);
    const Order c2 = order_of(h[first + 2]), c3 = order_of(h[first + 3]);
    const bool right_a = c1 < c0;
    const bool right_b = c3 < c2;
    const std::size_t a = first + right_a;
    const std::size_t b = first + 2 + right_b;
    const Order va = right_a ? c1 : c0;
    const Order vb = right_b ? c3 : c2;
    // Selected by a mask that the empty asm hides from the optimizer, which would otherwise turn
    // it back into a branch that mispredicts half of the time.
    std::size_t take_b = static_cast<std::size_t>(vb < va);
    __asm__("" : "+r"(take_b));
    const std::size_t best = a ^ ((a ^ b) & (std::size_t{0} - take_b));
    h[hole] = h[best];
    hole = best;
  }
  const std::size_t first = 4 * hole + 1;
  if (first < n) {  // a last, incomplete group of children (their own children are beyond n)
    std::size_t best = first;
    for (std::size_t c = first + 1; c < n; ++c) {
      if (before(h[c], h[best])) best = c;
    }
    h[hole] = h[best];
    hole = best;
  }
  return hole;
}

void Scheduler::sift_down(std::size_t hole, Entry e) {
  Entry* h = heap();
  const std::size_t n = heap_size();
  const std::size_t start = hole;
  hole = n >= kPrefetchFrom ? descend<true>(h, n, hole) : descend<false>(h, n, hole);
  const Order key = order_of(e);
  while (hole > start) {
    const std::size_t parent = (hole - 1) >> 2;
    if (!(key < order_of(h[parent]))) break;
    h[hole] = h[parent];
    hole = parent;
  }
  h[hole] = e;
}

void Scheduler::pop_top() {
  const Entry last = heap_.back();
  heap_.pop_back();
  if (heap_size() > 0) sift_down(0, last);
}

bool Scheduler::discard_tombstones_at_top() {
  settle_running_top();
  while (heap_size() > 0) {
    const std::uint32_t index = slot_of(heap()[0]);
    if (states_[index] == SlotState::pending) return true;
    pop_top();
    free_slot(index);
    --tombstones_;
  }
  return false;
}

void Scheduler::compact() {
  const auto first = heap_.begin() + kHeapOffset;
  heap_.erase(std::remove_if(first, heap_.end(),
                             [this](const Entry& e) {
                               const std::uint32_t index = slot_of(e);
                               if (states_[index] != SlotState::cancelled) return false;
                               free_slot(index);
                               return true;
                             }),
              heap_.end());
  tombstones_ = 0;
  const std::size_t n = heap_size();
  if (n > 1) {
    for (std::size_t i = (n - 2) / 4 + 1; i-- > 0;) sift_down(i, heap()[i]);
  }
}

// Sequence numbers have 36 bits. Before they run out, renumber the pending records 0..n-1 in
// their current order: the relative order of events at the same time and phase is kept.
// The running events' records are renumbered with them, should they run again (run_again).
void Scheduler::renumber_sequences() {
  for (const Running& r : running_) heap_.push_back(r.entry);
  Entry* h = heap();
  std::size_t n = heap_size();
  std::sort(h, h + n, before);  // a sorted array is a valid heap
  const std::uint64_t keep = ~((kSequenceLimit - 1) << kSlotBits);
  for (std::size_t i = 0; i < n; ++i) {
    h[i].key = (h[i].key & keep) | (static_cast<std::uint64_t>(i) << kSlotBits);
  }
  sequence_ = n;
  for (Running& r : running_) {  // slots are unique: a running one has no other record
    const std::uint32_t slot = slot_of(r.entry);
    Entry* it = std::find_if(h, h + n, [slot](const Entry& e) { return slot_of(e) == slot; });
    r.entry = *it;
    std::copy(it + 1, h + n, it);  // still sorted: still a heap
    heap_.pop_back();
    --n;
  }
}

Time Scheduler::next_time() {
  return discard_tombstones_at_top() ? Time::from_ns(heap()[0].time) : Time::max();
}

// --- running --------------------------------------------------------------------------------

void Scheduler::execute_top(bool single) {
  const Entry top = heap()[0];
  const std::uint32_t index = slot_of(top);
  const std::size_t n = heap_size();
  if (n > 4) {
    // The next event is most likely the smallest child of the root; its slot is a random access
    // into an array beyond L1 already at 10^3 events (64 bytes each): start fetching it now, so
    // that the miss overlaps with this handler.
    const Entry* h = heap();
    std::size_t next = 1;
    for (std::size_t c = 2; c <= 4; ++c) {
      if (before(h[c], h[next])) next = c;
    }
    const std::uint32_t next_index = slot_of(h[next]);
    __builtin_prefetch(&slot(next_index));
    __builtin_prefetch(&states_[next_index]);  // read first, by the tombstone check
  }
  if (!free_slots_.empty()) __builtin_prefetch(&slot(free_slots_.back()), 1);  // likely next use
  --live_;
  now_ = Time::from_ns(top.time);
  Slot& s = slot(index);  // chunks are stable: `s` stays valid while the handler schedules
  states_[index] = SlotState::running;  // no longer pending: cancelling its id now is a no-op
  top_is_running_ = true;               // popped by the handler's first schedule_at, or below
  running_.push_back({top, false, single});
  ++executed_;
  try {
    s.handler();
  } catch (...) {
    const Running r = running_.back();
    running_.pop_back();
    settle_running_top();
    const std::string label = name_or_default(s.label);
    if (!requeue_if_asked(index, r)) free_slot(index);
    stop_requested_ = false;
    std::string cause = "unknown exception";
    try {
      throw;
    } catch (const std::exception& e) {
      cause = e.what();
    } catch (...) {
    }
    std::throw_with_nested(EventError(now_, label, cause));
  }
  const Running r = running_.back();
  running_.pop_back();
  settle_running_top();
  if (!requeue_if_asked(index, r)) free_slot(index);
}

// The same record as before (renumber_sequences keeps r.entry in step): the same place.
bool Scheduler::requeue_if_asked(std::uint32_t index, const Running& r) {
  if (!r.again) return false;
  if (r.entry.time < now_.ns()) {
    // Its handler ran later events itself (step()): queued again, time would go backwards.
    free_slot(index);
    throw std::logic_error(
        "Scheduler::run_again: the event's instant has passed (its handler ran later events)");
  }
  push(r.entry);  // first: if it throws, the slot is not left pending without a record
  states_[index] = SlotState::pending;
  ++live_;
  return true;
}

std::uint64_t Scheduler::run_until(Time end) {
  const std::uint64_t start = executed_;
  stop_requested_ = false;
  while (!stop_requested_ && discard_tombstones_at_top() && heap()[0].time <= end.ns()) {
    execute_top();
  }
  if (!stop_requested_ && end > now_) now_ = end;
  stop_requested_ = false;
  return executed_ - start;
}

std::uint64_t Scheduler::run() {
  const std::uint64_t start = executed_;
  stop_requested_ = false;
  while (!stop_requested_ && discard_tombstones_at_top()) execute_top();
  stop_requested_ = false;
  return executed_ - start;
}

bool Scheduler::step() {
  if (!discard_tombstones_at_top()) return false;
  execute_top(true);
  return true;
}

}  // namespace railcosim::core
