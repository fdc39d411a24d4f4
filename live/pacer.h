#pragma once
// Paces simulated time to the wall clock: simulated instant t is due at
//   wall(t) = wall_start + (t - t_start) / speed,
// and an event runs no earlier than its due time. An event that runs later lags by the
// difference; one lagging more than `overrun_after` is an overrun (live.json "pacing"). The lags
// go to the packet-latency histogram (net/packet_latency.h): bounded memory however long the run,
// percentiles within 0.2 %, the maximum exact.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "live/endpoints.h"
#include "net/packet_latency.h"

namespace railcosim::live {

// The speeds a live run takes (docs/live.md): at least kMinSpeed (a simulated second in under 17
// minutes; slower is a typo, not a run), at most kMaxSpeed, and a run of duration_s may take at
// most kMaxWallSeconds of wall-clock time (as long as the longest simulated run: at speed 1 every
// duration fits), which also keeps every due time within the nanosecond clock.
inline constexpr double kMinSpeed = 1e-3;
inline constexpr double kMaxSpeed = 1e9;
inline constexpr double kMaxWallSeconds = 1e7;
inline constexpr const char* kSpeedRange = "[0.001, 1e9]";  // as messages write it
// Why `speed` does not suit a run of duration_s ("--speed X: ..."), or "" if it does.
std::string speed_problem(double speed, double duration_s);

class Pacer {
 public:
  // While waiting, `endpoints` (if given) handles the datagrams that come.
  Pacer(double speed, double overrun_after_s, Endpoints* endpoints = nullptr);
  // Starts the clock: simulated t_start_ns is due now.
  void start(std::int64_t t_start_ns);
  bool started() const { return started_; }
  // Waits until the event at t_ns is due (starting the clock at the first call), then records its lag.
  void pace(std::int64_t t_ns);
  WallClock::time_point due(std::int64_t t_ns) const;
  WallClock::time_point wall_start() const { return wall_start_; }

  std::uint64_t events() const { return lags_.count(); }
  std::uint64_t overruns() const { return overruns_; }
  const net::LatencyHistogram& lags() const { return lags_; }

 private:
  double speed_;
  double overrun_after_s_;
  Endpoints* endpoints_;
  bool started_ = false;
  std::int64_t t_start_ns_ = 0;
  WallClock::time_point wall_start_;
  net::LatencyHistogram lags_;  // ns
  std::uint64_t overruns_ = 0;
};

}  // namespace railcosim::live
