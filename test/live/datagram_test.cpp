// The live wire format (live/datagram.h) and its anti-replay window: every rejection reason is
// reached by the datagram that should reach it, a sealed datagram opens to what was sealed, and
// one changed bit anywhere makes it fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "live/datagram.h"
#include "live/flood.h"
#include "live/replay_window.h"

namespace railcosim::live {
namespace {

KeyRing ring() {
  KeyRing k;
  Key a{}, b{};
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = static_cast<std::uint8_t>(i);
    b[i] = static_cast<std::uint8_t>(255 - i);
  }
  k.set(train_endpoint(1), a);
  k.set(rbc_endpoint(0), b);
  return k;
}

std::vector<std::uint8_t> sample(const KeyRing& k, std::uint64_t sequence = 7) {
  const std::vector<std::uint8_t> payload = {1, 2, 3, 4, 5};
  return seal(DatagramHeader{DatagramType::message, train_endpoint(1), rbc_endpoint(0), 0xfeedu, sequence, 123456789},
              payload, *k.find(train_endpoint(1)));
}

TEST(LiveDatagram, ASealedDatagramOpensToItsHeaderAndPayload) {
  const KeyRing k = ring();
  const std::vector<std::uint8_t> d = sample(k);
  ASSERT_EQ(d.size(), kDatagramHeaderBytes + 5 + kMacBytes);
  const Opened o = open(d, k);
  ASSERT_TRUE(o.ok()) << to_string(*o.rejection);
  EXPECT_EQ(o.header.sender, train_endpoint(1));
  EXPECT_EQ(o.header.receiver, rbc_endpoint(0));
  EXPECT_EQ(o.header.session, 0xfeedu);
  EXPECT_EQ(o.header.sequence, 7u);
  EXPECT_EQ(o.header.send_time_ns, 123456789);
  EXPECT_EQ(o.header.type, DatagramType::message);
  EXPECT_EQ(std::vector<std::uint8_t>(o.payload.begin(), o.payload.end()), (std::vector<std::uint8_t>{1, 2, 3, 4, 5}));
}

TEST(LiveDatagram, EveryFlippedBitIsRefused) {
  const KeyRing k = ring();
  const std::vector<std::uint8_t> d = sample(k);
  for (std::size_t i = 0; i < d.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> x = d;
      x[i] ^= static_cast<std::uint8_t>(1 << bit);
      EXPECT_FALSE(open(x, k).ok()) << "byte " << i << " bit " << bit;
    }
  }
}

TEST(LiveDatagram, EachRejectionHasItsCause) {
  const KeyRing k = ring();
  const std::vector<std::uint8_t> d = sample(k);
  auto reason = [&](const std::vector<std::uint8_t>& x) { return *open(x, k).rejection; };
  EXPECT_EQ(reason(std::vector<std::uint8_t>(kMaxDatagram + 1, 0)), Rejection::oversize);
  std::vector<std::uint8_t> cut(d.begin(), d.end() - 1);
  EXPECT_EQ(reason(cut), Rejection::truncated);  // one byte of the MAC missing
  std::vector<std::uint8_t> header_only(d.begin(), d.begin() + 20);
  EXPECT_EQ(reason(header_only), Rejection::truncated);
  std::vector<std::uint8_t> trailing = d;
  trailing.push_back(0);
  EXPECT_EQ(reason(trailing), Rejection::malformed);
  std::vector<std::uint8_t> magic = d;
  magic[0] = 'X';
  EXPECT_EQ(reason(magic), Rejection::malformed);
  std::vector<std::uint8_t> version = d;
  version[4] = kLiveWireVersion + 1;
  EXPECT_EQ(reason(version), Rejection::wrong_version);
  std::vector<std::uint8_t> type = d;
  type[5] = 9;
  EXPECT_EQ(reason(type), Rejection::malformed);
  const Key stranger{};
  const std::vector<std::uint8_t> unknown =
      seal(DatagramHeader{DatagramType::message, train_endpoint(2), 0, 0, 1, 0}, std::vector<std::uint8_t>{1}, stranger);
  EXPECT_EQ(reason(unknown), Rejection::unknown_sender);
  const std::vector<std::uint8_t> forged =
      seal(DatagramHeader{DatagramType::message, train_endpoint(1), 0, 0, 1, 0}, std::vector<std::uint8_t>{1}, stranger);
  EXPECT_EQ(reason(forged), Rejection::bad_mac);
  // The RBC's key does not make a datagram that claims to be train 1.
  const std::vector<std::uint8_t> wrong_key =
      seal(DatagramHeader{DatagramType::message, train_endpoint(1), 0, 0, 1, 0}, std::vector<std::uint8_t>{1},
           *k.find(rbc_endpoint(0)));
  EXPECT_EQ(reason(wrong_key), Rejection::bad_mac);
}

