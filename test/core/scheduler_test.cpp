#include "core/scheduler.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace railcosim::core {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(Scheduler, EventsAtTheSameInstantRunByPhaseThenInsertionOrder) {
  Scheduler s;
  std::vector<std::string> order;
  const Time t = milliseconds(5);
  s.schedule_at(t, [&] { order.push_back("record-1"); }, "r1", Phase::record);
  s.schedule_at(t, [&] { order.push_back("control-1"); }, "c1", Phase::control);
  s.schedule_at(t, [&] { order.push_back("delivery-1"); }, "d1", Phase::delivery);
  s.schedule_at(t, [&] { order.push_back("control-2"); }, "c2", Phase::control);
  s.schedule_at(t, [&] { order.push_back("link-1"); }, "l1", Phase::link_state);
  s.schedule_at(t, [&] { order.push_back("delivery-2"); }, "d2", Phase::delivery);
  s.schedule_at(milliseconds(4), [&] { order.push_back("earlier"); }, "e", Phase::record);
  s.run();
  EXPECT_THAT(order, ElementsAre("earlier", "link-1", "delivery-1", "delivery-2", "control-1",
                                 "control-2", "record-1"));
}

TEST(Scheduler, AnEventScheduledNowInAnEarlierPhaseRunsRightAfterTheCurrentOne) {
  Scheduler s;
  std::vector<std::string> order;
  s.schedule_at(Time::zero(), [&] {
    order.push_back("control-1");
    s.schedule_at(s.now(), [&] { order.push_back("delivery-new"); }, "d", Phase::delivery);
    s.schedule_at(s.now(), [&] { order.push_back("control-new"); }, "c", Phase::control);
  });
  s.schedule_at(Time::zero(), [&] { order.push_back("control-2"); });
  s.run();
  EXPECT_THAT(order, ElementsAre("control-1", "delivery-new", "control-2", "control-new"));
}

TEST(Scheduler, ACancelledEventDoesNotRun) {
  Scheduler s;
  bool ran = false;
  EventId id = s.schedule_at(whole_seconds(1), [&] { ran = true; });
  EXPECT_TRUE(s.is_pending(id));
  EXPECT_TRUE(s.cancel(id));
  EXPECT_FALSE(s.is_pending(id));
  EXPECT_EQ(s.pending(), 0u);
  s.run();
  EXPECT_FALSE(ran);
}

TEST(Scheduler, CancellingTwiceAfterRunningOrADefaultIdIsHarmless) {
  Scheduler s;
  int runs = 0;
  EventId a = s.schedule_at(whole_seconds(1), [&] { ++runs; });
  EventId b = s.schedule_at(whole_seconds(2), [&] { ++runs; });
  EXPECT_TRUE(s.cancel(a));
  EXPECT_FALSE(s.cancel(a));
  s.run();
  EXPECT_EQ(runs, 1);
  EXPECT_FALSE(s.cancel(b));  // already ran
  EXPECT_FALSE(s.cancel(EventId{}));
  // A reused slot does not answer to the old id.
  EventId c = s.schedule_at(whole_seconds(3), [&] { ++runs; });
  EXPECT_FALSE(s.cancel(a));
  EXPECT_FALSE(s.cancel(b));
  EXPECT_TRUE(s.is_pending(c));
  s.run();
  EXPECT_EQ(runs, 2);
}

TEST(Scheduler, AnEventCancellingItselfWhileRunningIsHarmless) {
  Scheduler s;
  EventId self;
  int runs = 0;
  self = s.schedule_at(whole_seconds(1), [&] {
    ++runs;
    EXPECT_FALSE(s.cancel(self));
  });
  s.run();
  EXPECT_EQ(runs, 1);
}

TEST(Scheduler, ManyCancellationsAreCompactedAndTheRestStillRunInOrder) {
  Scheduler s;
  std::vector<std::int64_t> seen;
  std::vector<EventId> ids;
  for (int i = 0; i < 20000; ++i) {
    ids.push_back(s.schedule_at(nanoseconds(20000 - i), [&seen, i] { seen.push_back(i); }));
  }
  for (int i = 0; i < 20000; ++i) {
    if (i % 3 != 0) {
      EXPECT_TRUE(s.cancel(ids[i]));
    }
  }
  EXPECT_EQ(s.pending(), 6667u);
  s.run();
  ASSERT_EQ(seen.size(), 6667u);
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GT(seen[k - 1], seen[k]);
}

