// Packet accounting.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <vector>

#include "core/scheduler.h"
#include "net/ideal_network.h"
#include "net/packet_log.h"

namespace railcosim::net {
namespace {

TEST(PacketLog, SuppressedAndSentSamplesAndResolvedCopiesAddUp) {
  PacketLog log(2);
  Message m;
  m.id = 7;
  m.source = 1;
  m.sent_at = core::whole_seconds(1);
  log.record_sample(core::whole_seconds(1), 1, MessageKind::state_sample, true, 7);
  log.record_sample(core::whole_seconds(2), 1, MessageKind::state_sample, false);
  const std::uint32_t link = log.add_link("radio_up:1");
  const std::size_t a = log.open_copy(m, 0);
  const std::size_t b = log.open_copy(m, 2);
  log.count_link_entry(link, 2);  // both copies enter the link
  EXPECT_EQ(log.link(link).in_flight, 2u);
  EXPECT_EQ(log.train(1).in_flight, 2u);
  EXPECT_EQ(log.check(), "");
  log.count_link_pass(link);  // a passes it, b is dropped on it
  log.deliver(a, core::milliseconds(1500));
  log.drop(b, core::milliseconds(1200), DropCause::queue, static_cast<std::int32_t>(link));
  EXPECT_EQ(log.link_entries(link), 2u);
  EXPECT_EQ(log.link_passed(link), 1u);
  EXPECT_EQ(log.link(link).in_flight, 0u);
  const Counts c = log.train(1, MessageKind::state_sample);
  EXPECT_EQ(c.samples, 2u);
  EXPECT_EQ(c.suppressed, 1u);
  EXPECT_EQ(c.sent, 1u);
  EXPECT_EQ(c.copies, c.delivered + c.dropped_total());
  EXPECT_EQ(c.latency_max_ns, 500'000'000);
  EXPECT_TRUE(log.samples().empty());  // counters only, unless keep_sample_rows(true)
  EXPECT_EQ(log.link(link).drops(DropCause::queue), 1u);
  EXPECT_EQ(log.check(), "");
  EXPECT_THROW(log.deliver(a, core::whole_seconds(3)), std::logic_error);
  std::ostringstream out;
  log.write_copies_csv(out);
  EXPECT_EQ(out.str(),
            "message_id,kind,source,destination,size_bytes,sent_at,resolved_at,outcome,latency,link,attack\n"
            "7,state_sample,1,0,0,1,1.5,delivered,0.5,,\n"
            "7,state_sample,1,2,0,1,1.2,queue,,radio_up:1,\n");
}

// What packets.pcap may write up to: the earliest resolution among the rows held (a resolved
// copy may wait behind one still in flight), without the message bodies kept for it.
TEST(PacketLog, TheEarliestResolutionHeldIgnoresCopiesInFlightAndDrainedOnes) {
  PacketLog log(3);
  log.keep_messages(true);
  Message m;
  m.id = 1;
  m.source = 1;
  m.sent_at = core::whole_seconds(1);
  EXPECT_FALSE(log.earliest_resolution_held().has_value());
  const std::size_t a = log.open_copy(m, 0);
  const std::size_t b = log.open_copy(m, 2);
  const std::size_t c = log.open_copy(m, 3);
  EXPECT_FALSE(log.earliest_resolution_held().has_value());  // all in flight
  log.deliver(c, core::milliseconds(1900));
  log.drop(b, core::milliseconds(1300), DropCause::queue);
  EXPECT_EQ(log.earliest_resolution_held(), core::milliseconds(1300));
  log.deliver(a, core::milliseconds(1700));
  EXPECT_EQ(log.earliest_resolution_held(), core::milliseconds(1300));
  log.drain_resolved([](const CopyRow&) {});
  EXPECT_FALSE(log.earliest_resolution_held().has_value());
}

TEST(PacketLog, CheckRejectsALinkWhoseCopiesDoNotBalance) {
  Message m;
  m.id = 1;
  m.source = 1;
  {
    PacketLog log(1);
    const std::uint32_t link = log.add_link("cell:0");
    const std::size_t a = log.open_copy(m, 0);
    log.drop(a, core::whole_seconds(1), DropCause::attack, static_cast<std::int32_t>(link));
    EXPECT_NE(log.check().find("without entering it"), std::string::npos) << log.check();
  }
  {
    PacketLog log(1);
    const std::uint32_t link = log.add_link("cell:0");
    const std::size_t a = log.open_copy(m, 0);
    log.count_link_entry(link, 2);  // entered twice, left once
    log.count_link_pass(link);
    log.deliver(a, core::whole_seconds(1));
    EXPECT_NE(log.check().find("still on it"), std::string::npos) << log.check();
  }
}

TEST(PacketLog, SummaryLinkRowsShowEnteredPassedAndDropped) {
  PacketLog log(1);
  Message m;
  m.id = 1;
  m.source = 1;
  const std::uint32_t link = log.add_link("radio_down:0");
  const std::size_t a = log.open_copy(m, 0);
  const std::size_t b = log.open_copy(m, 0);
  log.count_link_entry(link, 2);
  log.count_link_pass(link);
  log.deliver(a, core::whole_seconds(1));
  log.drop(b, core::whole_seconds(1), DropCause::loss, static_cast<std::int32_t>(link));
  std::ostringstream out;
  log.write_summary_csv(out);
  EXPECT_NE(out.str().find("\nlink,radio_down:0,0,0,0,2,1,0,1,0,0,0,"), std::string::npos) << out.str();
  EXPECT_EQ(log.check(), "");
}

TEST(PacketLog, IdealNetworkDeliversEveryCopyWithZeroLatency) {
  core::Scheduler s;
  IdealNetwork net(s, Topology::chain(3));
  PacketLog log(3);
  net.set_packet_log(&log);
  Message m;
  m.source = 2;
  net.broadcast(m);
  s.run();
  EXPECT_EQ(log.total().copies, 2u);
  EXPECT_EQ(log.total().delivered, 2u);
  EXPECT_EQ(log.total().latency_max_ns, 0);
  EXPECT_EQ(log.check(), "");
}

TEST(PacketLog, SampleRowsAreKeptOnlyWhenAskedFor) {
  PacketLog log(1);
  log.record_sample(core::whole_seconds(1), 1, MessageKind::state_sample, true, 3);
  EXPECT_TRUE(log.samples().empty());
  log.keep_sample_rows(true);
  log.record_sample(core::whole_seconds(2), 1, MessageKind::state_sample, false);
  ASSERT_EQ(log.samples().size(), 1u);
  EXPECT_FALSE(log.samples()[0].sent);
  EXPECT_EQ(log.train(1, MessageKind::state_sample).samples, 2u);
  EXPECT_EQ(log.train(1, MessageKind::state_sample).sent, 1u);
}

Message message(std::uint64_t id, NodeId source, core::Time sent_at) {
  Message m;
  m.id = id;
  m.source = source;
  m.sent_at = sent_at;
  return m;
}

std::vector<std::uint64_t> drained_ids(PacketLog& log, bool all = false) {
  std::vector<std::uint64_t> ids;
  const auto sink = [&](const CopyRow& r) { ids.push_back(r.message_id); };
  all ? log.drain_all(sink) : log.drain_resolved(sink);
  return ids;
}

TEST(PacketLog, DrainHandsResolvedRowsInOpenOrderAndStopsAtTheOldestInFlightOne) {
  PacketLog log(3);
  std::vector<std::size_t> c;
  for (std::uint64_t id = 0; id < 5; ++id) c.push_back(log.open_copy(message(id, 1, {}), 0));
  log.deliver(c[1], core::whole_seconds(1));
  log.drop(c[3], core::whole_seconds(1), DropCause::loss);
  EXPECT_TRUE(drained_ids(log).empty());  // copy 0 is still in flight: nothing can go
  log.deliver(c[0], core::whole_seconds(2));
  EXPECT_EQ(drained_ids(log), (std::vector<std::uint64_t>{0, 1}));  // 2 in flight stops it
  EXPECT_EQ(log.copies_drained(), 2u);
  EXPECT_EQ(log.copies().size(), 3u);
  log.deliver(c[2], core::whole_seconds(3));
  log.deliver(c[4], core::whole_seconds(3));
  EXPECT_EQ(drained_ids(log), (std::vector<std::uint64_t>{2, 3, 4}));
  EXPECT_TRUE(log.copies().empty());
  EXPECT_EQ(log.check(), "");
}

TEST(PacketLog, IndicesStayValidForDeliverAndDropAfterEarlierRowsWereDrained) {
  PacketLog log(1);
  const std::size_t a = log.open_copy(message(1, 1, {}), 0);
  log.deliver(a, core::whole_seconds(1));
  EXPECT_EQ(drained_ids(log).size(), 1u);
  const std::size_t b = log.open_copy(message(2, 1, {}), 0);
  const std::size_t c = log.open_copy(message(3, 1, {}), 0);
  EXPECT_EQ(b, 1u);
  EXPECT_EQ(c, 2u);
  log.drop(c, core::whole_seconds(2), DropCause::queue);
  ASSERT_EQ(log.copies().size(), 2u);
  EXPECT_EQ(log.copies()[1].cause, DropCause::queue);  // copies()[i] is copy copies_drained() + i
  log.deliver(b, core::whole_seconds(2));
  EXPECT_THROW(log.deliver(a, core::whole_seconds(3)), std::logic_error);  // drained already
  EXPECT_THROW(log.deliver(7, core::whole_seconds(3)), std::out_of_range);
  EXPECT_EQ(drained_ids(log), (std::vector<std::uint64_t>{2, 3}));
  EXPECT_EQ(log.copies_opened(), 3u);
  EXPECT_EQ(log.check(), "");
}

TEST(PacketLog, DrainAllHandsInFlightRowsTooAndTheCountersStillBalance) {
  PacketLog log(1);
  const std::size_t a = log.open_copy(message(1, 1, {}), 0);
  log.open_copy(message(2, 1, {}), 0);
  const std::size_t c = log.open_copy(message(3, 1, {}), 0);
  log.deliver(c, core::whole_seconds(1));
  std::vector<CopyRow> rows;
  log.drain_all([&](const CopyRow& r) { rows.push_back(r); });
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_FALSE(rows[0].resolved);
  EXPECT_FALSE(rows[1].resolved);
  EXPECT_TRUE(rows[2].delivered);
  EXPECT_TRUE(log.copies().empty());
  EXPECT_EQ(log.total().in_flight, 2u);
  EXPECT_EQ(log.check(), "");  // the drained rows' tally matches the counters
  EXPECT_THROW(log.deliver(a, core::whole_seconds(2)), std::logic_error);
}

// Random interleavings: the rows drained at arbitrary moments, concatenated, are exactly the
// rows an undrained log holds at the end, in the same order.
TEST(PacketLog, DrainingAtAnyMomentYieldsTheRowsOfAnUndrainedLogInOpenOrder) {
  std::mt19937_64 rng(5);
  PacketLog streamed(4), held(4);
  const std::uint32_t ls = streamed.add_link("radio_up:1"), lh = held.add_link("radio_up:1");
  std::vector<std::size_t> open;  // indices in flight (same in both logs)
  std::ostringstream a, b;
  const auto sink = [&](const CopyRow& r) {
    a << r.message_id << ',' << r.destination << ',' << r.resolved << ',' << r.delivered << ','
      << static_cast<int>(r.cause) << ',' << r.resolved_at.ns() << '\n';
  };
  std::size_t peak_held = 0;
  for (int step = 0; step < 5000; ++step) {
    const core::Time now = core::milliseconds(step);
    const auto action = rng() % 4;
    if (action < 2 || open.empty()) {
      const Message m = message(static_cast<std::uint64_t>(step), static_cast<NodeId>(1 + rng() % 3), now);
      const std::size_t i = streamed.open_copy(m, 0);
      EXPECT_EQ(held.open_copy(m, 0), i);
      streamed.count_link_entry(ls);
      held.count_link_entry(lh);
      open.push_back(i);
    } else {
      const std::size_t k = rng() % open.size();
      const std::size_t i = open[k];
      open.erase(open.begin() + static_cast<std::ptrdiff_t>(k));
      if (rng() % 2) {
        streamed.count_link_pass(ls);
        held.count_link_pass(lh);
        streamed.deliver(i, now);
        held.deliver(i, now);
      } else {
        streamed.drop(i, now, DropCause::queue, static_cast<std::int32_t>(ls));
        held.drop(i, now, DropCause::queue, static_cast<std::int32_t>(lh));
      }
    }
    if (rng() % 7 == 0) streamed.drain_resolved(sink);
    peak_held = std::max(peak_held, streamed.copies().size());
  }
  streamed.drain_all(sink);
  for (const CopyRow& r : held.copies()) {
    b << r.message_id << ',' << r.destination << ',' << r.resolved << ',' << r.delivered << ','
      << static_cast<int>(r.cause) << ',' << r.resolved_at.ns() << '\n';
  }
  EXPECT_EQ(a.str(), b.str());
  EXPECT_EQ(streamed.copies_drained(), held.copies().size());
  EXPECT_EQ(streamed.check(), "");
  EXPECT_EQ(held.check(), "");
  EXPECT_EQ(streamed.total().in_flight, open.size());
  EXPECT_LT(peak_held, held.copies().size());
}

TEST(PacketLog, ADropOnAnElementDeniedByAFailureWindowHasCauseFailure) {
  PacketLog log(1);
  AttackRow attack;
  attack.target = "radio:1";
  const std::uint32_t a = log.add_attack(attack);
  AttackRow failure;
  failure.target = "relay:0->1";
  failure.failure = true;
  const std::uint32_t f = log.add_attack(failure);
  const std::uint32_t link = log.add_link("relay:0->1");
  const std::size_t x = log.open_copy(message(1, 1, {}), 0);
  const std::size_t y = log.open_copy(message(1, 1, {}), 0);
  log.count_link_entry(link, 2);
  log.drop(x, core::whole_seconds(1), DropCause::attack, static_cast<std::int32_t>(link),
           static_cast<std::int32_t>(a));
  log.drop(y, core::whole_seconds(1), DropCause::attack, static_cast<std::int32_t>(link),
           static_cast<std::int32_t>(f));
  EXPECT_EQ(log.copies()[0].cause, DropCause::attack);
  EXPECT_EQ(log.copies()[1].cause, DropCause::failure);
  EXPECT_STREQ(to_string(log.copies()[1].cause), "failure");
  EXPECT_EQ(log.total().drops(DropCause::attack), 1u);
  EXPECT_EQ(log.total().drops(DropCause::failure), 1u);
  EXPECT_EQ(log.link(link).drops(DropCause::failure), 1u);
  EXPECT_EQ(log.attack_counts(f).drops(DropCause::failure), 1u);
  EXPECT_EQ(log.total().dropped_total(), 2u);
  EXPECT_EQ(log.check(), "");
}

TEST(PacketLog, LatencyPercentilesComeFromTheDeliveredCopiesOfEachSenderAndKind) {
  PacketLog log(2);
  for (int k = 1; k <= 100; ++k) {
    const std::size_t c = log.open_copy(message(static_cast<std::uint64_t>(k), 2, {}), 0);
    log.deliver(c, core::Time::from_ns(k));  // latencies 1..100 ns: exact buckets
  }
  const LatencyHistogram& h = log.latency(2, MessageKind::state_sample);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_EQ(h.percentile_ns(50), 50);
  EXPECT_EQ(h.percentile_ns(90), 90);
  EXPECT_EQ(h.percentile_ns(99), 99);
  EXPECT_EQ(h.max_ns(), 100);
  EXPECT_EQ(log.latency_total().count(), 100u);
  EXPECT_EQ(log.latency(1, MessageKind::state_sample).count(), 0u);
  EXPECT_EQ(log.check(), "");
}

// Issue 12 (scale): a network's links are registered as (prefix, index[, index]) and spelt only
// when asked; every view spells them as add_link(std::string) did.
TEST(PacketLog, LinksRegisteredByIndexAreSpeltLikeNamedOnes) {
  PacketLog log(2);
  EXPECT_EQ(log.add_link("radio_up:", 12), 0u);
  EXPECT_EQ(log.add_link("relay:", 3, 40000), 1u);
  EXPECT_EQ(log.add_link("a named link"), 2u);
  EXPECT_EQ(log.link_name(0), "radio_up:12");
  EXPECT_EQ(log.link_name(1), "relay:3->40000");
  EXPECT_EQ(log.link_name(2), "a named link");
  EXPECT_EQ(log.links(), (std::vector<std::string>{"radio_up:12", "relay:3->40000", "a named link"}));
  EXPECT_EQ(log.add_link("cell:", 0), 3u);  // after links(): the next call has it too
  ASSERT_EQ(log.links().size(), 4u);
  EXPECT_EQ(log.links()[3], "cell:0");
  EXPECT_EQ(log.link_count(), 4u);
  log.count_link_entry(1, 3);
  log.count_link_pass(1, 2);
  Message m;
  m.source = 1;
  log.drop(log.open_copy(m, 2), core::milliseconds(5), DropCause::loss, 1);
  const Counts c = log.link(1);
  EXPECT_EQ(c.copies, 3u);
  EXPECT_EQ(c.delivered, 2u);
  EXPECT_EQ(c.drops(DropCause::loss), 1u);
  EXPECT_EQ(c.in_flight, 0u);
  std::ostringstream summary;
  log.write_summary_csv(summary);
  EXPECT_NE(summary.str().find("\nlink,relay:3->40000,0,0,0,3,2,0,1,0,0,0,0,0\n"), std::string::npos) << summary.str();
  EXPECT_EQ(log.check(), "");
}

}  // namespace
// Issue 12 (scale): the log keeps per train and per link only what is not derived (in_flight,
// suppressed, delivered, the latency maximum) and drop counters from a first drop on; the Counts
// it answers are those of every copy all the same.
TEST(PacketLog, DerivedCountersMatchTheCopiesOfEveryTrainAndLink) {
  PacketLog log(3);
  const std::uint32_t up = log.add_link("radio_up:", 1);
  const std::uint32_t relay = log.add_link("relay:", 1, 2);
  std::vector<std::size_t> rows;
  for (std::uint64_t id = 1; id <= 4; ++id) {
    Message m;
    m.id = id;
    m.source = id <= 2 ? 1 : 3;
    m.kind = id == 4 ? MessageKind::estimate : MessageKind::state_sample;
    m.sent_at = core::whole_seconds(static_cast<std::int64_t>(id));
    log.record_sample(m.sent_at, m.source, m.kind, true, id);
    rows.push_back(log.open_copy(m, 2));
  }
  log.record_sample(core::whole_seconds(9), 1, MessageKind::state_sample, false);
  log.count_link_entry(up, 2);  // the copies of train 1
  log.count_link_pass(up, 2);
  log.count_link_entry(relay, 2);
  log.count_link_pass(relay, 1);
  log.deliver(rows[0], core::milliseconds(1250));
  log.drop(rows[1], core::milliseconds(2100), DropCause::loss, static_cast<std::int32_t>(relay));
  log.deliver(rows[2], core::milliseconds(3400));  // train 3's estimate (rows[3]) stays in flight
  const Counts one = log.train(1, MessageKind::state_sample);
  EXPECT_EQ(one.samples, 3u);
  EXPECT_EQ(one.suppressed, 1u);
  EXPECT_EQ(one.sent, 2u);
  EXPECT_EQ(one.copies, 2u);
  EXPECT_EQ(one.delivered, 1u);
  EXPECT_EQ(one.drops(DropCause::loss), 1u);
  EXPECT_EQ(one.in_flight, 0u);
  EXPECT_EQ(one.latency_max_ns, 250'000'000);
  const Counts three = log.train(3, MessageKind::state_sample);
  EXPECT_EQ(three.dropped_total(), 0u);  // no drop: no drop counters kept for it
  EXPECT_EQ(three.latency_max_ns, 400'000'000);
  EXPECT_EQ(log.train(3, MessageKind::estimate).in_flight, 1u);
  EXPECT_EQ(log.train(3).copies, 2u);
  EXPECT_EQ(log.train(2).copies, 0u);
  EXPECT_EQ(log.total().in_flight, 1u);
  EXPECT_EQ(log.total().latency_sum_ns, 650'000'000);
  EXPECT_EQ(log.latency(1, MessageKind::state_sample).count(), 1u);
  const Counts r = log.link(relay);
  EXPECT_EQ(r.copies, 2u);
  EXPECT_EQ(r.delivered, 1u);
  EXPECT_EQ(r.drops(DropCause::loss), 1u);
  EXPECT_EQ(r.in_flight, 0u);
  EXPECT_EQ(log.link(up).dropped_total(), 0u);
  EXPECT_EQ(log.check(), "");
  log.count_link_pass(up, 1);  // more left the link than entered it
  EXPECT_NE(log.check().find("radio_up:1: a copy passed or was dropped without entering it"), std::string::npos)
      << log.check();
}

// open_copies() opens one row per destination, in order, as open_copy() would one by one; a
// transit counts copies entering and passing a link at once.
TEST(PacketLog, OpenCopiesOpensARowPerDestinationAndTransitEntersAndPasses) {
  PacketLog log(4);
  Message m;
  m.id = 9;
  m.source = 2;
  m.size_bytes = 33;
  m.sent_at = core::whole_seconds(2);
  EXPECT_EQ(log.open_copy(m, 1), 0u);
  const std::vector<NodeId> to = {1, 3, 4};
  EXPECT_EQ(log.open_copies(m, to), 1u);
  EXPECT_EQ(log.open_copies(m, {}), 4u);  // nothing opened: the next index
  ASSERT_EQ(log.copies().size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(log.copies()[1 + i].destination, to[i]);
    EXPECT_EQ(log.copies()[1 + i].size_bytes, 33u);
    EXPECT_EQ(log.copies()[1 + i].sent_at, core::whole_seconds(2));
    EXPECT_FALSE(log.copies()[1 + i].resolved);
  }
  EXPECT_EQ(log.train(2).copies, 4u);
  EXPECT_EQ(log.train(2).in_flight, 4u);
  const std::uint32_t link = log.add_link("relay:", 2, 3);
  log.count_link_transit(link, 3);
  log.count_link_entry(link, 1);
  EXPECT_EQ(log.link_entries(link), 4u);
  EXPECT_EQ(log.link_passed(link), 3u);
  EXPECT_EQ(log.link(link).in_flight, 1u);
  for (std::size_t c = 0; c < 4; ++c) log.deliver(c, core::whole_seconds(3));
  EXPECT_NE(log.check().find("still on it"), std::string::npos) << log.check();
  log.count_link_pass(link, 1);
  EXPECT_EQ(log.check(), "");
}

// Issue 12 (scale): rows are kept 40 B each, the link, attack and body of a row aside from the
// first row that has one; across many storage blocks, before and after that, every row reads
// back and drains in open order with its own fields, its body included.
TEST(PacketLog, RowsReadBackAndDrainInOrderWithTheirLinkAttackAndBody) {
  for (const bool keep : {false, true}) {
    PacketLog log(3);
    log.keep_messages(keep);
    const std::uint32_t link = log.add_link("cell:", 0);
    AttackRow a;
    a.target = "cell:0";
    const std::uint32_t attack = log.add_attack(a);
    constexpr std::size_t kRows = 1500;
    for (std::size_t k = 0; k < kRows; ++k) {
      Message m = Message::make(1 + k % 3, core::milliseconds(static_cast<std::int64_t>(k)),
                                Identification{static_cast<double>(k)});
      m.id = 1000 + k;
      m.sent_at = core::milliseconds(static_cast<std::int64_t>(k));
      EXPECT_EQ(log.open_copy(m, 0), k);
    }
    log.count_link_entry(link, 2);
    for (std::size_t k = 0; k < kRows; ++k) {
      const core::Time t = core::milliseconds(static_cast<std::int64_t>(k) + 5);
      if (k == 900) {
        log.drop(k, t, DropCause::attack, static_cast<std::int32_t>(link), static_cast<std::int32_t>(attack));
      } else if (k == 1200) {
        log.drop(k, t, DropCause::queue, static_cast<std::int32_t>(link));
      } else if (k == 1300) {
        log.drop(k, t, DropCause::loss);
      } else if (k != 1400) {  // 1400 stays in flight
        log.deliver(k, t);
      }
    }
    const CopyRows rows = log.copies();
    ASSERT_EQ(rows.size(), kRows);
    EXPECT_EQ(rows[900].link, static_cast<std::int32_t>(link));
    EXPECT_EQ(rows[900].attack, static_cast<std::int32_t>(attack));
    EXPECT_EQ(rows[1200].cause, DropCause::queue);
    EXPECT_EQ(rows[1200].attack, kNoAttack);
    EXPECT_EQ(rows[1300].link, kNoLink);
    EXPECT_EQ(rows[5].link, kNoLink);
    EXPECT_EQ(rows[5].body.has_value(), keep);
    EXPECT_EQ(log.check(), "");
    std::size_t next = 0;
    const auto expect_row = [&](const CopyRow& r) {
      EXPECT_EQ(r.message_id, 1000 + next);
      EXPECT_EQ(r.source, 1 + next % 3);
      EXPECT_EQ(r.sent_at, core::milliseconds(static_cast<std::int64_t>(next)));
      EXPECT_EQ(r.resolved, next != 1400);
      if (next != 1400) {
        EXPECT_EQ(r.latency(), core::milliseconds(5));
      }
      EXPECT_EQ(r.delivered, next != 900 && next != 1200 && next != 1300 && next != 1400);
      EXPECT_EQ(r.link, next == 900 || next == 1200 ? static_cast<std::int32_t>(link) : kNoLink);
      ASSERT_EQ(r.body.has_value(), keep);
      if (keep) {
        EXPECT_EQ(std::get<Identification>(*r.body).value, static_cast<double>(next));
        EXPECT_EQ(r.sampled_at(), core::milliseconds(static_cast<std::int64_t>(next)));
      }
      ++next;
    };
    std::size_t seen = 0;
    for (const CopyRow& r : log.copies()) {  // iteration reads like indexing
      EXPECT_EQ(r.message_id, 1000 + seen);
      ++seen;
    }
    EXPECT_EQ(seen, kRows);
    EXPECT_EQ(log.drain_resolved(expect_row), 1400u);
    EXPECT_EQ(log.copies().size(), kRows - 1400);
    EXPECT_EQ(log.copies()[0].message_id, 1000u + 1400);
    EXPECT_EQ(log.drain_all(expect_row), kRows - 1400);
    EXPECT_EQ(next, kRows);
    EXPECT_TRUE(log.copies().empty());
    EXPECT_EQ(log.total().in_flight, 1u);
    EXPECT_EQ(log.total().drops(DropCause::attack), 1u);
    EXPECT_EQ(log.attack_counts(attack).dropped_total(), 1u);
  }
}

}  // namespace railcosim::net
