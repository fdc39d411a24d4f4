#pragma once
// `railcosim live`: a scenario as a live co-simulation over UDP (live/live_run.h, docs/live.md).
// Options in, exit status out; all work is in live/.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace railcosim::cli {

struct LiveArgs {
  std::string scenario, out_dir, keys;
  bool force = false, no_report = false;
  double speed = 1.0;
  std::optional<double> duration_s;
  std::optional<unsigned> external;
  std::vector<std::string> overrides;
};

// Bad input found by the live run itself (a key file that lacks an endpoint's key, ...): exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The text of --speed and --duration, for main.cpp's option checks (CLI11 validators): "" if it
// will do, else what is wrong. --speed: a number in [live::kMinSpeed, live::kMaxSpeed] (the
// bound on the wall-clock time needs the scenario: do_live checks it). --duration: a number; its
// range is simulation.duration's, checked with the scenario ("--duration T: error: ...").
std::string check_speed_text(const std::string& text);
std::string check_duration_text(const std::string& text);

// Runs it and prints the result; throws what run_live throws (main maps it to an exit status).
int do_live(const LiveArgs& args, int argc, char** argv);

}  // namespace railcosim::cli
