#include "live/endpoints.h"
#include "live/replay_window.h"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/signal_set.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "live/interrupted.h"
#include "net/message_codec.h"

namespace railcosim::live {
namespace asio = boost::asio;
using udp = asio::ip::udp;

namespace {

// SO_RCVBUFFORCE as an Asio SettableSocketOption (the documented way to give Asio an option it
// does not name; the call itself is Asio's).
class ForceReceiveBuffer {
 public:
  explicit ForceReceiveBuffer(int bytes) : value_(bytes) {}
  template <class Protocol> int level(const Protocol&) const { return SOL_SOCKET; }
  template <class Protocol> int name(const Protocol&) const { return SO_RCVBUFFORCE; }
  template <class Protocol> const int* data(const Protocol&) const { return &value_; }
  template <class Protocol> std::size_t size(const Protocol&) const { return sizeof value_; }

 private:
  int value_;
};

void put_u64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_f64(std::vector<std::uint8_t>& out, double v) { put_u64(out, std::bit_cast<std::uint64_t>(v)); }
std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}
double get_f64(const std::uint8_t* p) { return std::bit_cast<double>(get_u64(p)); }

}  // namespace

std::vector<std::uint8_t> encode_control_request(const trains::ControlRequest& r) {
  std::vector<std::uint8_t> out;
  out.reserve(kControlRequestBytes);
  put_u64(out, static_cast<std::uint64_t>(r.instant));
  put_u64(out, static_cast<std::uint64_t>(r.time.ns()));
  for (const trains::Vec2* v : {&r.measurement, &r.theta_mem, &r.estimate, &r.disturbance_estimate}) {
    put_f64(out, (*v)[0]);
    put_f64(out, (*v)[1]);
  }
  put_f64(out, r.leader_acceleration);
  out.push_back(r.feedforward ? 1 : 0);
  for (const trains::Vec2* v : {&r.k, &r.f}) {
    put_f64(out, (*v)[0]);
    put_f64(out, (*v)[1]);
  }
  put_f64(out, r.internal);
  return out;
}

std::optional<trains::ControlRequest> decode_control_request(const std::vector<std::uint8_t>& b) {
  if (b.size() != kControlRequestBytes || b[88] > 1) return std::nullopt;
  trains::ControlRequest r;
  const std::uint8_t* p = b.data();
  r.instant = static_cast<std::int64_t>(get_u64(p));
  r.time = core::Time::from_ns(static_cast<std::int64_t>(get_u64(p + 8)));
  std::size_t at = 16;
  for (trains::Vec2* v : {&r.measurement, &r.theta_mem, &r.estimate, &r.disturbance_estimate}) {
    (*v)[0] = get_f64(p + at);
    (*v)[1] = get_f64(p + at + 8);
    at += 16;
  }
  r.leader_acceleration = get_f64(p + 80);
  r.feedforward = p[88] == 1;
  at = 89;
  for (trains::Vec2* v : {&r.k, &r.f}) {
    (*v)[0] = get_f64(p + at);
    (*v)[1] = get_f64(p + at + 8);
    at += 16;
  }
  r.internal = get_f64(p + 121);
  return r;
}

struct Endpoints::Impl {
  struct Inbox {
    net::Message message;
    WallClock::time_point at;
  };
  struct Endpoint {
    Endpoint(asio::io_context& io, EndpointId i) : id(i), socket(io), buffer(kReceiveBuffer) {}
    EndpointId id;
    udp::socket socket;
    std::uint16_t port = 0;
    std::vector<std::uint8_t> buffer;
    udp::endpoint from;
    std::uint64_t next_sequence = 1;
    std::unordered_map<EndpointId, ReplayWindow> windows;
    EndpointStats stats;
    std::unordered_map<std::uint64_t, Inbox> inbox;
    std::unordered_set<std::uint64_t> given_up;
    std::optional<udp::endpoint> client;
    std::map<std::int64_t, double> replies;
    std::int64_t asked = -1;  // the latest instant a control request was sent for
    bool capturing = false;
    std::vector<std::vector<std::uint8_t>> captured;
  };