TEST(Scheduler, SchedulingInThePastIsRejectedWithAClearMessage) {
  Scheduler s;
  s.schedule_at(whole_seconds(2), [] {});
  s.run();
  ASSERT_EQ(s.now(), whole_seconds(2));
  try {
    s.schedule_at(whole_seconds(1), [] {}, "late sample");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "schedule_at('late sample', t=1 s): the time is before now()=2 s; schedule at "
                 "now() or later");
  }
  EXPECT_THROW(s.schedule_after(milliseconds(-1), [] {}), std::invalid_argument);
}

TEST(Scheduler, AHandlerExceptionStopsTheRunAndIsReportedWithTimeAndLabel) {
  Scheduler s;
  bool later_ran = false;
  s.schedule_at(milliseconds(1500), [] { throw std::runtime_error("observer diverged"); },
                "train 3 sample");
  s.schedule_at(whole_seconds(2), [&] { later_ran = true; });
  try {
    s.run();
    FAIL() << "expected EventError";
  } catch (const EventError& e) {
    EXPECT_EQ(e.time(), milliseconds(1500));
    EXPECT_EQ(e.label(), "train 3 sample");
    EXPECT_STREQ(e.what(), "event 'train 3 sample' at t=1.5 s failed: observer diverged");
    try {
      std::rethrow_if_nested(e);
      FAIL() << "expected the cause to be nested";
    } catch (const std::runtime_error& cause) {
      EXPECT_STREQ(cause.what(), "observer diverged");
    }
  }
  EXPECT_FALSE(later_ran);
  EXPECT_EQ(s.now(), milliseconds(1500));
  EXPECT_EQ(s.pending(), 1u);  // the run can be resumed
  s.run();
  EXPECT_TRUE(later_ran);
}

TEST(Scheduler, RunUntilRunsEventsUpToAndIncludingTheEndAndAdvancesTheClock) {
  Scheduler s;
  std::vector<int> ran;
  s.schedule_at(whole_seconds(1), [&] { ran.push_back(1); });
  s.schedule_at(whole_seconds(2), [&] { ran.push_back(2); });
  s.schedule_at(whole_seconds(3), [&] { ran.push_back(3); });
  EXPECT_EQ(s.run_until(whole_seconds(2)), 2u);
  EXPECT_THAT(ran, ElementsAre(1, 2));
  EXPECT_EQ(s.now(), whole_seconds(2));
  EXPECT_EQ(s.run_until(milliseconds(2500)), 0u);
  EXPECT_EQ(s.now(), milliseconds(2500));
  EXPECT_EQ(s.next_time(), whole_seconds(3));
}

TEST(Scheduler, StopEndsTheRunAfterTheCurrentEvent) {
  Scheduler s;
  int runs = 0;
  for (int i = 1; i <= 5; ++i) {
    s.schedule_at(whole_seconds(i), [&, i] {
      ++runs;
      if (i == 2) s.stop();
    });
  }
  s.run_until(whole_seconds(10));
  EXPECT_EQ(runs, 2);
  EXPECT_EQ(s.now(), whole_seconds(2));
  EXPECT_TRUE(s.step());
  EXPECT_EQ(runs, 3);
}

TEST(Scheduler, LargeClosuresAreStoredAndDestroyedCorrectly) {
  Scheduler s;
  auto big = std::make_shared<int>(0);
  std::array<double, 32> payload{};
  payload[31] = 7.0;
  s.schedule_at(whole_seconds(1), [big, payload] { *big += static_cast<int>(payload[31]); });
  EventId cancelled = s.schedule_at(whole_seconds(2), [big, payload] { *big += 100; });
  EXPECT_EQ(big.use_count(), 3);
  s.cancel(cancelled);
  EXPECT_EQ(big.use_count(), 2);  // a cancelled handler is destroyed at once
  s.run();
  EXPECT_EQ(*big, 7);
  EXPECT_EQ(big.use_count(), 1);
}

}  // namespace
}  // namespace railcosim::core

