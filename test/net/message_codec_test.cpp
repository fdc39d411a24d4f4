// The wire format of net::Message (net/message_codec.h, docs/wire-format.md).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "net/message_codec.h"

namespace railcosim::net {
namespace {

using core::nanoseconds;
using core::Time;

Message envelope(MessageBody body) {
  Message m = Message::make(7, nanoseconds(123'456'789), std::move(body));
  m.id = 0x0102030405060708ULL;
  m.destination = 3;
  m.sent_at = nanoseconds(-5);  // times are signed
  return m;
}

// Bitwise equality of two reals (NaN payloads and -0.0 included).
bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same(std::optional<double> a, std::optional<double> b) {
  return a.has_value() == b.has_value() && (!a || same(*a, *b));
}

struct SameBody {
  const MessageBody& other;
  bool operator()(const StateSample& s) const {
    const auto& o = std::get<StateSample>(other);
    return same(s.position, o.position) && same(s.velocity, o.velocity) &&
           same(s.leader_acceleration, o.leader_acceleration) &&
           s.leader_acceleration_at == o.leader_acceleration_at && same(s.identification, o.identification);
  }
  bool operator()(const LeaderState& s) const {
    const auto& o = std::get<LeaderState>(other);
    return same(s.position, o.position) && same(s.velocity, o.velocity) && same(s.acceleration, o.acceleration);
  }
  bool operator()(const Estimate& e) const {
    const auto& o = std::get<Estimate>(other);
    return same(e.position, o.position) && same(e.velocity, o.velocity) &&
           same(e.correction_input, o.correction_input);
  }
  bool operator()(const Identification& i) const { return same(i.value, std::get<Identification>(other).value); }
};

void expect_round_trip(const Message& m) {
  const std::vector<std::uint8_t> bytes = encode(m);
  EXPECT_EQ(bytes.size(), encoded_size(m.body));
  const DecodeResult r = decode(bytes);
  ASSERT_TRUE(r.ok()) << to_string(r.error);
  const Message& d = r.message;
  EXPECT_EQ(d.id, m.id);
  EXPECT_EQ(d.kind, m.kind);
  EXPECT_EQ(d.source, m.source);
  EXPECT_EQ(d.destination, m.destination);
  EXPECT_EQ(d.size_bytes, 0u);  // the modelled on-air size is not on the wire
  EXPECT_EQ(d.sent_at, m.sent_at);
  EXPECT_EQ(d.sampled_at, m.sampled_at);
  ASSERT_EQ(d.body.index(), m.body.index());
  EXPECT_TRUE(std::visit(SameBody{d.body}, m.body));
  EXPECT_EQ(encode(d), bytes);
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
// A NaN with a payload and the sign bit set: the codec must move bits, not values.
const double kOddNaN = std::bit_cast<double>(std::uint64_t{0xFFF4000000ABCDEFULL});

TEST(MessageCodec, RoundTripsEveryKindWithSpecialReals) {
  for (double v : {0.0, -0.0, 1.5, -2.25e300, 5e-324, kNaN, kOddNaN, kInf, -kInf}) {
    StateSample s{v, -v, v, std::nullopt, std::nullopt};
    expect_round_trip(envelope(s));
    s.leader_acceleration_at = nanoseconds(-1);
    expect_round_trip(envelope(s));
    s.identification = v;
    expect_round_trip(envelope(s));
    s.leader_acceleration_at.reset();
    expect_round_trip(envelope(s));
    expect_round_trip(envelope(LeaderState{v, v, -v}));
    expect_round_trip(envelope(Estimate{-v, v, v}));
    expect_round_trip(envelope(Identification{v}));
  }
}

TEST(MessageCodec, RoundTripsExtremeEnvelopeFields) {
  Message m = envelope(Identification{1.0});
  m.id = std::numeric_limits<std::uint64_t>::max();
  m.source = std::numeric_limits<NodeId>::max();
  m.destination = 0;
  m.sent_at = Time::max();
  m.sampled_at = nanoseconds(std::numeric_limits<std::int64_t>::min());
  expect_round_trip(m);
}

TEST(MessageCodec, KindOnTheWireFollowsTheBodyAndTheEtcsClassIsDerived) {
  const DecodeResult leader = decode(encode(envelope(LeaderState{1, 2, 3})));
  ASSERT_TRUE(leader.ok());
  EXPECT_EQ(leader.message.kind, MessageKind::state_sample);  // as the leader's state travels
  EXPECT_TRUE(std::holds_alternative<LeaderState>(leader.message.body));
  EXPECT_EQ(decode(encode(envelope(Estimate{}))).message.kind, MessageKind::estimate);
  EXPECT_EQ(decode(encode(envelope(Identification{}))).message.kind, MessageKind::identification);
}

TEST(MessageCodec, EncodedLengthIsIndependentOfTheModelledOnAirSize) {
  Message m = envelope(StateSample{});
  m.size_bytes = 39;
  EXPECT_EQ(encode(m).size(), 75u);
  m.size_bytes = 1000;
  EXPECT_EQ(encode(m).size(), 75u);
  EXPECT_EQ(encoded_size(LeaderState{}), 58u);
  EXPECT_EQ(encoded_size(Estimate{}), 58u);
  EXPECT_EQ(encoded_size(Identification{}), 42u);
}

// Pins the layout of docs/wire-format.md byte for byte.
TEST(MessageCodec, PinsTheExactBytesOfAStateSample) {
  StateSample s;
  s.position = 1.0;             // 0x3FF0000000000000
  s.velocity = -2.0;            // 0xC000000000000000
  s.leader_acceleration = 0.5;  // 0x3FE0000000000000
  s.leader_acceleration_at = nanoseconds(1'000'000'000);  // 0x3B9ACA00
  s.identification = 0.0;       // present, +0.0
  Message m = Message::make(2, nanoseconds(0x0A0B0C0D), s);
  m.id = 0x1122334455667788ULL;
  m.destination = 0x01020304;
  m.sent_at = nanoseconds(-1);
  const std::vector<std::uint8_t> expected = {
      0x02, 0x01,                                      // version 2, StateSample
      0x02, 0x00, 0x00, 0x00,                          // source 2
      0x04, 0x03, 0x02, 0x01,                          // destination
      0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11,  // id
      0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,  // sent_at = -1 ns
      0x0D, 0x0C, 0x0B, 0x0A, 0x00, 0x00, 0x00, 0x00,  // sampled_at
      0x03,                                            // flags: both optionals present
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // position 1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0,  // velocity -2.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // leader_acceleration 0.5
      0x00, 0xCA, 0x9A, 0x3B, 0x00, 0x00, 0x00, 0x00,  // leader_acceleration_at 1 s
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // identification +0.0
  };
  EXPECT_EQ(encode(m), expected);
  expect_round_trip(m);
}

TEST(MessageCodec, RejectsEveryMalformedInputWithItsError) {
  const std::vector<std::uint8_t> good = encode(envelope(StateSample{1, 2, 3, nanoseconds(4), 5.0}));
  ASSERT_TRUE(decode(good).ok());
  EXPECT_EQ(decode(std::span<const std::uint8_t>{}).error, DecodeError::truncated);
  // Every proper prefix is truncated (the one-byte prefix has a valid version).
  for (std::size_t n = 1; n < good.size(); ++n) {
    EXPECT_EQ(decode(std::span(good.data(), n)).error, DecodeError::truncated) << n;
  }
  std::vector<std::uint8_t> longer = good;
  longer.push_back(0);
  EXPECT_EQ(decode(longer).error, DecodeError::trailing_bytes);
  for (int v : {0, 1, 3, 255}) {
    std::vector<std::uint8_t> b = good;
    b[0] = static_cast<std::uint8_t>(v);
    EXPECT_EQ(decode(b).error, DecodeError::wrong_version) << v;
  }
  for (int k : {0, 5, 255}) {
    std::vector<std::uint8_t> b = good;
    b[1] = static_cast<std::uint8_t>(k);
    EXPECT_EQ(decode(b).error, DecodeError::unknown_kind) << k;
  }
  // A body of one kind is not accepted as another: an Identification's 42 bytes relabelled as
  // a StateSample are truncated, a StateSample relabelled as an Estimate has trailing bytes.
  std::vector<std::uint8_t> ident = encode(envelope(Identification{1.0}));
  ident[1] = static_cast<std::uint8_t>(WireKind::state_sample);
  EXPECT_EQ(decode(ident).error, DecodeError::truncated);
  std::vector<std::uint8_t> as_estimate = good;
  as_estimate[1] = static_cast<std::uint8_t>(WireKind::estimate);
  EXPECT_EQ(decode(as_estimate).error, DecodeError::trailing_bytes);
  // Flags: an unknown bit, or a field marked absent that is not zero.
  const std::size_t flags = kWireHeaderBytes;
  std::vector<std::uint8_t> unknown_bit = good;
  unknown_bit[flags] |= 0x04;
  EXPECT_EQ(decode(unknown_bit).error, DecodeError::invalid_flags);
  std::vector<std::uint8_t> stale_stamp = good;
  stale_stamp[flags] &= static_cast<std::uint8_t>(~0x01);
  EXPECT_EQ(decode(stale_stamp).error, DecodeError::invalid_flags);
  std::vector<std::uint8_t> stale_ident = good;
  stale_ident[flags] &= static_cast<std::uint8_t>(~0x02);
  EXPECT_EQ(decode(stale_ident).error, DecodeError::invalid_flags);
  // -0.0 in an absent identification is not zero bits either.
  std::vector<std::uint8_t> negative_zero = encode(envelope(StateSample{}));
  negative_zero.back() = 0x80;
  EXPECT_EQ(decode(negative_zero).error, DecodeError::invalid_flags);
  EXPECT_STREQ(to_string(DecodeError::trailing_bytes), "trailing_bytes");
}

}  // namespace
}  // namespace railcosim::net
