#pragma once
// A real flood: a thread with its own Boost.Asio socket on 127.0.0.1 sending datagrams to one
// endpoint's port at a given rate over a window of wall time, bounded in count and time.
//   junk    a deterministic (seeded) mix, one class per datagram in turn, each of which the
//           endpoint must refuse for a known reason: random bytes, 72 or more (malformed), a cut
//           header (truncated), an oversize datagram, a wrong version, an unknown sender, and a
//           well-formed datagram from a real sender id with a MAC made without its key (bad MAC);
//   replay  valid datagrams the endpoint accepted earlier (its capture), sent again unchanged:
//           every one must be refused as replayed or too old.
// Loopback only: the target is always 127.0.0.1.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "live/datagram.h"
#include "live/endpoint_id.h"
#include "live/endpoints.h"

namespace railcosim::live {

enum class FloodKind { junk, replay };

struct FloodPlan {
  EndpointId target = 1;
  FloodKind kind = FloodKind::junk;
  double rate = 1000.0;                // datagrams per second (wall), <= kMaxFloodRate
  double start_s = 0.0;                // simulated seconds after the run's start
  double duration_s = 1.0;             // simulated seconds, <= kMaxFloodDuration
  std::uint64_t max_datagrams = 0;     // 0: rate x duration; at most kMaxFloodDatagrams
  std::uint64_t seed = 1;
};
inline constexpr double kMaxFloodRate = 1e6;
inline constexpr double kMaxFloodDuration = 3600.0;
inline constexpr std::uint64_t kMaxFloodDatagrams = 100'000'000;

struct FloodResult {
  std::uint64_t sent = 0;
  std::uint64_t send_errors = 0;
  std::array<std::uint64_t, kRejections> expected{};  // junk: the rejection each datagram must get
  double wall_s = 0.0;
  std::uint64_t replayable = 0;  // replay: the captured datagrams it cycled through
};

class Flood {
 public:
  // `sender_ids` are real endpoints (the bad-MAC class claims to be one of them). Nothing is sent
  // until start().
  Flood(FloodPlan plan, std::uint16_t target_port, std::vector<EndpointId> sender_ids);
  ~Flood();  // joins the thread
  Flood(const Flood&) = delete;
  Flood& operator=(const Flood&) = delete;

  // The datagrams to replay, asked for when the flood begins (FloodKind::replay).
  using ReplaySource = std::function<std::vector<std::vector<std::uint8_t>>()>;
  // Starts the thread: it waits until `begin` (wall), then sends for duration / speed.
  void start(WallClock::time_point begin, double speed, ReplaySource replay = {});
  // Asks the thread to end now (the run is over).
  void stop();
  // Waits for the thread to finish and returns what it sent.
  FloodResult finish();
  const FloodPlan& plan() const { return plan_; }

  // Junk datagram number i of the seeded sequence and the rejection it must get.
  static std::vector<std::uint8_t> junk(std::uint64_t seed, std::uint64_t i, const std::vector<EndpointId>& senders,
                                        Rejection& expected);

 private:
  FloodPlan plan_;
  std::uint16_t port_;
  std::vector<EndpointId> senders_;
  std::thread thread_;
  FloodResult result_;
  bool started_ = false;
  std::atomic<bool> stop_{false};
};

}  // namespace railcosim::live