  explicit Impl(EndpointsConfig c) : config(std::move(c)) {
    const std::size_t nodes = config.topology.followers() + 1;
    if (config.rbc_of.empty()) config.rbc_of.assign(nodes, 0);
    if (config.rbc_of.size() != nodes) throw std::invalid_argument("live: rbc_of must have one entry per train");
    const std::vector<EndpointId> ids = node_endpoints(config.topology.followers(), config.rbc_of);
    for (EndpointId id : ids) {
      if (config.keys.find(id) == nullptr) {
        throw std::invalid_argument("live: the key file has no key for " + endpoint_name(id));
      }
    }
    for (net::NodeId t : config.external) {
      if (config.keys.find(external_endpoint(t)) == nullptr) {
        throw std::invalid_argument("live: the key file has no key for " + endpoint_name(external_endpoint(t)));
      }
    }
    const udp::endpoint loopback(asio::ip::address_v4::loopback(), 0);
    for (EndpointId id : ids) {
      auto e = std::make_unique<Endpoint>(io, id);
      boost::system::error_code ec;
      e->socket.open(udp::v4(), ec);
      if (!ec) {
        // SO_RCVBUFFORCE (root) exceeds net.core.rmem_max; SO_RCVBUF is capped by it.
        boost::system::error_code forced;
        e->socket.set_option(ForceReceiveBuffer(config.receive_buffer_bytes), forced);
        if (forced) e->socket.set_option(asio::socket_base::receive_buffer_size(config.receive_buffer_bytes), ec);
        asio::socket_base::receive_buffer_size got;
        if (!ec) e->socket.get_option(got, ec);
        if (!ec) receive_buffer_bytes = got.value();
      }
      if (!ec) e->socket.bind(loopback, ec);
      if (ec) throw std::runtime_error("live: cannot open a UDP socket on 127.0.0.1 for " + endpoint_name(id) + ": " + ec.message());
      e->port = e->socket.local_endpoint().port();
      e->capturing = config.capture.count(id) > 0;
      by_id[id] = e.get();
      endpoints.push_back(std::move(e));
    }
    for (auto& e : endpoints) receive(*e);
    for (int signal : config.stop_signals) signals.add(signal);
    if (!config.stop_signals.empty()) {
      signals.async_wait([this](const boost::system::error_code& ec, int signal) {
        if (!ec) caught = signal;
      });
    }
  }

  // Runs the handlers of every datagram that has arrived, without blocking.
  void poll() {
    io.poll();
    io.restart();
    if (caught != 0) throw Interrupted(caught);
  }

  // Polls until `done` holds or `deadline` passes; blocks in between, waking when a datagram comes.
  template <class Done>
  bool wait_until(WallClock::time_point deadline, Done done) {
    for (;;) {
      poll();
      if (done()) return true;
      const WallClock::time_point now = WallClock::now();
      if (now >= deadline) return false;
      io.run_one_for(deadline - now);
      io.restart();
    }
  }

  Endpoint& at(EndpointId id) {
    const auto it = by_id.find(id);
    if (it == by_id.end()) throw std::out_of_range("live: no endpoint " + endpoint_name(id));
    return *it->second;
  }

  // Seals with the endpoint's key and next sequence, sends.
  void send_now(Endpoint& from, EndpointId receiver, const udp::endpoint& to, DatagramType type, std::int64_t time_ns,
                const std::vector<std::uint8_t>& payload) {
    const DatagramHeader h{type, from.id, receiver, config.session, from.next_sequence++, time_ns};
    const std::vector<std::uint8_t> bytes = seal(h, payload, *config.keys.find(mac_key_of(type, from.id)));
    boost::system::error_code ec;
    from.socket.send_to(asio::buffer(bytes), to, 0, ec);
    if (ec) {
      ++from.stats.socket_errors;
    } else {
      ++from.stats.sent;
    }
  }

  udp::endpoint address_of(EndpointId id) {
    return udp::endpoint(asio::ip::address_v4::loopback(), at(id).port);
  }

  void receive(Endpoint& e) {
    e.socket.async_receive_from(asio::buffer(e.buffer), e.from,
                                [this, &e](const boost::system::error_code& ec, std::size_t n) {
                                  if (ec == asio::error::operation_aborted) return;
                                  if (ec) {
                                    ++e.stats.socket_errors;
                                  } else {
                                    handle(e, std::span<const std::uint8_t>(e.buffer.data(), n));
                                  }
                                  receive(e);
                                });
  }

  void reject(Endpoint& e, Rejection r) {
    ++e.stats.received;
    ++e.stats.rejected[static_cast<std::size_t>(r)];
  }

