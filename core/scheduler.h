#pragma once
// The discrete-event engine of railcosim.
//
// STEPPING CONTRACT — what happens, in which order, within one simulation run
// ---------------------------------------------------------------------------
//   loop:
//     e  <- the pending event with the smallest key (time, phase, insertion sequence)
//     if e.time > end of run: stop, now() <- end of run
//     now() <- e.time                        (time never goes backwards)
//     run e's handler                        (it may schedule or cancel events, even at now())
//     if the handler threw: stop, report EventError{time, label, cause}
//
// So within one instant t, events run phase by phase, and within a phase in the order they were
// scheduled (first scheduled, first run). The phases, in order:
//   1. link_state  attack windows opening or closing, links failing or recovering;
//   2. delivery    due GSM-R/RBC message deliveries (they see the link state of instant t);
//   3. control     discrete updates: sampling, AMETS trigger decisions, detector updates
//                  (they see every message delivered at t);
//   4. record      recording of the state at t (it sees the result of every update at t).
// An event scheduled at now() from a handler always runs in the same instant: in a later phase
// or the same phase it runs after the events already waiting there; in an earlier phase it runs
// right after the current event (its key is smaller than that of the rest of the instant).
// A handler may ask to run again (run_again): its event is then queued once more with the very
// same key, so it keeps its place (an event that stands for several consecutive ones at one
// instant yields to what must run in between: net/delivery_batches.h).
// Continuous dynamics are not events: each train agent integrates its state lazily up to now()
// when one of its events runs, so "integration to the next event" happens at the start of that
// event, before its discrete update.
//
// Cancellation is O(1): the handler is destroyed at once and its heap record becomes a tombstone
// that the queue skips when it reaches the top (and compacts away when tombstones outnumber live
// events). An EventId is a small value (8 bytes); cancelling twice, cancelling an event that
// already ran, or cancelling a default EventId is harmless and returns false. An id stays
// unambiguous for 2^38 reuses of its slot.
//
// Limits: at most 2^26 (67 million) events pending or cancelled-but-not-yet-popped at once
// (exceeding it throws std::length_error); insertion sequence numbers are renumbered, keeping the
// order, every 2^36 scheduled events.
//
// There is no global simulator: every Scheduler is an independent value, so many simulations
// can run in parallel threads of one process. A Scheduler itself is not thread-safe.
#include <cstdint>
#include <exception>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/inline_function.h"
#include "core/time.h"

namespace railcosim::core {

// The order of the four kinds of work within one instant (see the contract above).
enum class Phase : std::uint8_t { link_state = 0, delivery = 1, control = 2, record = 3 };
const char* to_string(Phase phase);

// A handle on a scheduled event: its slot in the engine and the slot's generation at the time.
struct EventId {
  static constexpr std::uint64_t kNone = ~std::uint64_t{0};
  std::uint64_t value = kNone;
  bool valid() const { return value != kNone; }
  friend bool operator==(const EventId&, const EventId&) = default;
};

// Thrown by run()/run_until()/step() when an event handler throws. The original exception is
// nested (std::rethrow_if_nested(error) retrieves it).
class EventError : public std::runtime_error {
 public:
  EventError(Time time, std::string label, const std::string& cause);
  Time time() const { return time_; }
  const std::string& label() const { return label_; }

 private:
  Time time_;
  std::string label_;
};

class Scheduler {
 public:
  using Handler = InlineFunction;

  Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;
  Scheduler(Scheduler&&) noexcept = default;
  Scheduler& operator=(Scheduler&&) noexcept = default;
  ~Scheduler();

  // Schedules `handler` at absolute time `at`. `label` names the event in error reports; it must
  // point to storage that outlives the event (a string literal). Throws std::invalid_argument if
  // `at` is before now().
  EventId schedule_at(Time at, Handler&& handler, const char* label = "event",
                      Phase phase = Phase::control);
  // Schedules after a non-negative delay from now(). Throws std::invalid_argument if `delay` is
  // negative. (Inline: most events are scheduled this way, from handlers.)
  EventId schedule_after(Time delay, Handler&& handler, const char* label = "event",
                         Phase phase = Phase::control) {
    if (delay < Time::zero()) reject_negative_delay(delay, label);
    return schedule_at(now_ + delay, std::move(handler), label, phase);
  }
  // Returns true if the event was pending and is now cancelled; false otherwise (harmless).
  bool cancel(EventId id);
  bool is_pending(EventId id) const;

