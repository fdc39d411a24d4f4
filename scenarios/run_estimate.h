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
//   broadcasts / train expected min(1/h, kTriggerRate) per second (24.5: the broadcast rate of
//                      what-if/realistic-gsmr.yaml, the most of the three-follower scenarios; a long
//                      chain makes more), min(1/h, max(kTriggerRate, 1/ϑ)) inside attack and
//                      failure windows (the attempts under β = 1); at most K (one per sampling
//                      instant)
//   packets rows       T E + broadcasts (out_0 + 2 (E - out_0))  (a follower sends a state sample
//                      and an estimate to each listener, the leader its state)
//   events rows        N broadcasts + 2 (attacks + failures) + timeline actions; the bound adds a
//                      β change per follower and instant
//   bytes              rows x bytes per row measured on the shipped scenarios (expected) and the
//                      longest row the format allows (bound)
//   memory             a base of 24 MiB + per train what the simulation and its record hold
//                      (kTrainMemoryBytes) and, with a report, its plots (at most 2 cap points
//                      per train, report_series_cap) + one slice (RunOptions::slice_s) of rows in memory (and
//                      the rows a writer thread formats meanwhile: up to a slice + 2 kHandOverRows
//                      time-series rows, min(a slice + kHandOverRows, kMostHandedPacketRows)
//                      packet copies twice; outputs/run_streams.h), or
//                      under the row budget (RunOptions::slice_rows) at most slice_rows + one
//                      sampling period's rows (Simulation::run, SLICES), packet rows with the
//                      whole slice's share on a network with delays (copies wait for the oldest
//                      in flight); with outputs.mat, the largest CSV's columns and the summary's
//                      tree while results.mat is written; with network.line, + per cell what the
//                      layout, its cell index and the network hold (kLineCellMemoryBytes)
//   packets.pcap       one record per packets row; results.mat: the rows of the three CSVs
// Expected sizes are within a factor 3 of the real files on the shipped scenarios (the timeseries
// within 1 %, unless the run diverges and stops early); the bounds are never below them
// (test/scenarios/run_size_check.sh, run_estimate_test.cpp).
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scenarios/run_options.h"
#include "scenarios/scenario.h"