  // One datagram read from e's socket.
  void handle(Endpoint& e, std::span<const std::uint8_t> bytes) {
    const Opened o = open(bytes, config.keys);
    if (!o.ok()) return reject(e, *o.rejection);
    const EndpointId s = o.header.sender;
    const bool train = is_train(e.id);
    bool allowed = false;
    if (o.header.type == DatagramType::message) {
      // A train hears only RBCs; an RBC hears the trains it handles and the other RBCs.
      allowed = train ? is_rbc(s) : (is_rbc(s) || (is_train(s) && s < config.rbc_of.size() && config.rbc_of[s] == e.id - kRbcBase));
    } else if (o.header.type == DatagramType::control_reply || o.header.type == DatagramType::register_client) {
      allowed = train && s == external_endpoint(e.id) && config.external.count(e.id) > 0;
    }
    if (!allowed) return reject(e, Rejection::unknown_sender);
    // Valid, but for another endpoint or from another run: resent where it does not belong.
    if (o.header.receiver != e.id || o.header.session != config.session) return reject(e, Rejection::replayed);
    ReplayWindow& window = e.windows[s];
    switch (window.check(o.header.sequence)) {
      case ReplayWindow::Verdict::replayed: return reject(e, Rejection::replayed);
      case ReplayWindow::Verdict::too_old: return reject(e, Rejection::too_old);
      case ReplayWindow::Verdict::fresh: break;
    }
    std::optional<net::Message> message;
    if (o.header.type == DatagramType::message) {
      net::DecodeResult d = net::decode(o.payload);
      if (!d.ok()) return reject(e, Rejection::malformed);
      const net::Message& mm = d.message;
      const std::size_t nodes = config.rbc_of.size();
      // A copy names its train; an uplink message is its sender's own, not yet addressed.
      const bool consistent = mm.source < nodes && mm.destination < nodes &&
                              (train ? mm.destination == e.id
                                     : (is_rbc(s) ? mm.destination != 0 : (s == mm.source && mm.destination == 0)));
      if (!consistent) return reject(e, Rejection::malformed);
      message = std::move(d.message);
    } else if (o.header.type == DatagramType::control_reply && o.payload.size() != kControlReplyBytes) {
      return reject(e, Rejection::malformed);
    }
    window.accept(o.header.sequence);
    const WallClock::time_point now = WallClock::now();
    ++e.stats.received;
    ++e.stats.accepted;
    if (e.capturing && e.captured.size() < config.capture_limit) {
      const std::lock_guard lock(capture_mutex);  // a replay flood's thread reads the capture
      e.captured.emplace_back(bytes.begin(), bytes.end());
    }
    if (o.header.type == DatagramType::register_client) {
      e.client = e.from;
      return;
    }
    if (o.header.type == DatagramType::control_reply) {
      // Only answers to the instant asked or earlier ones are kept (an authenticated client that
      // answers instants not yet asked cannot grow this map).
      const std::int64_t k = static_cast<std::int64_t>(get_u64(o.payload.data()));
      if (k <= e.asked) e.replies[k] = get_f64(o.payload.data() + 8);
      return;
    }
    if (is_rbc(e.id)) return relay(e, *message);
    if (e.given_up.erase(message->id) > 0) {
      ++e.stats.expired;
      return;
    }
    e.inbox.emplace(message->id, Inbox{std::move(*message), now});  // the first copy stays
  }

  // At RBC e: a train's message fans out to its listeners; a copy from another RBC
  // (destination set) goes on to its train.
  void relay(Endpoint& rbc, net::Message message) {
    const std::uint32_t r = rbc.id - kRbcBase;
    auto forward = [&](net::NodeId listener) {
      message.destination = listener;
      const std::vector<std::uint8_t> payload = net::encode(message);
      const std::uint32_t target_rbc = config.rbc_of.at(listener);
      const EndpointId next = target_rbc == r ? train_endpoint(listener) : rbc_endpoint(target_rbc);
      send_now(rbc, next, address_of(next), DatagramType::message, message.sent_at.ns(), payload);
    };
    if (message.destination != 0) {  // from another RBC (checked in handle())
      if (config.rbc_of[message.destination] == r) {
        send_now(rbc, train_endpoint(message.destination), address_of(train_endpoint(message.destination)),
                 DatagramType::message, message.sent_at.ns(), net::encode(message));
      }
      return;
    }
    for (net::NodeId listener : config.topology.listeners(message.source)) forward(listener);
  }

  EndpointsConfig config;
  asio::io_context io;
  asio::signal_set signals{io};  // config.stop_signals
  int caught = 0;                // the stop signal that came (0: none)
  std::vector<std::unique_ptr<Endpoint>> endpoints;
  std::unordered_map<EndpointId, Endpoint*> by_id;
  mutable std::mutex capture_mutex;
  int receive_buffer_bytes = 0;  // what the kernel gave (the last socket's)
};

