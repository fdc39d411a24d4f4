// PacketLog::keep_messages: copy rows carry what packets.pcap encodes (the body and sampled_at),
// only when asked for.
#include <gtest/gtest.h>

#include <vector>

#include "net/packet_log.h"

namespace railcosim::net {
namespace {

Message estimate_from(NodeId source) {
  Message m = Message::make(source, core::milliseconds(40), Estimate{1.25, -2.5, 0.75}, 33);
  m.id = 7;
  m.sent_at = core::milliseconds(50);
  return m;
}

std::vector<CopyRow> drained(PacketLog& log) {
  std::vector<CopyRow> rows;
  log.drain_resolved([&](const CopyRow& r) { rows.push_back(r); });
  return rows;
}

TEST(PacketLogMessages, ARowKeepsTheBodyAndSampleTimeOnlyWhenAskedTo) {
  PacketLog log(2);
  log.deliver(log.open_copy(estimate_from(1), 2), core::milliseconds(60));
  log.keep_messages(true);
  log.drop(log.open_copy(estimate_from(1), 0), core::milliseconds(70), DropCause::loss);
  const std::vector<CopyRow> rows = drained(log);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(rows[0].body.has_value());
  ASSERT_TRUE(rows[1].body.has_value());
  EXPECT_EQ(std::get<Estimate>(*rows[1].body), (Estimate{1.25, -2.5, 0.75}));
  EXPECT_EQ(rows[1].sampled_at(), core::milliseconds(40));
  EXPECT_EQ(rows[0].sampled_at(), core::Time::zero());
  EXPECT_EQ(rows[1].cause, DropCause::loss);
  EXPECT_TRUE(log.check().empty()) << log.check();
}

// Issue 12 (scale): a run holds a slice of rows per train, so a row must not carry a body inline
// when none is kept; a kept body is the row's own (copying a row copies it).
TEST(PacketLogMessages, ARowIsFiftySixBytesAndOwnsItsBody) {
  EXPECT_LE(sizeof(CopyRow), 56u);
  CopyRow a;
  EXPECT_FALSE(a.body);
  a.body = Identification{1.5};
  EXPECT_EQ(a.sampled_at(), core::Time::zero());
  a.body.set(core::milliseconds(7), Identification{1.5});
  CopyRow b = a;
  a.body = Estimate{1.0, 2.0, 3.0};
  EXPECT_EQ(b.sampled_at(), core::milliseconds(7));
  EXPECT_EQ(a.sampled_at(), core::Time::zero());
  ASSERT_TRUE(b.body.has_value());
  EXPECT_EQ(std::get<Identification>(*b.body).value, 1.5);
  EXPECT_EQ(std::get<Estimate>(*a.body), (Estimate{1.0, 2.0, 3.0}));
  b = a;
  a.body.reset();
  EXPECT_FALSE(a.body.has_value());
  EXPECT_EQ(std::get<Estimate>(*b.body), (Estimate{1.0, 2.0, 3.0}));
}

}  // namespace
}  // namespace railcosim::net
