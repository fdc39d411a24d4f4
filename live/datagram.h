#pragma once
// The live datagram (docs/live.md, "Wire format"): a fixed header, the payload and an
// HMAC-SHA256 over both, in the spirit of EuroRadio's MAC-protected safety layer (SUBSET-037).
//
// LAYOUT (version 1). Integers little-endian; the payload of a `message` is net::encode()'s bytes.
//   offset size  field
//   0      4     magic          "RCLV"
//   4      1     version        kLiveWireVersion (1)
//   5      1     type           1 message, 2 control request, 3 control reply, 4 register
//   6      2     payload length u16 (<= kMaxPayload)
//   8      4     sender         u32 EndpointId (endpoint_id.h)
//   12     4     receiver       u32 EndpointId the datagram is for
//   16     8     session        u64, random per live run (endpoints.json)
//   24     8     sequence       u64, per sender, from 1, +1 per datagram it sends
//   32     8     send time      i64 ns of simulated time
//   40     n     payload
//   40+n   32    MAC            HMAC-SHA256(key, bytes 0 .. 40+n); the key is the sender's,
//                               except on the external-controller link (types 2-4), which has
//                               one key of its own, external:N's, in both directions
// Receiver and session are under the MAC, so a valid datagram resent to another endpoint or in
// another run is refused (as `replayed`) like one resent to the same endpoint in the same run.
// A receiver reads into a buffer larger than any UDP datagram (65 536 bytes), so a datagram is
// never cut by the socket: one longer than kMaxDatagram is `oversize`, one shorter than its
// header says is `truncated`.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "live/endpoint_id.h"
#include "live/key_ring.h"

namespace railcosim::live {

inline constexpr std::uint8_t kLiveWireVersion = 1;
inline constexpr std::size_t kDatagramHeaderBytes = 40;
inline constexpr std::size_t kMacBytes = 32;
inline constexpr std::size_t kMaxPayload = 1024;
inline constexpr std::size_t kMaxDatagram = kDatagramHeaderBytes + kMaxPayload + kMacBytes;
inline constexpr std::size_t kReceiveBuffer = 65536;

enum class DatagramType : std::uint8_t { message = 1, control_request = 2, control_reply = 3, register_client = 4 };

// Why a receiver refused a datagram (open() and the endpoint check in the order of docs/live.md,
// "Checks, in order"; a reason may come at more than one step).
enum class Rejection : std::uint8_t {
  oversize,        // longer than kMaxDatagram
  truncated,       // shorter than a header and a MAC (whatever its bytes), or than its payload
                   // length says (a length above kMaxPayload included)
  malformed,       // wrong magic, unknown type, bytes after the MAC, a payload the codec refuses
  wrong_version,   // version byte != kLiveWireVersion (checked before the type and the length)
  unknown_sender,  // no key for the sender id (or a sender this endpoint does not talk to)
  bad_mac,         // the MAC does not match the sender's key
  replayed,        // a sequence number already accepted (inside the replay window), or a valid
                   // datagram for another receiver or another session
  too_old,         // a sequence number older than the replay window
};
inline constexpr std::size_t kRejections = 8;
const char* to_string(Rejection rejection);

struct DatagramHeader {
  DatagramType type = DatagramType::message;
  EndpointId sender = 0;
  EndpointId receiver = 0;
  std::uint64_t session = 0;
  std::uint64_t sequence = 0;
  std::int64_t send_time_ns = 0;
};

// The key that MACs a datagram of this type from this sender: the sender's own, or on the
// external-controller link (control request, reply, register) external:N's for train N.
EndpointId mac_key_of(DatagramType type, EndpointId sender);

// header + payload + MAC with `key`. payload.size() must be <= kMaxPayload.
std::vector<std::uint8_t> seal(const DatagramHeader& header, std::span<const std::uint8_t> payload, const Key& key);

struct Opened {
  std::optional<Rejection> rejection;  // set: refused
  DatagramHeader header;
  std::span<const std::uint8_t> payload;  // into the bytes given to open()
  bool ok() const { return !rejection; }
};

// Every check but receiver, session and the replay window (the receiver's state), in this order:
// size (oversize, then truncated below header + MAC), magic (malformed), version (wrong_version),
// type (malformed), length (truncated if more than came, malformed if less), key (mac_key_of:
// unknown_sender), MAC (bad_mac; constant-time comparison).
Opened open(std::span<const std::uint8_t> bytes, const KeyRing& keys);

}  // namespace railcosim::live