  Time now() const { return now_; }
  // Number of events waiting (cancelled ones excluded).
  std::size_t pending() const { return live_; }
  std::uint64_t executed() const { return executed_; }
  // Time of the next pending event, or Time::max() when none.
  Time next_time();

  // Runs every event with time <= end, then sets now() to end (unless stop() was called, in
  // which case now() stays at the time of the last event run). Returns the number of events run.
  std::uint64_t run_until(Time end);
  // Runs until no event is pending or stop() is called.
  std::uint64_t run();
  // Runs the next event, if any. Returns false if none was pending.
  bool step();
  // Asks the current run to return after the event that is running now.
  void stop() { stop_requested_ = true; }

  // --- events that do several pieces of work (net/delivery_batches.h) ----------------------
  // Events scheduled so far. Equal counts before and after some code mean it scheduled nothing:
  // an event scheduled last can then take more work that would have been the next event.
  std::uint64_t scheduled() const { return scheduled_; }
  // For a running event that stands for several consecutive ones, after one of its pieces:
  // whether it must stop here and run_again(), because the next piece would not have run next as
  // an event of its own. That is when a pending event now orders before it (only one that its
  // handler scheduled at now() in an earlier phase can; a cancelled one may answer true too,
  // harmlessly), when stop() was called, or when it runs under step() (one event per call).
  bool should_yield() const {
    if (running_.empty()) return false;
    const Running& r = running_.back();
    return r.single || stop_requested_ ||
           (!top_is_running_ && heap_size() > 0 && before(heap()[0], r.entry));
  }
  // From the running handler: run this event once more, at its own place in the order (its
  // time, phase and sequence), after the events that now precede it. Its EventId stays valid.
  // It holds even if the handler then throws: the event runs again if the run is resumed.
  // Throws std::logic_error after the handler if that let time pass (ran later events itself).
  void run_again() {
    if (!running_.empty()) running_.back().again = true;
  }

 private:
  friend struct SchedulerTestAccess;
  // A heap record is 16 bytes: the time, and a key ordering the phase, then the insertion
  // sequence, with the slot index in the low bits (unique sequences make the slot bits irrelevant
  // to the order). Compact records matter more than the heap's arity at large populations.
  struct Entry {
    std::int64_t time;  // never negative: every event is at now() or later, and now() >= 0
    std::uint64_t key;
  };
  // (time, key) as one 128-bit number: the order of records is one unsigned comparison (two
  // instructions, no branch) instead of two compares and a branch.
  __extension__ using Order = unsigned __int128;
  static Order order_of(const Entry& e) {
    return (static_cast<Order>(static_cast<std::uint64_t>(e.time)) << 64) | e.key;
  }
  static constexpr int kSlotBits = 26;
  static constexpr int kSequenceBits = 36;
  static constexpr int kPhaseShift = kSlotBits + kSequenceBits;  // 62: two bits of phase
  static constexpr std::uint64_t kSlotMask = (std::uint64_t{1} << kSlotBits) - 1;
  static constexpr std::uint64_t kSequenceLimit = std::uint64_t{1} << kSequenceBits;
  static constexpr std::uint32_t kChunkBits = 12;
  static constexpr std::uint32_t kChunkSize = 1u << kChunkBits;
  enum class SlotState : std::uint8_t { free, pending, cancelled, running };
  // One cache line per slot: popping an event touches exactly one line of slot memory.
  struct alignas(64) Slot {
    std::uint64_t generation = 0;  // bumped when the slot is freed; part of the EventId
    const char* label = nullptr;
    Handler handler;               // 48 bytes
  };
  static_assert(sizeof(Slot) == 64, "a slot is one cache line");

