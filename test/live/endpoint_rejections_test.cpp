// What an endpoint counts (live.json `rejected`, docs/live.md "Checks, in order"): raw datagrams
// sent to a train's real socket are each counted once, for the documented reason.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <vector>

#include "live/datagram.h"
#include "live/endpoints.h"

namespace railcosim::live {
namespace {

// Sends each datagram to 127.0.0.1:port from a socket of its own.
void send_all(std::uint16_t port, const std::vector<std::vector<std::uint8_t>>& datagrams) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  for (const auto& d : datagrams) {
    ASSERT_EQ(::sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to),
              static_cast<ssize_t>(d.size()));
  }
  ::close(fd);
}

TEST(LiveEndpointRejections, EachMalformedDatagramIsCountedForItsDocumentedReason) {
  EndpointsConfig config;
  config.keys = KeyRing::generate(node_endpoints(2, {}));
  config.topology = net::Topology::chain(2);
  config.session = 5;
  Endpoints endpoints(config);
  const EndpointId train = train_endpoint(1);

  const std::vector<std::uint8_t> payload(8, 0);
  const DatagramHeader h{DatagramType::message, rbc_endpoint(0), train, 5, 1, 0};
  const std::vector<std::uint8_t> valid = seal(h, payload, *config.keys.find(rbc_endpoint(0)));
  std::vector<std::uint8_t> long_length = valid;  // 80 bytes, the length field says 0xFFFF
  long_length[6] = long_length[7] = 0xff;
  std::vector<std::uint8_t> v2 = valid;  // version 2, type 0
  v2[4] = 2;
  v2[5] = 0;
  std::vector<std::uint8_t> bad_type = valid;
  bad_type[5] = 0;
  const std::map<Rejection, std::vector<std::vector<std::uint8_t>>> sent{
      {Rejection::truncated, {{}, {'R'}, std::vector<std::uint8_t>(valid.begin(), valid.end() - 1), long_length}},
      {Rejection::malformed, {bad_type, std::vector<std::uint8_t>(kDatagramHeaderBytes + kMacBytes, 'X')}},
      {Rejection::wrong_version, {v2}},
      {Rejection::oversize, {std::vector<std::uint8_t>(kMaxDatagram + 1, 0)}},
  };
  std::uint64_t total = 0;
  for (const auto& [reason, datagrams] : sent) {
    send_all(endpoints.port(train), datagrams);
    total += datagrams.size();
  }
  // Loopback: in the socket's buffer when sendto returned; one wait reads them all.
  const auto until = WallClock::now() + std::chrono::seconds(5);
  auto stats_of = [&] {
    for (const auto& [id, s] : endpoints.stats()) {
      if (id == train) return s;
    }
    return EndpointStats{};
  };
  while (stats_of().received < total && WallClock::now() < until) {
    endpoints.wait_until(WallClock::now() + std::chrono::milliseconds(10));
  }
  const EndpointStats s = stats_of();
  EXPECT_EQ(s.received, total);
  EXPECT_EQ(s.accepted, 0u);
  for (std::size_t r = 0; r < kRejections; ++r) {
    const auto it = sent.find(static_cast<Rejection>(r));
    EXPECT_EQ(s.rejected[r], it == sent.end() ? 0u : it->second.size()) << to_string(static_cast<Rejection>(r));
  }
}

}  // namespace
}  // namespace railcosim::live