namespace railcosim::scenarios {

// Expected broadcasts (hello, triggers, attempts, heartbeats) per train and second of simulated
// time outside attacks: what-if/realistic-gsmr.yaml's 24.5 per s, the largest of the scenarios
// with three followers (4 368 broadcasts by its 3 followers in the 59.47 s before it diverges,
// nearly all fixed-period attempts: under β = 1, or for a sample older than max_sample_age).
// The paper cases make 15.6 (no-attack-no-dob) to 23.2 (fixed-threshold) per s and follower. A
// long chain makes more: what-if/fifty-trains.yaml 65.5 per s (its packets.csv and events.csv
// 2.2x and 2.6x the estimate). Measured 2026-12-25 (the former 18 per s was measured before issue
// 14 added the attempts for a sample older than controller.max_sample_age):
//   railcosim run scenarios/what-if/realistic-gsmr.yaml --out o
//   awk -F, '$3 ~ /^(hello|trigger|heartbeat|attempt)$/ {n++} END {print n / 3 / 59.47}' o/events.csv
// (3 followers; 59.47 s is summary.json's diverged_at_s, duration_s for a run that completes).
inline constexpr double kTriggerRate = 24.5;
// Bytes per CSV row, measured on the shipped scenarios (expected) and the longest row (bound).
inline constexpr double kTimeseriesRowBytes = 190, kTimeseriesRowBytesMax = 400;
inline constexpr double kPacketsRowBytes = 55, kPacketsRowBytesMax = 110;
inline constexpr double kEventsRowBytes = 80, kEventsRowBytesMax = 160;
// packets.pcap (outputs/pcap_writer.h): a 24-byte file header, then per copy a 16-byte record
// header, the 50-byte pseudo-header, the link name (drops only, at most 28 characters:
// "relay:<u32>-><u32>") and the codec's 42-75 bytes. Expected: 123 B, the mean measured on
// paper/attack-train3.yaml (24 728 records, 3 036 351 B).
inline constexpr double kPcapFileHeaderBytes = 24, kPcapRecordBytes = 123, kPcapRecordBytesMax = 16 + 50 + 28 + 75;
// results.mat (outputs/mat_writer.h) holds the three CSVs as columns, zlib-compressed. Expected:
// 12 B per CSV row (measured 16.6 on paper/attack-train3.yaml, 7.4 on what-if/fifty-trains.yaml);
// bound: uncompressed, 8 B per number and 2 B per character of a text column's widest field
// (kind 14, outcome 9, link 28, event 16, detail taken as 256).
inline constexpr double kMatBytesPerRow = 12;
inline constexpr double kMatTimeseriesRowMax = 15 * 8, kMatPacketsRowMax = 8 * 8 + 2 * (14 + 9 + 28),
                        kMatEventsRowMax = 3 * 8 + 2 * (16 + 256);
// Writing results.mat after the run holds one CSV's columns at a time (the largest sets the peak):
// 8 B per number, per text field its characters and an 8-byte end, plus the rows x width matrix of
// 2-byte characters. Per row, with typical widths (detail 60): measured 194 B per packets row on
// what-if/fifty-trains.yaml (290 MB over 1 498 628 rows).
// And summary.json as one tree (outputs::to_json): 111 MB at 10^4 trains (heaptrack of bc73f4d's
// to_json, which summary.json no longer needs).
inline constexpr double kSummaryTreeBytesPerTrain = 11 * 1024;
inline constexpr double kMatTimeseriesRowMemory = 15 * 8, kMatPacketsRowMemory = 8 * 8 + 3 * (14 + 9 + 13) + 3 * 8,
                        kMatEventsRowMemory = 3 * 8 + 3 * (12 + 60) + 2 * 8;

// Bytes per train (leaders included) the simulation and its run record hold however long the run:
// the state, models and counters (measured 3.6 KiB per train by tools/bench/scale_benchmark at
// 10^3..10^4 trains) and the record's numbers (`railcosim run --no-report` of the benchmark's
// platoons for 1 h: 5.7 KiB per train of peak RSS between 1000 and 2000 trains).
inline constexpr double kTrainMemoryBytes = 6 * 1024;
// Bytes per cell of a network.line layout, held for the whole run: the layout and its cell index
// (net/line_layout.h, built for the network's configuration and again for the handover), the
// network's per-cell state and links, the packet log's link names, the loader's element names.
// Measured (peak RSS of `railcosim run --no-report`, 2 s, cells without overlap, 10^4 / 10^5 / 10^6
// cells): what-if/line-200km-rbc-attack.yaml (80 trains) 15.9 / 49.9 / 405.7 MB, 387 and 405 B per
// added cell; 5 trains in two platoons, 10 m cells on 10^5 / 10^6 / 10^7 m: 15.9 / 49.6 / 466 MB,
// 383 and 474 B.
inline constexpr double kLineCellMemoryBytes = 480;
// The report's plots (outputs/report_series.h) thin each train's series to between cap and 2 cap
// points, the cap shared out over the fleet: ~12 000 time-series points per plot in total (at
// least 64, at most 1500 per train) and ~40 000 inter-event points (at least 64, at most 5000).
// Defined here so that the report and this estimate read the same numbers.
std::size_t report_series_cap(std::size_t trains);
std::size_t report_events_cap(std::size_t trains);
// A kept time-series point: its time and each of 7 columns' value, low and high; an inter-event
// point: its time and interval.
inline constexpr double kReportSeriesPointBytes = 22 * 8, kReportEventPointBytes = 2 * 8;

struct FileEstimate {
  std::string name;  // "timeseries.csv", "packets.csv", "events.csv", "packets.pcap", "results.mat"
  double rows = 0.0, rows_bound = 0.0;
  double bytes = 0.0, bytes_bound = 0.0;
};

struct RunEstimate {
  double sampling_instants = 0.0;      // K
  double identification_ticks = 0.0;   // T
  double broadcasts = 0.0;             // expected broadcasts of all trains
  double engine_events = 0.0;          // expected engine events (instants, τ_I ticks, records, deliveries)
  std::vector<FileEstimate> files;     // the files outputs.files selects, in that order, then
                                       // packets.pcap and results.mat if outputs.pcap / mat
  double output_bytes = 0.0, output_bytes_bound = 0.0;  // sum over files
  double memory_bytes = 0.0;           // expected peak
  double fleet_memory_bytes = 0.0;     // the part of it per train (simulation, record, plots)
  // One or two lines for `railcosim validate`.
  std::string to_text() const;
};

// slice_s, slice_rows: the run's RunOptions (scenarios/run_options.h); report: whether report.html
// / report.md are written (their plots are kept while the run goes).
RunEstimate estimate_run(const Scenario& s, double slice_s = 1.0, std::uint64_t slice_rows = kDefaultSliceRows,
                         bool report = true);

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
