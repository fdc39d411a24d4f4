#pragma once
// A live run stopped by one of the signals it was asked to catch (LiveOptions::stop_signals:
// `railcosim live` catches SIGINT and SIGTERM). Thrown out of run_live once the run is undone:
// nothing of it is left, and an existing folder it was to replace is unchanged (docs/live.md,
// "Stopping a run"). The command then ends itself with the same signal, as an interrupted
// program should (its shell sees 130 or 143 and stops a loop).
#include <stdexcept>

namespace railcosim::live {

class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal);
  int signal() const { return signal_; }

 private:
  int signal_;
};

// "SIGINT", "SIGTERM", "SIGHUP", else "a signal".
const char* signal_name(int signal);

}  // namespace railcosim::live
