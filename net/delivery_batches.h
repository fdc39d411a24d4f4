#pragma once
// Deliveries scheduled one after the other at one instant, run as one engine event.
//
// At 10^4 trains the copies of a fleet's messages are scheduled back to back at the instant
// they are sent (the ideal network: every stage takes no time) and, as separate events, run
// back to back too: the heap's push and pop were a third of the network's cost per copy.
// add() appends a copy to the batch scheduled last if nothing at all has been scheduled since
// (Scheduler::scheduled()) and it is for the same instant; otherwise it schedules a new batch in
// Phase::delivery. A batch delivers its copies in order, each as its own event would have run:
// after each copy it yields (Scheduler::should_yield, run_again) if the next would not have been
// the next event (a delivery scheduled an event at now() in an earlier phase, stop() was called,
// or the engine runs one event per step()), and if a delivery throws, the copies after it stay
// queued (the run stops with the EventError, as it would have). So everything runs in the order
// of separate events, step() and stop() act per copy; only the count of events a run() or
// run_until() executes is smaller. The batch's EventId is never handed out: nothing can cancel
// its copies. A delivery must not run events itself (step(), run(), next_time() from deliver):
// the batch's later copies are not in the queue for it to find.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/scheduler.h"
#include "core/time.h"

namespace railcosim::net {

class DeliveryBatches {
 public:
  // deliver(item) runs for every item added, at its time; `label` names the events in errors.
  DeliveryBatches(core::Scheduler& scheduler, std::function<void(std::uint32_t)> deliver,
                  const char* label);
  DeliveryBatches(const DeliveryBatches&) = delete;
  DeliveryBatches& operator=(const DeliveryBatches&) = delete;

  // deliver(item) at `at` (>= now()), in Phase::delivery, as if scheduled as its own event now.
  void add(core::Time at, std::uint32_t item);
  // Batches scheduled so far (each one engine event).
  std::uint64_t batches_scheduled() const { return batches_scheduled_; }

 private:
  static constexpr std::uint32_t kNone = ~std::uint32_t{0};
  struct Batch {
    std::vector<std::uint32_t> items;
    std::size_t next = 0;  // items before it were delivered
  };
  void run(std::uint32_t batch);
  void close(std::uint32_t batch);  // delivered: free for reuse, no longer open

  core::Scheduler& scheduler_;
  std::function<void(std::uint32_t)> deliver_;
  const char* label_;
  std::vector<Batch> batches_;
  std::vector<std::uint32_t> free_;
  // The batch scheduled last, while it may still take items: its instant and the scheduler's
  // count right after it was scheduled.
  std::uint32_t open_ = kNone;
  core::Time open_at_;
  std::uint64_t open_mark_ = 0;
  std::uint64_t batches_scheduled_ = 0;
};

}  // namespace railcosim::net
