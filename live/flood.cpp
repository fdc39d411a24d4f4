#include "live/flood.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/random_stream.h"

namespace railcosim::live {
namespace asio = boost::asio;
using udp = asio::ip::udp;

namespace {
// SplitMix64: a stateless draw per (seed, i, k), so that junk number i is the same whatever was
// sent before it.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

std::vector<std::uint8_t> Flood::junk(std::uint64_t seed, std::uint64_t i, const std::vector<EndpointId>& senders,
                                      Rejection& expected) {
  std::uint64_t state = mix(seed ^ mix(i));
  auto next = [&state] { return state = mix(state); };
  auto random_bytes = [&](std::size_t n) {
    std::vector<std::uint8_t> b(n);
    for (auto& x : b) x = static_cast<std::uint8_t>(next());
    return b;
  };
  // A well-formed datagram with a key nobody has.
  auto forged = [&](EndpointId sender) {
    Key key{};
    for (auto& x : key) x = static_cast<std::uint8_t>(next());
    const std::vector<std::uint8_t> payload = random_bytes(16 + next() % 64);
    DatagramHeader h;
    h.sender = sender;
    h.receiver = static_cast<EndpointId>(next());
    h.session = next();
    h.sequence = next() | 1;
    h.send_time_ns = static_cast<std::int64_t>(next() >> 2);
    return seal(h, payload, key);
  };
  switch (i % 6) {
    case 0: {  // random bytes, at least header + MAC (shorter is truncated); forced not to start with the magic
      std::vector<std::uint8_t> b = random_bytes(kDatagramHeaderBytes + kMacBytes + next() % (512 - 71));
      b[0] = 'X';
      expected = Rejection::malformed;
      return b;
    }
    case 1: {  // a header cut short
      std::vector<std::uint8_t> b = forged(senders.empty() ? 1 : senders[next() % senders.size()]);
      b.resize(4 + next() % (kDatagramHeaderBytes + kMacBytes - 4));
      expected = Rejection::truncated;
      return b;
    }
    case 2: {
      std::vector<std::uint8_t> b = random_bytes(kMaxDatagram + 1 + next() % 2000);
      expected = Rejection::oversize;
      return b;
    }
    case 3: {
      std::vector<std::uint8_t> b = forged(senders.empty() ? 1 : senders[next() % senders.size()]);
      b[4] = static_cast<std::uint8_t>(kLiveWireVersion + 1 + next() % 200);
      expected = Rejection::wrong_version;
      return b;
    }
    case 4: {  // a sender id no key file names (0x7fff0000 + k: an external-controller id of a
               // follower no scenario has)
      expected = Rejection::unknown_sender;
      return forged(static_cast<EndpointId>(0x7fff0000u + next() % 0xffff));
    }
    default: {
      // A real sender the target talks to, a MAC without its key.
      expected = Rejection::bad_mac;
      return forged(senders.empty() ? 1 : senders[next() % senders.size()]);
    }
  }
}

Flood::Flood(FloodPlan plan, std::uint16_t target_port, std::vector<EndpointId> sender_ids)
    : plan_(plan), port_(target_port), senders_(std::move(sender_ids)) {
  if (!(plan_.rate > 0.0 && plan_.rate <= kMaxFloodRate)) throw std::invalid_argument("live: flood rate must be in (0, 1e6] datagrams/s");
  if (!(plan_.duration_s > 0.0 && plan_.duration_s <= kMaxFloodDuration)) throw std::invalid_argument("live: flood duration must be in (0, 3600] s");
  if (plan_.max_datagrams > kMaxFloodDatagrams) throw std::invalid_argument("live: flood max_datagrams must be <= 1e8");
}

Flood::~Flood() {
  if (thread_.joinable()) thread_.join();
}

void Flood::stop() { stop_ = true; }

void Flood::start(WallClock::time_point begin, double speed, ReplaySource replay_source) {
  started_ = true;
  const double wall_duration = plan_.duration_s / speed;
  std::uint64_t limit = static_cast<std::uint64_t>(std::llround(plan_.rate * wall_duration));
  if (plan_.max_datagrams > 0) limit = std::min(limit, plan_.max_datagrams);
  limit = std::min(limit, kMaxFloodDatagrams);
  thread_ = std::thread([this, begin, wall_duration, limit, replay_source = std::move(replay_source)] {
    asio::io_context io;
    udp::socket socket(io);
    boost::system::error_code ec;
    socket.open(udp::v4(), ec);
    if (!ec) socket.bind(udp::endpoint(asio::ip::address_v4::loopback(), 0), ec);
    if (ec) {
      result_.send_errors = limit;
      return;
    }
    const udp::endpoint to(asio::ip::address_v4::loopback(), port_);
    while (!stop_ && WallClock::now() < begin) {
      std::this_thread::sleep_until(std::min(begin, WallClock::now() + std::chrono::milliseconds(10)));
    }
    // The datagrams to replay are those captured by the time the flood begins.
    const std::vector<std::vector<std::uint8_t>> replay =
        plan_.kind == FloodKind::replay && replay_source && !stop_ ? replay_source()
                                                                    : std::vector<std::vector<std::uint8_t>>{};
    const std::uint64_t count = plan_.kind == FloodKind::replay && replay.empty() ? 0 : limit;
    result_.replayable = replay.size();
    const WallClock::time_point started = WallClock::now();
    const WallClock::time_point end =
        started + std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double>(wall_duration));
    std::uint64_t i = 0;
    while (i < count && !stop_) {
      const WallClock::time_point now = WallClock::now();
      if (now >= end) break;
      // Send what is due by now (rate x elapsed), in bursts; then sleep a little.
      const double elapsed = std::chrono::duration<double>(now - started).count();
      const std::uint64_t due = std::min(count, static_cast<std::uint64_t>(plan_.rate * elapsed) + 1);
      for (; i < due; ++i) {
        Rejection r = Rejection::replayed;
        const std::vector<std::uint8_t> bytes =
            plan_.kind == FloodKind::junk ? junk(plan_.seed, i, senders_, r) : replay[i % replay.size()];
        socket.send_to(asio::buffer(bytes), to, 0, ec);
        if (ec) {
          ++result_.send_errors;
        } else {
          ++result_.sent;
          if (plan_.kind == FloodKind::junk) ++result_.expected[static_cast<std::size_t>(r)];
        }
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    result_.wall_s = std::chrono::duration<double>(WallClock::now() - started).count();
  });
}

FloodResult Flood::finish() {
  if (thread_.joinable()) thread_.join();
  return result_;
}

}  // namespace railcosim::live
