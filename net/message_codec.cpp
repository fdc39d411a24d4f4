#include "net/message_codec.h"

#include <bit>

namespace railcosim::net {

const char* to_string(DecodeError error) {
  switch (error) {
    case DecodeError::none: return "none";
    case DecodeError::truncated: return "truncated";
    case DecodeError::wrong_version: return "wrong_version";
    case DecodeError::unknown_kind: return "unknown_kind";
    case DecodeError::trailing_bytes: return "trailing_bytes";
    case DecodeError::invalid_flags: return "invalid_flags";
  }
  return "unknown";
}

namespace {

constexpr std::uint8_t kHasLeaderAccelerationAt = 1u << 0;
constexpr std::uint8_t kHasIdentification = 1u << 1;
constexpr std::uint8_t kKnownFlags = kHasLeaderAccelerationAt | kHasIdentification;

constexpr std::size_t kStateSampleBytes = 41;
constexpr std::size_t kLeaderStateBytes = 24;
constexpr std::size_t kEstimateBytes = 24;
constexpr std::size_t kIdentificationBytes = 8;

// Byte order is written out explicitly, so the format does not depend on the host.
class Writer {
 public:
  explicit Writer(std::size_t size) { out_.reserve(size); }
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void time(core::Time t) { i64(t.ns()); }
  std::vector<std::uint8_t> take() { return std::move(out_); }

 private:
  std::vector<std::uint8_t> out_;
};

// Reads from a span whose length the caller has checked.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t u8() { return in_[pos_++]; }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(in_[pos_++]) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(in_[pos_++]) << (8 * i);
    return v;
  }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  double f64() { return std::bit_cast<double>(u64()); }
  core::Time time() { return core::Time::from_ns(i64()); }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

std::size_t body_bytes(WireKind kind) {
  switch (kind) {
    case WireKind::state_sample: return kStateSampleBytes;
    case WireKind::leader_state: return kLeaderStateBytes;
    case WireKind::estimate: return kEstimateBytes;
    case WireKind::identification: return kIdentificationBytes;
  }
  return 0;
}

WireKind wire_kind(const MessageBody& body) {
  struct Visitor {
    WireKind operator()(const StateSample&) const { return WireKind::state_sample; }
    WireKind operator()(const LeaderState&) const { return WireKind::leader_state; }
    WireKind operator()(const Estimate&) const { return WireKind::estimate; }
    WireKind operator()(const Identification&) const { return WireKind::identification; }
  };
  return std::visit(Visitor{}, body);
}

bool known(std::uint8_t kind) {
  return kind >= static_cast<std::uint8_t>(WireKind::state_sample) &&
         kind <= static_cast<std::uint8_t>(WireKind::identification);
}

}  // namespace

std::size_t encoded_size(const MessageBody& body) {
  return kWireHeaderBytes + body_bytes(wire_kind(body));
}

std::vector<std::uint8_t> encode(const Message& m) {
  const WireKind kind = wire_kind(m.body);
  Writer w(kWireHeaderBytes + body_bytes(kind));
  w.u8(kWireVersion);
  w.u8(static_cast<std::uint8_t>(kind));
  w.u32(m.source);
  w.u32(m.destination);
  w.u64(m.id);
  w.time(m.sent_at);
  w.time(m.sampled_at);
  struct Body {
    Writer& w;
    void operator()(const StateSample& s) const {
      std::uint8_t flags = 0;
      if (s.leader_acceleration_at) flags |= kHasLeaderAccelerationAt;
      if (s.identification) flags |= kHasIdentification;
      w.u8(flags);
      w.f64(s.position);
      w.f64(s.velocity);
      w.f64(s.leader_acceleration);
      w.time(s.leader_acceleration_at.value_or(core::Time::zero()));
      w.f64(s.identification.value_or(0.0));
    }
    void operator()(const LeaderState& s) const {
      w.f64(s.position);
      w.f64(s.velocity);
      w.f64(s.acceleration);
    }
    void operator()(const Estimate& e) const {
      w.f64(e.position);
      w.f64(e.velocity);
      w.f64(e.correction_input);
    }
    void operator()(const Identification& i) const { w.f64(i.value); }
  };
  std::visit(Body{w}, m.body);
  return w.take();
}

DecodeResult decode(std::span<const std::uint8_t> bytes) {
  DecodeResult r;
  // The version first: a later version may have a different header.
  if (bytes.empty()) return {Message{}, DecodeError::truncated};
  if (bytes[0] != kWireVersion) return {Message{}, DecodeError::wrong_version};
  if (bytes.size() < 2) return {Message{}, DecodeError::truncated};
  if (!known(bytes[1])) return {Message{}, DecodeError::unknown_kind};
  const auto kind = static_cast<WireKind>(bytes[1]);
  const std::size_t total = kWireHeaderBytes + body_bytes(kind);
  if (bytes.size() < total) return {Message{}, DecodeError::truncated};
  if (bytes.size() > total) return {Message{}, DecodeError::trailing_bytes};
  Reader in(bytes);
  in.u8();
  in.u8();
  Message& m = r.message;
  m.source = in.u32();
  m.destination = in.u32();
  m.id = in.u64();
  m.sent_at = in.time();
  m.sampled_at = in.time();
  switch (kind) {
    case WireKind::state_sample: {
      const std::uint8_t flags = in.u8();
      StateSample s;
      s.position = in.f64();
      s.velocity = in.f64();
      s.leader_acceleration = in.f64();
      const core::Time at = in.time();
      const std::uint64_t ident = in.u64();
      // Absent fields must be zero, so that every accepted input re-encodes to itself.
      if ((flags & ~kKnownFlags) != 0 ||
          (!(flags & kHasLeaderAccelerationAt) && at != core::Time::zero()) ||
          (!(flags & kHasIdentification) && ident != 0)) {
        return {Message{}, DecodeError::invalid_flags};
      }
      if (flags & kHasLeaderAccelerationAt) s.leader_acceleration_at = at;
      if (flags & kHasIdentification) s.identification = std::bit_cast<double>(ident);
      m.body = s;
      break;
    }
    case WireKind::leader_state: {
      LeaderState s;
      s.position = in.f64();
      s.velocity = in.f64();
      s.acceleration = in.f64();
      m.body = s;
      break;
    }
    case WireKind::estimate: {
      Estimate e;
      e.position = in.f64();
      e.velocity = in.f64();
      e.correction_input = in.f64();
      m.body = e;
      break;
    }
    case WireKind::identification: m.body = Identification{in.f64()}; break;
  }
  m.kind = kind_of(m.body);
  return r;
}

}  // namespace railcosim::net
