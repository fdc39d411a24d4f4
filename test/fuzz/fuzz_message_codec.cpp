// libFuzzer target: the wire codec (net/message_codec.h) on arbitrary bytes.
// decode() must never crash; when it accepts the bytes, encode() must give back exactly those
// bytes (encode(decode(b)) == b) and decoding them again must give the same message, field by
// field and bit for bit (decode(encode(m)) == m, NaN payloads and -0.0 included).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <variant>
#include <vector>

#include "net/message_codec.h"

using namespace railcosim::net;

namespace {

// Bitwise equality of reals, so that NaN == NaN and -0.0 != +0.0 as on the wire.
bool same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool same_body(const MessageBody& a, const MessageBody& b) {
  if (a.index() != b.index()) return false;
  if (const auto* x = std::get_if<StateSample>(&a)) {
    const auto& y = std::get<StateSample>(b);
    return same(x->position, y.position) && same(x->velocity, y.velocity) &&
           same(x->leader_acceleration, y.leader_acceleration) &&
           x->leader_acceleration_at == y.leader_acceleration_at &&
           x->identification.has_value() == y.identification.has_value() &&
           (!x->identification || same(*x->identification, *y.identification));
  }
  if (const auto* x = std::get_if<LeaderState>(&a)) {
    const auto& y = std::get<LeaderState>(b);
    return same(x->position, y.position) && same(x->velocity, y.velocity) && same(x->acceleration, y.acceleration);
  }
  if (const auto* x = std::get_if<Estimate>(&a)) {
    const auto& y = std::get<Estimate>(b);
    return same(x->position, y.position) && same(x->velocity, y.velocity);
  }
  return same(std::get<Identification>(a).value, std::get<Identification>(b).value);
}

bool same_message(const Message& a, const Message& b) {
  return a.id == b.id && a.kind == b.kind && a.source == b.source && a.destination == b.destination &&
         a.size_bytes == b.size_bytes && a.sent_at == b.sent_at && a.sampled_at == b.sampled_at &&
         same_body(a.body, b.body);
}

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "message codec: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const DecodeResult first = decode(bytes);
  if (!first.ok()) {
    if (first.error == DecodeError::none) finding("an error result with error == none");
    return 0;
  }
  const Message& m = first.message;
  if (m.kind != kind_of(m.body)) finding("decoded kind != kind_of(body)");
  if (m.size_bytes != 0) finding("decoded size_bytes != 0");
  const std::vector<std::uint8_t> again = encode(m);
  if (again.size() != encoded_size(m.body)) finding("encode() length != encoded_size()");
  if (!std::equal(again.begin(), again.end(), bytes.begin(), bytes.end())) finding("encode(decode(b)) != b");
  const DecodeResult second = decode(again);
  if (!second.ok()) finding("decode(encode(m)) failed");
  if (!same_message(second.message, m)) finding("decode(encode(m)) != m");
  return 0;
}