  static std::uint32_t slot_of(const Entry& e) { return static_cast<std::uint32_t>(e.key & kSlotMask); }
  static bool before(const Entry& a, const Entry& b) { return order_of(a) < order_of(b); }
  Slot& slot(std::uint32_t index) { return chunks_[index >> kChunkBits][index & (kChunkSize - 1)]; }
  const Slot& slot(std::uint32_t index) const {
    return chunks_[index >> kChunkBits][index & (kChunkSize - 1)];
  }
  [[noreturn]] static void reject_negative_delay(Time delay, const char* label);
  const Slot* find(EventId id) const;
  std::uint32_t allocate_slot();
  std::uint32_t new_slot();  // the slow path of allocate_slot: a slot never used before
  void free_slot(std::uint32_t index);
  void push(Entry e);
  void pop_top();
  // The running event's record stays at the root while its handler runs (top_is_running_): the
  // handler's first schedule_at() then replaces it and sifts down once, instead of a pop and a
  // push. Anything else that reads the heap first settles that deferred pop.
  void settle_running_top() {
    if (top_is_running_) {
      top_is_running_ = false;
      pop_top();
    }
  }
  void sift_down(std::size_t hole, Entry e);
  template <bool kPrefetch>
  static std::size_t descend(Entry* h, std::size_t n, std::size_t hole);
  bool discard_tombstones_at_top();
  void compact();
  void renumber_sequences();
  // single: under step() (see should_yield).
  void execute_top(bool single = false);
  // An event whose handler is running. Handlers may run events themselves (step() from a
  // handler), hence a stack, innermost last; renumber_sequences renumbers their records too.
  struct Running {
    Entry entry;         // its heap record, queued again as it is if `again`
    bool again = false;  // run_again() was called
    bool single = false;
  };
  // After the handler: queues the record again if run_again() was called (else false).
  bool requeue_if_asked(std::uint32_t index, const Running& r);

  // Heap storage: 64-byte aligned; from 2 MiB on, aligned to and advised as transparent huge
  // pages (Linux), since at 10^6 events the descent's TLB misses cost as much as its cache misses.
  static void* allocate_records(std::size_t bytes);
  static void release_records(void* p, std::size_t bytes);
  // 64-byte aligned storage, so that with the root at kHeapOffset the four children of a node
  // (4i+1 .. 4i+4 counted from the root) always share one cache line.
  template <class T>
  struct CacheLineAllocator {
    using value_type = T;
    CacheLineAllocator() = default;
    template <class U>
    CacheLineAllocator(const CacheLineAllocator<U>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocate_records(n * sizeof(T))); }
    void deallocate(T* p, std::size_t n) { release_records(p, n * sizeof(T)); }
    friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
  };
  static constexpr std::size_t kHeapOffset = 3;  // 3 * 16 bytes: the first child group starts a line
  Entry* heap() { return heap_.data() + kHeapOffset; }
  const Entry* heap() const { return heap_.data() + kHeapOffset; }
  std::size_t heap_size() const { return heap_.size() - kHeapOffset; }

  std::vector<Entry, CacheLineAllocator<Entry>> heap_;  // 4-ary min-heap after kHeapOffset pads
  std::vector<std::unique_ptr<Slot[]>> chunks_;  // stable: a running handler may schedule events
  // Slot states live beside the slots, densely packed: the tombstone check at every pop reads a
  // byte array that stays in cache far longer than the slots themselves.
  std::vector<SlotState> states_;
  std::vector<std::uint32_t> free_slots_;
  std::uint32_t slot_count_ = 0;
  std::uint64_t sequence_ = 0;
  std::size_t live_ = 0;
  std::size_t tombstones_ = 0;
  std::uint64_t executed_ = 0;
  std::uint64_t scheduled_ = 0;
  std::vector<Running> running_;
  Time now_ = Time::zero();
  bool stop_requested_ = false;
  bool top_is_running_ = false;  // heap()[0] is the running event's record, its pop deferred
};

}  // namespace railcosim::core
