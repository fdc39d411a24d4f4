#pragma once
// The live endpoints: one UDP socket bound on 127.0.0.1 per node of the scenario (leader,
// followers, RBCs), driven by one Boost.Asio io_context that the simulation's thread runs
// whenever it waits: while the pacer waits for an event's due time, and while a delivery waits
// for its datagram. One thread, no hand-over: a datagram sent on loopback is in the receiving
// socket's buffer when send_to returns, so the relay and the receipt cost microseconds, whatever
// else the machine is doing (a separate io thread measured 12 ms p99 lateness on a loaded
// 2-core machine, waiting to be scheduled). Between waits the sockets are not read; the kernel
// buffers what comes meanwhile (SO_RCVBUF, below).
//
// PATHS (docs/live.md). A train's message goes train -> its RBC; the RBC relays one copy to every
// listener (topology), through the listener's RBC if that is another one (the RBC
// interconnection), with the destination set; the listener's endpoint keeps it in its inbox
// until the delivery model delivers that copy (wait_message). Every hop is a datagram of its own,
// sealed with the sending endpoint's key and sequence; every receiver opens it and checks the
// replay window of that sender. Who may talk to whom: a train endpoint accepts messages only from
// RBCs and control datagrams only from its own external controller; an RBC accepts messages from
// trains and RBCs. Anything else is `unknown_sender`.
//
// THREADS. Everything runs on the caller's thread, except a replay flood reading captured().
//
// SIGNALS. The signals of config.stop_signals are caught while the endpoints exist (Asio's
// signal_set on their io_context: the handler only wakes the io_context, whichever thread the
// kernel picked). Every poll and wait then throws Interrupted (interrupted.h), so a wait for a
// datagram, a control reply or the external controller ends at once, not at its deadline.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "live/endpoint_id.h"
#include "live/endpoint_stats.h"
#include "live/key_ring.h"
#include "net/message.h"
#include "net/topology.h"
#include "trains/control_request.h"

namespace railcosim::live {

using WallClock = std::chrono::steady_clock;

struct EndpointsConfig {
  KeyRing keys;                      // every endpoint's key (and the external controllers')
  std::uint64_t session = 0;         // this run's session id, in every datagram's header
  net::Topology topology = net::Topology::chain(1);
  std::vector<std::uint32_t> rbc_of;  // per train node 0..N; empty: all on RBC 0
  std::set<net::NodeId> external;     // followers whose controller is external
  std::set<EndpointId> capture;       // endpoints that keep their first accepted datagrams
  std::size_t capture_limit = 4096;   // (for replay floods)
  int receive_buffer_bytes = 8 << 20; // SO_RCVBUFFORCE, else SO_RCVBUF (capped by rmem_max)
  std::vector<int> stop_signals;      // caught while the endpoints exist (SIGNALS above)
};

class Endpoints {
 public:
  // Binds every socket (trains 0..N, RBCs 0..max rbc_of) and starts receiving. Throws
  // std::runtime_error naming the endpoint if a socket cannot be opened or bound.
  explicit Endpoints(EndpointsConfig config);
  ~Endpoints();
  Endpoints(const Endpoints&) = delete;
  Endpoints& operator=(const Endpoints&) = delete;

  // Every endpoint, in id order (trains, then RBCs), with its port on 127.0.0.1.
  std::vector<std::pair<EndpointId, std::uint16_t>> ports() const;
  std::uint16_t port(EndpointId id) const;

  // Handles every datagram that has arrived, without blocking. This and every wait below throw
  // Interrupted once a stop signal has come.
  void poll();
  // Handles datagrams until `deadline` (blocking in between).
  void wait_until(WallClock::time_point deadline);
  // Sends a train's message (id and sent_at set) to its RBC.
  void send_message(const net::Message& message);
  struct Arrival {
    net::Message message;
    WallClock::time_point at;
  };
  // The datagram of the copy (node, message id), waiting until `deadline` for it. Without it by
  // then, the copy counts as missing and a later datagram for it as expired.
  std::optional<Arrival> wait_message(net::NodeId node, std::uint64_t id, WallClock::time_point deadline);
  // Inbox entries of messages sent before `sent_before` (simulated ns) were dropped by the
  // delivery model: forgotten and counted as unused.
  void forget_sent_before(std::int64_t sent_before_ns);
  // Records a delivered copy's lateness at `node` (and whether it counts as late).
  void note_delivery(net::NodeId node, double lateness_s, bool late);
  // A delivered datagram whose content differed from the model's copy (a broken codec; the
  // MAC rules out anyone else). Counted here because the endpoints outlive the network.
  void note_mismatch() { ++mismatches_; }
  std::uint64_t mismatches() const { return mismatches_; }

  // External controllers. Waits until follower `train`'s controller has registered.
  bool wait_client(net::NodeId train, WallClock::time_point deadline);
  // Sends the request and waits for the reply of the same instant; nullopt: deadline missed.
  std::optional<double> control(const trains::ControlRequest& request, WallClock::time_point deadline);

  // A consistent copy of every endpoint's counters, in id order.
  std::vector<std::pair<EndpointId, EndpointStats>> stats() const;
  // The receive buffer the kernel granted each socket (bytes; it reports twice what it counts).
  int receive_buffer_bytes() const;
  // The raw datagrams an endpoint of config.capture accepted (the first capture_limit).
  std::vector<std::vector<std::uint8_t>> captured(EndpointId id) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t mismatches_ = 0;
};

// The endpoints of a scenario's nodes, in id order: trains 0..followers, then RBCs 0..max(rbc_of)
// (RBC 0 alone when rbc_of is empty).
std::vector<EndpointId> node_endpoints(std::size_t followers, const std::vector<std::uint32_t>& rbc_of);

// Datagrams the kernel dropped at each 127.0.0.1 UDP port because its receive buffer was full
// (the `drops` column of /proc/net/udp; empty where there is no such file). Sockets never see
// these, so live.json takes them from here.
std::map<std::uint16_t, std::uint64_t> kernel_drops();

// The payloads of the external-controller protocol (docs/live.md, "External controller").
std::vector<std::uint8_t> encode_control_request(const trains::ControlRequest& request);
std::optional<trains::ControlRequest> decode_control_request(const std::vector<std::uint8_t>& bytes);
inline constexpr std::size_t kControlRequestBytes = 129;
inline constexpr std::size_t kControlReplyBytes = 16;

}  // namespace railcosim::live