// docs/live.md "Checks, in order": the sizes first (anything shorter than header + MAC is
// truncated, whatever its bytes), then magic, version (before the type and the length: another
// version may lay them out differently), type, the length field against the bytes that came.
TEST(LiveDatagram, TheChecksRunInTheDocumentedOrder) {
  const KeyRing k = ring();
  const std::vector<std::uint8_t> d = sample(k);
  auto reason = [&](const std::vector<std::uint8_t>& x) { return *open(x, k).rejection; };
  EXPECT_EQ(reason({}), Rejection::truncated);
  EXPECT_EQ(reason({'R'}), Rejection::truncated);
  EXPECT_EQ(reason(std::vector<std::uint8_t>(kDatagramHeaderBytes + kMacBytes - 1, 'X')), Rejection::truncated);
  EXPECT_EQ(reason(std::vector<std::uint8_t>(kDatagramHeaderBytes + kMacBytes, 'X')), Rejection::malformed);
  // 108 bytes whose length field says 0xFFFF: shorter than it says.
  std::vector<std::uint8_t> long_length(d.begin(), d.end());
  long_length.resize(108, 0);
  long_length[6] = long_length[7] = 0xff;
  EXPECT_EQ(reason(long_length), Rejection::truncated);
  // A length above the limit that still fits the bytes cannot happen (they would be oversize);
  // one byte more than the limit allows says more than came.
  std::vector<std::uint8_t> at_limit(kMaxDatagram, 0);
  std::copy(d.begin(), d.begin() + 8, at_limit.begin());
  at_limit[6] = static_cast<std::uint8_t>((kMaxPayload + 1) & 0xff);
  at_limit[7] = static_cast<std::uint8_t>((kMaxPayload + 1) >> 8);
  EXPECT_EQ(reason(at_limit), Rejection::truncated);
  // Version 2 with type 0: the version decides.
  std::vector<std::uint8_t> v2 = d;
  v2[4] = 2;
  v2[5] = 0;
  EXPECT_EQ(reason(v2), Rejection::wrong_version);
  // Version 2 with a length the bytes do not have: still the version.
  v2[6] = v2[7] = 0xff;
  EXPECT_EQ(reason(v2), Rejection::wrong_version);
  // Wrong magic before the version.
  v2[0] = 'X';
  EXPECT_EQ(reason(v2), Rejection::malformed);
}

TEST(LiveDatagram, EveryJunkDatagramOfAFloodGetsTheRejectionItWasMadeFor) {
  const KeyRing k = ring();
  const std::vector<EndpointId> senders{train_endpoint(1), rbc_endpoint(0)};
  std::array<std::size_t, kRejections> seen{};
  for (std::uint64_t i = 0; i < 600; ++i) {
    Rejection expected{};
    const std::vector<std::uint8_t> b = Flood::junk(42, i, senders, expected);
    const Opened o = open(b, k);
    ASSERT_FALSE(o.ok()) << i;
    EXPECT_EQ(*o.rejection, expected) << "junk " << i << " (" << b.size() << " bytes): " << to_string(*o.rejection)
                                      << ", made for " << to_string(expected);
    ++seen[static_cast<std::size_t>(expected)];
  }
  for (Rejection r : {Rejection::malformed, Rejection::truncated, Rejection::oversize, Rejection::wrong_version,
                      Rejection::unknown_sender, Rejection::bad_mac}) {
    EXPECT_EQ(seen[static_cast<std::size_t>(r)], 100u) << to_string(r);
  }
}

TEST(LiveDatagram, TheControllerLinkHasAKeyOfItsOwnInBothDirections) {
  KeyRing k = ring();
  Key link{};
  link.fill(7);
  k.set(external_endpoint(1), link);
  const std::vector<std::uint8_t> payload(16, 0);
  // Train 1's control request is MACed with the link key, not train 1's own.
  const DatagramHeader request{DatagramType::control_request, train_endpoint(1), external_endpoint(1), 1, 1, 0};
  EXPECT_TRUE(open(seal(request, payload, link), k).ok());
  EXPECT_EQ(*open(seal(request, payload, *k.find(train_endpoint(1))), k).rejection, Rejection::bad_mac);
  const DatagramHeader reply{DatagramType::control_reply, external_endpoint(1), train_endpoint(1), 1, 1, 0};
  EXPECT_TRUE(open(seal(reply, payload, link), k).ok());
  // A message claiming to be train 1 still needs train 1's key: the link key cannot forge it.
  const DatagramHeader message{DatagramType::message, train_endpoint(1), rbc_endpoint(0), 1, 1, 0};
  EXPECT_EQ(*open(seal(message, payload, link), k).rejection, Rejection::bad_mac);
}

TEST(LiveDatagram, APayloadAboveTheLimitCannotBeSealed) {
  const KeyRing k = ring();
  EXPECT_THROW(seal(DatagramHeader{}, std::vector<std::uint8_t>(kMaxPayload + 1), *k.find(train_endpoint(1))),
               std::invalid_argument);
}

TEST(ReplayWindow, AcceptsEachNumberOnceAndRefusesThoseBelowTheWindow) {
  ReplayWindow w;
  EXPECT_EQ(w.check(0), ReplayWindow::Verdict::too_old);
  for (std::uint64_t s : {1u, 2u, 5u, 3u}) {
    ASSERT_EQ(w.check(s), ReplayWindow::Verdict::fresh) << s;
    w.accept(s);
  }
  EXPECT_EQ(w.check(5), ReplayWindow::Verdict::replayed);
  EXPECT_EQ(w.check(3), ReplayWindow::Verdict::replayed);
  EXPECT_EQ(w.check(4), ReplayWindow::Verdict::fresh);  // late but never seen: reordering is allowed
  w.accept(5 + ReplayWindow::kSize);
  EXPECT_EQ(w.check(4), ReplayWindow::Verdict::too_old);
  EXPECT_EQ(w.check(5), ReplayWindow::Verdict::too_old);  // exactly kSize below the highest
  EXPECT_EQ(w.check(6), ReplayWindow::Verdict::fresh);
  EXPECT_EQ(w.check(5 + ReplayWindow::kSize), ReplayWindow::Verdict::replayed);
  // A jump clears the bits of the numbers skipped over.
  w.accept(6);
  EXPECT_EQ(w.check(6), ReplayWindow::Verdict::replayed);
  w.accept(10 * ReplayWindow::kSize);
  EXPECT_EQ(w.check(10 * ReplayWindow::kSize - 1), ReplayWindow::Verdict::fresh);
}

}  // namespace
}  // namespace railcosim::live
