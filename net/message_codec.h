#pragma once
// The wire format of net::Message: the bytes a live mode puts in one UDP datagram. Versioned,
// fixed layout per body kind, no padding, independent of the host (docs/wire-format.md).
//
// LAYOUT (version 2; version 1 had no Estimate::correction_input). Integers are little-endian, fixed width; reals are IEEE-754 binary64 in
// little-endian byte order, bit for bit (NaN payloads, infinities and -0.0 survive); times are
// signed int64 nanoseconds (core::Time::ns()).
//   offset size  field
//   0      1     version       = kWireVersion (2)
//   1      1     body kind     1 StateSample, 2 LeaderState, 3 Estimate, 4 Identification
//   2      4     source        u32 NodeId (0 = leader)
//   6      4     destination   u32 NodeId (0 for a message not yet delivered)
//   10     8     id            u64 message id (the delivery model's sequence number)
//   18     8     sent_at       i64 ns
//   26     8     sampled_at    i64 ns
//   34           body:
//   StateSample (41 bytes, total 75):
//     +0  1  flags: bit 0 = leader_acceleration_at present, bit 1 = identification present;
//            other bits 0
//     +1  8  position  f64      +9  8  velocity f64      +17 8  leader_acceleration f64
//     +25 8  leader_acceleration_at i64 ns (0 when absent)
//     +33 8  identification f64 (+0.0 bits when absent)
//   LeaderState (24 bytes, total 58): position f64, velocity f64, acceleration f64
//   Estimate (24 bytes, total 58): position f64, velocity f64, correction_input f64
//   Identification (8 bytes, total 42): value f64
// Not on the wire: Message::kind (it follows from the body, kind_of()) and Message::size_bytes
// (the modelled ETCS on-air size; decode() leaves it 0).
// decode() accepts exactly what encode() produces: decode(encode(m)) == m for every m with
// kind == kind_of(body) and size_bytes == 0, and encode(decode(b)) == b for every accepted b.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "net/message.h"

namespace railcosim::net {

constexpr std::uint8_t kWireVersion = 2;
constexpr std::size_t kWireHeaderBytes = 34;

// The body kind byte (not MessageKind: a LeaderState and a StateSample share one ETCS class).
enum class WireKind : std::uint8_t {
  state_sample = 1,
  leader_state = 2,
  estimate = 3,
  identification = 4,
};

enum class DecodeError : std::uint8_t {
  none,
  truncated,       // fewer bytes than the header or the body of the kind needs
  wrong_version,   // version byte != kWireVersion
  unknown_kind,    // body kind byte not one of WireKind
  trailing_bytes,  // more bytes than the kind's length
  invalid_flags,   // unknown flag bits, or a non-zero field the flags mark absent
};
const char* to_string(DecodeError error);

struct DecodeResult {
  Message message;                         // valid iff ok()
  DecodeError error = DecodeError::none;
  bool ok() const { return error == DecodeError::none; }
};

// Total encoded length of a message with this body.
std::size_t encoded_size(const MessageBody& body);
std::vector<std::uint8_t> encode(const Message& message);
DecodeResult decode(std::span<const std::uint8_t> bytes);

}  // namespace railcosim::net
