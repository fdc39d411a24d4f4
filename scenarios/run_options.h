#pragma once
// What a caller (the CLI, a test, a campaign) asks of one run. The library never parses argv:
// tools/railcosim maps its options onto this struct. The seed is not one of them: a run uses its
// scenario's simulation.seed, so that the run folder's scenario.yaml reruns it (`run --seed N` is
// the override simulation.seed=N; a campaign puts each run's seed into the run's scenario).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace railcosim::scenarios {

// The run-size budget (scenarios/run_estimate.h, docs/scenarios.md "Run size"): `railcosim run` and
// `validate` refuse a run whose estimated output or peak memory exceeds these, before it starts
// (--max-output-size, --max-memory).
inline constexpr std::uint64_t kDefaultMaxOutputBytes = std::uint64_t{4} << 30;  // 4 GiB
inline constexpr std::uint64_t kDefaultMaxMemoryBytes = std::uint64_t{8} << 30;  // 8 GiB
// RunOptions::slice_rows.
inline constexpr std::uint64_t kDefaultSliceRows = std::uint64_t{1} << 15;
// outputs::RunStreams formats timeseries.csv and packets.csv on a writer thread (outputs/
// run_streams.h, IN THE BACKGROUND): it hands rows over once the series table and the packet
// copies held reach kHandOverRows, and holds at most kMostHandedPacketRows copies for it (twice:
// those being written and the next ones); past them, a slice's copies are written on the run's
// own thread.
inline constexpr std::uint64_t kHandOverRows = std::uint64_t{1} << 12;
inline constexpr std::uint64_t kMostHandedPacketRows = std::uint64_t{1} << 15;

struct RunOptions {
  std::string out_dir;                 // required: the folder the results go to
  bool force = false;                  // replace an existing out_dir
  bool write_report = true;            // also write report.html and report.md
  // Called every progress_interval_s of simulated time (0: never) with (now, duration) [s].
  std::function<void(double, double)> progress;
  double progress_interval_s = 0.0;
  // Fault injection for tests: the run throws at this simulated time (checks that a failed run
  // leaves nothing behind).
  std::optional<double> fail_at_s;
  // Fault injection for tests: the run raises SIGKILL at this step of its final commit
  // (outputs/run.cpp, docs/outputs.md "The commit"; 1..4, 0: never).
  int kill_at_commit_step = 0;
  // Simulated seconds between drains of the record tables to the output files (Simulation::run):
  // memory holds at most one slice of rows. Smaller: less memory, more calls. The longest slice:
  // see slice_rows.
  double slice_s = 1.0;
  // The rows (record table rows and packet copies) a slice may produce: past them, it ends at
  // a sampling instant (Simulation::run, SLICES), so that the rows held between drains stay near
  // this however many trains run: 2^15 packet copies are ~1.3 MB (40 B each held, 56 B with a
  // link, attack or kept body), 2^15 rows of the 15-column time series ~4 MB (8 B per cell).
  // Copies still in flight are held longer (Simulation::run). 0: every slice is slice_s long.
  std::uint64_t slice_rows = kDefaultSliceRows;
  // Live pacing (live/): called before each event with its simulated time; returns when the event
  // may run (it may schedule events of its own, which then run first). Unset: run at full speed.
  std::function<void(std::int64_t event_time_ns)> pace;
  // The command line that asked for the run, recorded in summary.json (the CLI passes argv;
  // the library never parses it).
  std::vector<std::string> command_line;
};

}  // namespace railcosim::scenarios