Endpoints::Endpoints(EndpointsConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
Endpoints::~Endpoints() = default;

std::vector<std::pair<EndpointId, std::uint16_t>> Endpoints::ports() const {
  std::vector<std::pair<EndpointId, std::uint16_t>> out;
  for (const auto& e : impl_->endpoints) out.emplace_back(e->id, e->port);
  return out;
}

std::uint16_t Endpoints::port(EndpointId id) const { return impl_->at(id).port; }

void Endpoints::send_message(const net::Message& message) {
  Impl& m = *impl_;
  const std::uint32_t rbc = m.config.rbc_of.at(message.source);
  net::Message uplink = message;
  uplink.destination = 0;
  m.send_now(m.at(train_endpoint(message.source)), rbc_endpoint(rbc), m.address_of(rbc_endpoint(rbc)),
             DatagramType::message, message.sent_at.ns(), net::encode(uplink));
}

void Endpoints::poll() { impl_->poll(); }

void Endpoints::wait_until(WallClock::time_point deadline) {
  impl_->wait_until(deadline, [] { return false; });
}

std::vector<EndpointId> node_endpoints(std::size_t followers, const std::vector<std::uint32_t>& rbc_of) {
  std::vector<EndpointId> ids;
  for (std::size_t n = 0; n <= followers; ++n) ids.push_back(train_endpoint(static_cast<std::uint32_t>(n)));
  std::uint32_t rbcs = 1;
  for (std::uint32_t r : rbc_of) rbcs = std::max(rbcs, r + 1);
  for (std::uint32_t r = 0; r < rbcs; ++r) ids.push_back(rbc_endpoint(r));
  return ids;
}

std::optional<Endpoints::Arrival> Endpoints::wait_message(net::NodeId node, std::uint64_t id,
                                                          WallClock::time_point deadline) {
  Impl& m = *impl_;
  Impl::Endpoint& e = m.at(train_endpoint(node));
  const bool found = m.wait_until(deadline, [&] { return e.inbox.count(id) > 0; });
  if (!found) {
    ++e.stats.missing;
    e.given_up.insert(id);
    return std::nullopt;
  }
  auto it = e.inbox.find(id);
  Arrival a{std::move(it->second.message), it->second.at};
  e.inbox.erase(it);
  return a;
}

void Endpoints::forget_sent_before(std::int64_t sent_before_ns) {
  Impl& m = *impl_;
  for (auto& e : m.endpoints) {
    // A copy given up on long ago will not come any more: forget it (bounded memory).
    if (e->given_up.size() > 4096) e->given_up.clear();
    for (auto it = e->inbox.begin(); it != e->inbox.end();) {
      if (it->second.message.sent_at.ns() < sent_before_ns) {
        ++e->stats.unused;
        it = e->inbox.erase(it);
      } else {
        ++it;
      }
    }
  }
}

void Endpoints::note_delivery(net::NodeId node, double lateness_s, bool late) {
  Impl& m = *impl_;
  Impl::Endpoint& e = m.at(train_endpoint(node));
  ++e.stats.delivered;
  if (late) ++e.stats.late;
  e.stats.lateness_s.push_back(lateness_s);
}

bool Endpoints::wait_client(net::NodeId train, WallClock::time_point deadline) {
  Impl& m = *impl_;
  Impl::Endpoint& e = m.at(train_endpoint(train));
  return m.wait_until(deadline, [&] { return e.client.has_value(); });
}

std::optional<double> Endpoints::control(const trains::ControlRequest& request, WallClock::time_point deadline) {
  Impl& m = *impl_;
  Impl::Endpoint* e = &m.at(train_endpoint(request.train));
  if (!e->client) return std::nullopt;
  m.send_now(*e, external_endpoint(request.train), *e->client, DatagramType::control_request, request.time.ns(),
             encode_control_request(request));
  const std::int64_t k = request.instant;
  e->asked = k;
  const bool got = m.wait_until(deadline, [&] { return e->replies.count(k) > 0; });
  std::optional<double> u;
  if (got) u = e->replies[k];
  e->replies.erase(e->replies.begin(), e->replies.upper_bound(k));  // this instant's and older answers
  return u;
}

std::vector<std::pair<EndpointId, EndpointStats>> Endpoints::stats() const {
  std::vector<std::pair<EndpointId, EndpointStats>> out;
  for (const auto& e : impl_->endpoints) out.emplace_back(e->id, e->stats);
  return out;
}

int Endpoints::receive_buffer_bytes() const { return impl_->receive_buffer_bytes; }

std::map<std::uint16_t, std::uint64_t> kernel_drops() {
  // /proc/net/udp: "sl local_address rem_address st tx_queue:rx_queue tr:tm->when retrnsmt uid
  // timeout inode ref pointer drops", local_address as HEX_IP:HEX_PORT.
  std::map<std::uint16_t, std::uint64_t> out;
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);  // the heading
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (w.size() < 13) continue;
    const std::size_t colon = w[1].find(':');
    if (colon == std::string::npos || w[1].substr(0, colon) != "0100007F") continue;  // 127.0.0.1
    const auto port = static_cast<std::uint16_t>(std::stoul(w[1].substr(colon + 1), nullptr, 16));
    out[port] += std::stoull(w[12]);
  }
  return out;
}

std::vector<std::vector<std::uint8_t>> Endpoints::captured(EndpointId id) const {
  const std::lock_guard lock(impl_->capture_mutex);
  return impl_->at(id).captured;
}

double quantile(std::vector<double>& v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p * static_cast<double>(v.size()));
  const std::size_t i = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(i, v.size() - 1)];
}

}  // namespace railcosim::live
