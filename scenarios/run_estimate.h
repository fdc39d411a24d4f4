#pragma once
// The size of a run before it starts: simulation events, rows and bytes of each output file, peak
// memory, estimated from the Scenario alone (docs/scenarios.md, "Run size"), and the budget that
// refuses an oversized run up front (`railcosim validate` / `run --max-output-size`, `--max-memory`).
//
// Model (N followers, duration D, sampling period h, record period r, τ_I, ϑ = amets.attack_period,
// E = edges of the topology (one identification copy per edge and tick), out_0 = the leader's
// listeners):
//   sampling instants  K = floor(D / h) + 1;  τ_I ticks  T = floor(D / τ_I) + 1 (0 without detector)
//   timeseries rows    (floor(D / r) + 1) (N + 1)                                    exact
//   broadcasts / train expected min(1/h, kTriggerRate) per second (AMETS triggers stay at or below 18
//                      per second and train in the shipped scenarios), min(1/h, max(kTriggerRate,
//                      1/ϑ)) inside attack and failure windows (the attempts under β = 1); at most
//                      K (one per sampling instant)
//   packets rows       T E + broadcasts (out_0 + 2 (E - out_0))  (a follower sends a state sample
//                      and an estimate to each listener, the leader its state)
//   events rows        N broadcasts + 2 (attacks + failures) + timeline actions; the bound adds a
//                      β change per follower and instant
//   bytes              rows x bytes per row measured on the shipped scenarios (expected) and the
//                      longest row the format allows (bound)
//   memory             a base of 24 MiB + one slice (RunOptions::slice_s) of rows in memory
// Expected sizes are within a factor 3 of the real files on the shipped scenarios (the timeseries
// within 1 %, unless the run diverges and stops early); the bounds are never below them
// (test/scenarios/run_size_check.sh, run_estimate_test.cpp).
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scenarios/scenario.h"

namespace railcosim::scenarios {

// Expected broadcasts per train and second of simulated time outside attacks (the largest rate
// measured on the shipped scenarios, what-if/realistic-gsmr.yaml: 18 per s).
inline constexpr double kTriggerRate = 18.0;
// Bytes per CSV row, measured on the shipped scenarios (expected) and the longest row (bound).
inline constexpr double kTimeseriesRowBytes = 190, kTimeseriesRowBytesMax = 400;
inline constexpr double kPacketsRowBytes = 55, kPacketsRowBytesMax = 110;
inline constexpr double kEventsRowBytes = 80, kEventsRowBytesMax = 160;

struct FileEstimate {
  std::string name;  // "timeseries.csv", "packets.csv", "events.csv"
  double rows = 0.0, rows_bound = 0.0;
  double bytes = 0.0, bytes_bound = 0.0;
};

struct RunEstimate {
  double sampling_instants = 0.0;      // K
  double identification_ticks = 0.0;   // T
  double broadcasts = 0.0;             // expected broadcasts of all trains
  double engine_events = 0.0;          // expected engine events (instants, τ_I ticks, records, deliveries)
  std::vector<FileEstimate> files;     // the files outputs.files selects, in that order
  double output_bytes = 0.0, output_bytes_bound = 0.0;  // sum over files
  double memory_bytes = 0.0;           // expected peak
  // One or two lines for `railcosim validate`.
  std::string to_text() const;
};

RunEstimate estimate_run(const Scenario& s, double slice_s = 1.0);

// The run is refused when the expected output or memory exceeds its limit.
struct RunBudget {
  std::uint64_t max_output_bytes = 0;
  std::uint64_t max_memory_bytes = 0;
};

class RunTooLargeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws RunTooLargeError "<file>: the run is too large: ...; expected ... (how to shrink it)".
void check_run_budget(const Scenario& s, const RunEstimate& e, const RunBudget& budget);

// "4294967296", "500M", "2G", "1.5GiB", "64k" (k, M, G, T: powers of 1024; an optional "B" or
// "iB"); nullopt if not a positive size.
std::optional<std::uint64_t> parse_byte_size(std::string_view text);
// "3.2 GB"-style text (powers of 1000).
std::string format_bytes(double bytes);

}  // namespace railcosim::scenarios
