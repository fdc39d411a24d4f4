#include "live/pacer.h"

#include <cstdio>
#include <stdexcept>
#include <thread>

namespace railcosim::live {

std::string speed_problem(double speed, double duration_s) {
  char text[320];
  if (!(speed >= kMinSpeed && speed <= kMaxSpeed)) {
    std::snprintf(text, sizeof text, "--speed %g: expected a speed in %s", speed, kSpeedRange);
    return text;
  }
  if (duration_s / speed > kMaxWallSeconds) {
    std::snprintf(text, sizeof text,
                  "--speed %g: %g s simulated would take %g s of wall-clock time; expected a speed >= %g for "
                  "this duration (a live run takes at most 1e7 s)",
                  speed, duration_s, duration_s / speed, duration_s / kMaxWallSeconds);
    return text;
  }
  return "";
}

Pacer::Pacer(double speed, double overrun_after_s, Endpoints* endpoints)
    : speed_(speed), overrun_after_s_(overrun_after_s), endpoints_(endpoints) {
  if (!(speed > 0.0)) throw std::invalid_argument("live: --speed must be > 0");
}

void Pacer::start(std::int64_t t_start_ns) {
  started_ = true;
  t_start_ns_ = t_start_ns;
  wall_start_ = WallClock::now();
}

WallClock::time_point Pacer::due(std::int64_t t_ns) const {
  const double wall_ns = static_cast<double>(t_ns - t_start_ns_) / speed_;
  return wall_start_ + std::chrono::duration_cast<WallClock::duration>(std::chrono::duration<double, std::nano>(wall_ns));
}

void Pacer::pace(std::int64_t t_ns) {
  if (!started_) start(t_ns);
  const WallClock::time_point at = due(t_ns);
  if (endpoints_ != nullptr) endpoints_->poll();
  WallClock::time_point now = WallClock::now();
  // Serve the sockets while waiting; the epoll wait of Asio has a millisecond granularity, so
  // the last millisecond is slept precisely.
  const auto ms = std::chrono::milliseconds(1);
  while (endpoints_ != nullptr && at - now > 2 * ms) {
    endpoints_->wait_until(at - ms);
    now = WallClock::now();
  }
  if (now < at) {
    std::this_thread::sleep_until(at);
    now = WallClock::now();
  }
  const std::int64_t lag_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now - at).count();
  lags_.add(lag_ns);
  if (static_cast<double>(lag_ns) * 1e-9 > overrun_after_s_) ++overruns_;
}

}  // namespace railcosim::live