namespace railcosim::core {

// Reaches into the scheduler to exercise what would otherwise take 2^36 events.
struct SchedulerTestAccess {
  static void set_sequence(Scheduler& s, std::uint64_t value) { s.sequence_ = value; }
  static std::uint64_t sequence_limit() { return Scheduler::kSequenceLimit; }
};

namespace {

TEST(Scheduler, RenumberingSequencesKeepsTheOrderOfEqualTimeEvents) {
  Scheduler s;
  std::vector<int> order;
  SchedulerTestAccess::set_sequence(s, SchedulerTestAccess::sequence_limit() - 3);
  for (int i = 0; i < 8; ++i) {  // crosses the limit after three events
    s.schedule_at(whole_seconds(1), [&order, i] { order.push_back(i); }, "same instant");
    s.schedule_at(whole_seconds(2 + i % 2), [&order, i] { order.push_back(100 + i); });
  }
  s.run();
  EXPECT_THAT(order, ElementsAre(0, 1, 2, 3, 4, 5, 6, 7, 100, 102, 104, 106, 101, 103, 105, 107));
}

TEST(Scheduler, AnIdOfAFreedAndReusedSlotNeverCancelsTheNewEvent) {
  Scheduler s;
  EventId old_id = s.schedule_at(whole_seconds(1), [] {});
  s.run();
  for (int i = 0; i < 1000; ++i) {  // the same slot is reused each time
    EventId fresh = s.schedule_after(milliseconds(1), [] {});
    EXPECT_FALSE(s.cancel(old_id));
    EXPECT_TRUE(s.is_pending(fresh));
    s.run();
    old_id = fresh;
  }
}

TEST(Scheduler, ACancelledEventsSlotIsNotReusedWhileItsRecordIsQueued) {
  // Equal-time order must survive cancellations: a new event must never inherit the queue
  // position of a cancelled one.
  Scheduler s;
  std::vector<int> order;
  EventId doomed = s.schedule_at(whole_seconds(1), [&] { order.push_back(-1); });
  s.schedule_at(whole_seconds(1), [&] { order.push_back(1); });
  ASSERT_TRUE(s.cancel(doomed));
  s.schedule_at(whole_seconds(1), [&] { order.push_back(2); });
  s.run();
  EXPECT_THAT(order, ElementsAre(1, 2));
}


// --- the running event's record stays at the root while its handler runs ------------------
// (the handler's first schedule_at() replaces it; everything else settles the deferred pop first)

TEST(Scheduler, AHandlerSchedulingNothingOneOrTwoEventsKeepsTheOrder) {
  Scheduler s;
  std::vector<std::string> order;
  s.schedule_at(whole_seconds(1), [&] { order.push_back("none"); });
  s.schedule_at(whole_seconds(2), [&] {
    order.push_back("one");
    s.schedule_at(milliseconds(2500), [&] { order.push_back("one's"); });
  });
  s.schedule_at(whole_seconds(3), [&] {
    order.push_back("two");
    s.schedule_at(whole_seconds(5), [&] { order.push_back("two's later"); });
    s.schedule_at(s.now(), [&] { order.push_back("two's now"); });
  });
  s.schedule_at(whole_seconds(4), [&] { order.push_back("four"); });
  EXPECT_EQ(s.run(), 7u);
  EXPECT_THAT(order, ElementsAre("none", "one", "one's", "two", "two's now", "four", "two's later"));
  EXPECT_EQ(s.pending(), 0u);
  EXPECT_EQ(s.next_time(), Time::max());
}

TEST(Scheduler, AnEventScheduledFromAHandlerBeforeAllOthersRunsNext) {
  Scheduler s;
  std::vector<std::string> order;
  s.schedule_at(Time::zero(), [&] {
    order.push_back("control");
    s.schedule_at(s.now(), [&] { order.push_back("link"); }, "l", Phase::link_state);
  }, "c", Phase::control);
  s.schedule_at(Time::zero(), [&] { order.push_back("record"); }, "r", Phase::record);
  s.run();
  EXPECT_THAT(order, ElementsAre("control", "link", "record"));
}

TEST(Scheduler, NextTimeAndPendingInsideAHandlerSeeTheOtherEventsOnly) {
  Scheduler s;
  std::vector<Time> seen;
  EventId self;
  self = s.schedule_at(whole_seconds(1), [&] {
    EXPECT_FALSE(s.is_pending(self));
    EXPECT_EQ(s.pending(), 1u);
    seen.push_back(s.next_time());  // not the running event's own time
    s.schedule_at(milliseconds(1500), [&] { seen.push_back(s.next_time()); });
    seen.push_back(s.next_time());
  });
  s.schedule_at(whole_seconds(2), [&] { seen.push_back(s.next_time()); });
  s.run();
  EXPECT_THAT(seen, ElementsAre(whole_seconds(2), milliseconds(1500), whole_seconds(2), Time::max()));
}

TEST(Scheduler, AHandlerCancellingTheNextEventOrItsOwnNewEventIsHonoured) {
  Scheduler s;
  std::vector<std::string> order;
  EventId next = s.schedule_at(whole_seconds(2), [&] { order.push_back("cancelled"); });
  s.schedule_at(whole_seconds(1), [&] {
    order.push_back("first");
    EXPECT_TRUE(s.cancel(next));
    EventId mine = s.schedule_at(s.now(), [&] { order.push_back("cancelled too"); });
    EXPECT_TRUE(s.cancel(mine));
    s.schedule_at(whole_seconds(3), [&] { order.push_back("kept"); });
  });
  s.run();
  EXPECT_THAT(order, ElementsAre("first", "kept"));
  EXPECT_EQ(s.pending(), 0u);
}

TEST(Scheduler, AHandlerThrowingAfterSchedulingKeepsItsNewEventAndTheRunResumes) {
  Scheduler s;
  std::vector<std::string> order;
  s.schedule_at(whole_seconds(1), [&] {
    order.push_back("thrower");
    s.schedule_at(whole_seconds(3), [&] { order.push_back("its successor"); });
    throw std::runtime_error("boom");
  }, "thrower");
  s.schedule_at(whole_seconds(2), [&] { throw std::runtime_error("second"); }, "plain thrower");
  s.schedule_at(whole_seconds(4), [&] { order.push_back("last"); });
  EXPECT_THROW(s.run(), EventError);
  EXPECT_EQ(s.pending(), 3u);
  EXPECT_EQ(s.next_time(), whole_seconds(2));
  EXPECT_THROW(s.run(), EventError);  // the one that scheduled nothing
  EXPECT_EQ(s.pending(), 2u);
  EXPECT_EQ(s.next_time(), whole_seconds(3));
  s.run();
  EXPECT_THAT(order, ElementsAre("thrower", "its successor", "last"));
}

TEST(Scheduler, ACompactionTriggeredInsideAHandlerKeepsTheOrder) {
  Scheduler s;
  std::vector<int> seen;
  std::vector<EventId> ids;
  for (int i = 0; i < 6000; ++i) {
    ids.push_back(s.schedule_at(whole_seconds(2) + nanoseconds(i), [&seen, i] { seen.push_back(i); }));
  }
  s.schedule_at(whole_seconds(1), [&] {
    seen.push_back(-1);
    for (int i = 0; i < 6000; ++i) {  // 5000 tombstones > 1000 live: compacts while running
      if (i % 6 != 0) {
        ASSERT_TRUE(s.cancel(ids[i]));
      }
    }
    EXPECT_EQ(s.pending(), 1000u);
    s.schedule_at(s.now(), [&seen] { seen.push_back(-2); }, "now", Phase::link_state);
    s.schedule_at(whole_seconds(3), [&seen] { seen.push_back(-3); });
  });
  s.run();
  ASSERT_EQ(seen.size(), 1003u);
  EXPECT_EQ(seen[0], -1);
  EXPECT_EQ(seen[1], -2);
  for (std::size_t k = 2; k < 1002; ++k) EXPECT_EQ(seen[k], static_cast<int>(6 * (k - 2)));
  EXPECT_EQ(seen[1002], -3);
}

TEST(Scheduler, RenumberingTriggeredByAHandlersScheduleKeepsTheOrder) {
  Scheduler s;
  std::vector<int> order;
  s.schedule_at(whole_seconds(1), [&] { order.push_back(2); });
  s.schedule_at(whole_seconds(1), [&] { order.push_back(3); });
  s.schedule_at(Time::zero(), [&] {
    order.push_back(0);
    SchedulerTestAccess::set_sequence(s, SchedulerTestAccess::sequence_limit());
    s.schedule_at(whole_seconds(1), [&] { order.push_back(4); });
    s.schedule_at(Time::zero(), [&] { order.push_back(1); });
  });
  s.run();
  EXPECT_THAT(order, ElementsAre(0, 1, 2, 3, 4));
}

// --- an event that does several pieces of work (run_again, should_yield, scheduled) -------
// A batch stands for consecutive events at one instant and phase: it must run its pieces where
// those events would have run, also when a piece schedules something that precedes the next.

// Pieces as separate events or as one batch; piece i may schedule, at now(), an event in phase
// `phase_of[i]` (or none: -1). Returns the order of what ran.
std::vector<std::string> pieces(bool batched, const std::vector<int>& phase_of) {
  Scheduler s;
  std::vector<std::string> order;
  const Time t = milliseconds(7);
  auto piece = [&](std::size_t i) {
    order.push_back("piece " + std::to_string(i));
    if (phase_of[i] >= 0) {
      s.schedule_at(s.now(), [&order, i] { order.push_back("after " + std::to_string(i)); },
                    "scheduled by a piece", static_cast<Phase>(phase_of[i]));
    }
  };
  s.schedule_at(t, [&] { order.push_back("delivery before"); }, "d0", Phase::delivery);
  std::size_t next = 0;
  if (batched) {
    s.schedule_at(t, [&] {
      while (next < phase_of.size()) {
        piece(next++);
        if (next < phase_of.size() && s.should_yield()) {
          s.run_again();
          return;
        }
      }
    }, "batch", Phase::delivery);
  } else {
    for (std::size_t i = 0; i < phase_of.size(); ++i) {
      s.schedule_at(t, [&piece, i] { piece(i); }, "piece", Phase::delivery);
    }
  }
  s.schedule_at(t, [&] { order.push_back("delivery after"); }, "d1", Phase::delivery);
  s.schedule_at(t, [&] { order.push_back("control"); }, "c", Phase::control);
  s.run();
  return order;
}

TEST(Scheduler, AnEventRunAgainKeepsItsPlaceAmongTheEventsItStandsFor) {
  const std::vector<std::vector<int>> cases = {
      {-1, -1, -1, -1},  // nothing scheduled: one run
      {0, -1, 0, 0},     // link_state events at now() precede the next piece
      {1, 2, 3, -1},     // later phases and the same one: after every piece
      {0, 1, 0, 2, 3, 0},
  };
  for (const auto& c : cases) {
    const std::vector<std::string> separate = pieces(false, c);
    EXPECT_EQ(pieces(true, c), separate);
  }
  EXPECT_THAT(pieces(true, {0, -1}),
              ElementsAre("delivery before", "piece 0", "after 0", "piece 1", "delivery after",
                          "control"));
}

TEST(Scheduler, ShouldYieldOnlyForAnEarlierEventAStopOrAStep) {
  Scheduler s;
  EXPECT_FALSE(s.should_yield());
  std::vector<bool> seen;
  s.schedule_at(whole_seconds(1), [&] {
    seen.push_back(s.should_yield());  // nothing scheduled
    s.schedule_at(whole_seconds(2), [] {}, "later", Phase::link_state);
    s.schedule_at(s.now(), [] {}, "same phase", Phase::delivery);
    seen.push_back(s.should_yield());
    s.schedule_at(s.now(), [] {}, "earlier phase", Phase::link_state);
    seen.push_back(s.should_yield());
  }, "d", Phase::delivery);
  s.schedule_at(whole_seconds(3), [&] {
    seen.push_back(s.should_yield());
    s.stop();
    seen.push_back(s.should_yield());
  });
  s.schedule_at(whole_seconds(4), [&] { seen.push_back(s.should_yield()); });
  s.run();
  EXPECT_TRUE(s.step());  // the event at 4 s, under step()
  EXPECT_THAT(seen, ElementsAre(false, false, true, false, true, true));
}

TEST(Scheduler, AnEventRunAgainByOneThatRunsAnotherWithStepKeepsItsOwnPlace) {
  Scheduler s;
  std::vector<std::string> order;
  int runs = 0;
  s.schedule_at(Time::zero(), [&] {
    order.push_back("outer " + std::to_string(++runs));
    if (runs == 1) {
      s.run_again();
      s.step();  // runs the inner event, which must not inherit the request
      order.push_back(s.should_yield() ? "yield" : "no yield");  // the outer one's again
    }
  });
  s.schedule_at(Time::zero(), [&] { order.push_back("inner"); });
  s.schedule_at(Time::zero(), [&] { order.push_back("last"); });
  s.run();
  EXPECT_THAT(order, ElementsAre("outer 1", "inner", "no yield", "outer 2", "last"));
  EXPECT_EQ(s.pending(), 0u);
}

TEST(Scheduler, RunAgainAfterAHandlerLetTimePassIsRefused) {
  Scheduler s;
  s.schedule_at(whole_seconds(1), [] {});
  s.schedule_at(Time::zero(), [&] {
    s.run_again();
    s.step();  // runs the event at 1 s: the clock is past this event's instant
  });
  try {
    s.run();
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("instant has passed"));
  }
  EXPECT_EQ(s.pending(), 0u);  // the refused event is gone, its slot free: the engine goes on
  int later = 0;
  s.schedule_after(milliseconds(1), [&] { ++later; });
  EXPECT_EQ(s.run(), 1u);
  EXPECT_EQ(later, 1);
}

TEST(Scheduler, ScheduledCountsEveryScheduleAndRunAgainSchedulesNothing) {
  Scheduler s;
  EXPECT_EQ(s.scheduled(), 0u);
  int runs = 0;
  std::uint64_t inside = 0;
  const EventId id = s.schedule_at(whole_seconds(1), [&] {
    if (++runs == 1) {
      s.schedule_at(s.now(), [] {}, "l", Phase::link_state);
      inside = s.scheduled();
      s.run_again();
    }
  });
  s.schedule_at(whole_seconds(1), [] {});
  EXPECT_EQ(s.scheduled(), 2u);
  EXPECT_TRUE(s.step());   // the event, which runs again
  EXPECT_EQ(inside, 3u);
  EXPECT_TRUE(s.is_pending(id));
  EXPECT_EQ(s.pending(), 3u);
  EXPECT_EQ(s.run(), 3u);  // the link_state event, the event again, the other one
  EXPECT_EQ(runs, 2);
  EXPECT_EQ(s.scheduled(), 3u);
}

TEST(Scheduler, AnEventToRunAgainCanBeCancelledBeforeItDoes) {
  Scheduler s;
  int runs = 0;
  EventId id;
  id = s.schedule_at(whole_seconds(1), [&] {
    ++runs;
    s.schedule_at(s.now(), [&] { EXPECT_TRUE(s.cancel(id)); }, "canceller", Phase::link_state);
    s.run_again();
  });
  s.run();
  EXPECT_EQ(runs, 1);
  EXPECT_EQ(s.pending(), 0u);
}

TEST(Scheduler, AHandlerThrowingAfterRunAgainRunsAgainWhenTheRunResumes) {
  Scheduler s;
  int runs = 0;
  s.schedule_at(whole_seconds(1), [&] {
    if (++runs == 1) {
      s.run_again();
      throw std::runtime_error("boom");
    }
  });
  s.schedule_at(whole_seconds(1), [&] { runs += 10; });
  EXPECT_THROW(s.run(), EventError);
  EXPECT_EQ(s.pending(), 2u);
  EXPECT_EQ(s.run(), 2u);
  EXPECT_EQ(runs, 12);
}

TEST(Scheduler, RenumberingWhileAnEventWillRunAgainKeepsItsPlace) {
  Scheduler s;
  std::vector<std::string> order;
  s.schedule_at(whole_seconds(1), [&] { order.push_back("before"); }, "b", Phase::delivery);
  int runs = 0;
  s.schedule_at(whole_seconds(1), [&] {
    order.push_back("batch " + std::to_string(++runs));
    if (runs == 1) {
      SchedulerTestAccess::set_sequence(s, SchedulerTestAccess::sequence_limit());
      s.schedule_at(s.now(), [&] { order.push_back("same phase"); }, "s", Phase::delivery);
      s.schedule_at(s.now(), [&] { order.push_back("link"); }, "l", Phase::link_state);
      s.run_again();
    }
  }, "batch", Phase::delivery);
  s.schedule_at(whole_seconds(1), [&] { order.push_back("after"); }, "a", Phase::delivery);
  s.run();
  EXPECT_THAT(order, ElementsAre("before", "batch 1", "link", "batch 2", "after", "same phase"));
}

// Random handlers that schedule 0-3 events (many at now(), in random phases), cancel random
// events, ask for next_time() and trigger compactions, checked against a reference queue ordered
// by (time, phase, insertion sequence).
// 300 000 pending records (4.8 MB): the heap storage grows past 2 MiB, where it is allocated
// aligned to and advised as transparent huge pages, and is reallocated across that size.
TEST(Scheduler, AHeapBeyondTwoMebibytesKeepsTheOrder) {
  Scheduler s;
  std::mt19937_64 rng(11);
  constexpr int kEvents = 300000;
  std::vector<std::int64_t> ran;
  ran.reserve(kEvents);
  for (int i = 0; i < kEvents; ++i) {
    const Time at = nanoseconds(static_cast<std::int64_t>(rng() % 1000000));
    s.schedule_at(at, [&ran, &s] { ran.push_back(s.now().ns()); });
  }
  EXPECT_EQ(s.pending(), static_cast<std::size_t>(kEvents));
  EXPECT_EQ(s.run(), static_cast<std::uint64_t>(kEvents));
  ASSERT_EQ(ran.size(), static_cast<std::size_t>(kEvents));
  EXPECT_TRUE(std::is_sorted(ran.begin(), ran.end()));
}

TEST(Scheduler, RandomHandlersRunExactlyInTheOrderOfTheContract) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    Scheduler s;
    std::mt19937_64 rng(seed);
    using Key = std::tuple<std::int64_t, int, std::uint64_t>;  // time, phase, sequence
    std::map<Key, EventId> reference;
    std::vector<Key> keys;  // by sequence
    std::uint64_t ran = 0;
    std::size_t others = 1;  // the mass cancellation below, pending but not in the reference
    bool failed = false;
    std::function<void(std::uint64_t)> body;
    auto add = [&](Time at, Phase phase) {
      const std::uint64_t seq = keys.size();
      const Key key{at.ns(), static_cast<int>(phase), seq};
      keys.push_back(key);
      reference[key] = s.schedule_at(at, [&body, seq] { body(seq); }, "random", phase);
    };
    body = [&](std::uint64_t seq) {
      ++ran;
      if (reference.empty() || std::get<2>(reference.begin()->first) != seq) failed = true;
      reference.erase(keys[seq]);
      if (s.now().ns() != std::get<0>(keys[seq])) failed = true;
      const int actions = static_cast<int>(rng() % 4);
      for (int a = 0; a < actions; ++a) {
        const std::uint64_t r = rng() % 16;
        if (r < 9 && keys.size() < 40000) {
          const Time at = r < 4 ? s.now() : s.now() + nanoseconds(static_cast<std::int64_t>(rng() % 1000));
          add(at, static_cast<Phase>(rng() % 4));
        } else if (r < 14 && !reference.empty()) {
          auto it = reference.lower_bound(keys[rng() % keys.size()]);
          if (it == reference.end()) it = reference.begin();
          if (!s.cancel(it->second)) failed = true;
          reference.erase(it);
        } else {
          const Time expected =
              reference.empty() ? Time::max() : Time::from_ns(std::get<0>(reference.begin()->first));
          if (s.next_time() != expected) failed = true;
        }
      }
      if (s.pending() != reference.size() + others) failed = true;
    };
    for (int i = 0; i < 12000; ++i) {
      add(nanoseconds(static_cast<std::int64_t>(rng() % 5000)), static_cast<Phase>(rng() % 4));
    }
    // Mass cancellations now and then make the tombstones outnumber the live events.
    s.schedule_at(nanoseconds(2500), [&] {
      others = 0;
      std::vector<EventId> doomed;
      for (const auto& [key, id] : reference) doomed.push_back(id);
      EXPECT_GT(doomed.size(), 4800u);  // enough for a compaction, with the root still deferred
      for (std::size_t k = 0; k < doomed.size(); ++k) {
        if (k % 8 != 0) {
          EXPECT_TRUE(s.cancel(doomed[k]));
        }
      }
      for (auto it = reference.begin(); it != reference.end();) {
        it = s.is_pending(it->second) ? std::next(it) : reference.erase(it);
      }
      for (int i = 0; i < 5000; ++i) {
        add(s.now() + nanoseconds(static_cast<std::int64_t>(rng() % 5000)), static_cast<Phase>(rng() % 4));
      }
    }, "mass cancel", Phase::record);
    s.run();
    EXPECT_FALSE(failed) << "seed " << seed;
    EXPECT_TRUE(reference.empty()) << "seed " << seed;
    EXPECT_GT(ran, 5000u);
  }
}

}  // namespace
}  // namespace railcosim::core
