#include "live/datagram.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <cstring>
#include <stdexcept>

namespace railcosim::live {
namespace {

constexpr std::uint8_t kMagic[4] = {'R', 'C', 'L', 'V'};

void put(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

std::uint64_t get(std::span<const std::uint8_t> b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= std::uint64_t{b[at + i]} << (8 * i);
  return v;
}

std::array<std::uint8_t, kMacBytes> mac(const Key& key, const std::uint8_t* data, std::size_t n) {
  std::array<std::uint8_t, kMacBytes> out{};
  unsigned int length = 0;
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), data, n, out.data(), &length) == nullptr ||
      length != kMacBytes) {
    throw std::runtime_error("live: HMAC-SHA256 failed (OpenSSL)");
  }
  return out;
}

}  // namespace

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::oversize: return "oversize";
    case Rejection::truncated: return "truncated";
    case Rejection::malformed: return "malformed";
    case Rejection::wrong_version: return "wrong_version";
    case Rejection::unknown_sender: return "unknown_sender";
    case Rejection::bad_mac: return "bad_mac";
    case Rejection::replayed: return "replayed";
    case Rejection::too_old: return "too_old";
  }
  return "unknown";
}

EndpointId mac_key_of(DatagramType type, EndpointId sender) {
  if (type == DatagramType::control_request) return external_endpoint(sender);  // train N -> its controller
  return sender;  // a message; a reply or register comes from external:N itself
}

std::vector<std::uint8_t> seal(const DatagramHeader& h, std::span<const std::uint8_t> payload, const Key& key) {
  if (payload.size() > kMaxPayload) throw std::invalid_argument("live: a payload of more than 1024 bytes");
  std::vector<std::uint8_t> out;
  out.reserve(kDatagramHeaderBytes + payload.size() + kMacBytes);
  out.insert(out.end(), kMagic, kMagic + 4);
  out.push_back(kLiveWireVersion);
  out.push_back(static_cast<std::uint8_t>(h.type));
  put(out, payload.size(), 2);
  put(out, h.sender, 4);
  put(out, h.receiver, 4);
  put(out, h.session, 8);
  put(out, h.sequence, 8);
  put(out, static_cast<std::uint64_t>(h.send_time_ns), 8);
  out.insert(out.end(), payload.begin(), payload.end());
  const auto m = mac(key, out.data(), out.size());
  out.insert(out.end(), m.begin(), m.end());
  return out;
}

Opened open(std::span<const std::uint8_t> b, const KeyRing& keys) {
  Opened o;
  auto refuse = [&o](Rejection r) {
    o.rejection = r;
    return o;
  };
  // The sizes first, then the header's fields in the order they identify the datagram: the magic
  // (this protocol), the version (before the other fields: another version may lay them out
  // differently), the type, then the length it says against the bytes that came.
  if (b.size() > kMaxDatagram) return refuse(Rejection::oversize);
  if (b.size() < kDatagramHeaderBytes + kMacBytes) return refuse(Rejection::truncated);  // empty included
  if (std::memcmp(b.data(), kMagic, 4) != 0) return refuse(Rejection::malformed);
  if (b[4] != kLiveWireVersion) return refuse(Rejection::wrong_version);
  const std::uint8_t type = b[5];
  if (type < 1 || type > 4) return refuse(Rejection::malformed);
  // A length above kMaxPayload says more bytes than any datagram that got here has: truncated.
  const std::size_t length = get(b, 6, 2);
  const std::size_t total = kDatagramHeaderBytes + length + kMacBytes;
  if (b.size() < total) return refuse(Rejection::truncated);
  if (b.size() > total) return refuse(Rejection::malformed);
  o.header.type = static_cast<DatagramType>(type);
  o.header.sender = static_cast<EndpointId>(get(b, 8, 4));
  o.header.receiver = static_cast<EndpointId>(get(b, 12, 4));
  o.header.session = get(b, 16, 8);
  o.header.sequence = get(b, 24, 8);
  o.header.send_time_ns = static_cast<std::int64_t>(get(b, 32, 8));
  // A control request claims a train as sender; an unknown train has no controller key either.
  if (keys.find(o.header.sender) == nullptr) return refuse(Rejection::unknown_sender);
  const Key* key = keys.find(mac_key_of(o.header.type, o.header.sender));
  if (key == nullptr) return refuse(Rejection::unknown_sender);
  const auto expected = mac(*key, b.data(), kDatagramHeaderBytes + length);
  if (CRYPTO_memcmp(expected.data(), b.data() + kDatagramHeaderBytes + length, kMacBytes) != 0) {
    return refuse(Rejection::bad_mac);
  }
  o.payload = b.subspan(kDatagramHeaderBytes, length);
  return o;
}

}  // namespace railcosim::live
