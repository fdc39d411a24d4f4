#include "scenarios/run_estimate.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "net/packet_log.h"
#include "scenarios/network_elements.h"
#include "scenarios/platoons.h"

namespace railcosim::scenarios {
namespace {

// Instants of a grid of period p in [0, D] (the grid starts at 0).
double grid_points(double duration, double period) {
  if (!(period > 0.0)) return 0.0;
  return std::floor(duration / period * (1.0 + 1e-12)) + 1.0;
}

constexpr double kBaseMemoryBytes = 24.0 * 1024 * 1024;
// Bytes one row holds in memory until the slice is drained (record tables, packet log).
constexpr double kTimeseriesRowMemory = 160, kPacketRowMemory = 64, kEventRowMemory = 96;
// The writer's thread (outputs/run_streams.h, IN THE BACKGROUND): rows are handed to it once
// kHandOverRows are held, so up to kHandOverRows more time-series rows wait on the run's side, and
// the batch being formatted (up to kHandOverRows + a slice) on the writer's; packet copies up to
// kMostHandedPacketRows in each of two vectors.
constexpr double kHandedPacketRowMemory = 2.0 * sizeof(net::CopyRow);

}  // namespace

std::size_t report_series_cap(std::size_t trains) {
  return std::clamp<std::size_t>(12000 / std::max<std::size_t>(1, trains), 64, 1500);
}

std::size_t report_events_cap(std::size_t trains) {
  return std::clamp<std::size_t>(40000 / std::max<std::size_t>(1, trains), 64, 5000);
}

RunEstimate estimate_run(const Scenario& s, double slice_s, std::uint64_t slice_rows, bool report) {
  RunEstimate e;
  const double D = s.simulation.duration_s, h = s.simulation.sampling_period_s;
  // With platoons: every platoon's followers, the union topology and every leader's listeners.
  const double all = static_cast<double>(total_trains(s));  // leaders included
  const double n = all - static_cast<double>(platoon_count(s));
  const net::Topology topology = line_topology(s);
  const double edges = static_cast<double>(topology.edges());
  double out0 = 0.0;
  for (net::NodeId leader : platoon_offsets(s)) out0 += static_cast<double>(topology.listeners(leader).size());
  e.sampling_instants = grid_points(D, h);
  e.identification_ticks = s.detector.enabled ? grid_points(D, s.detector.period_s) : 0.0;
  // Broadcasts per train: kTriggerRate outside attack and failure windows, the attempt rate 1/ϑ
  // (if higher) inside them, never more than one per sampling instant; + the first hello.
  double windows = 0.0;
  for (const auto* list : {&s.attacks, &s.failures}) {
    for (const AttackSpec& a : *list) windows += std::max(0.0, std::min(a.end_s, D) - std::max(a.start_s, 0.0));
  }
  windows = std::min(windows, D);
  const double quiet_rate = std::min(1.0 / h, kTriggerRate);
  const double attack_rate = std::min(1.0 / h, std::max(kTriggerRate, 1.0 / s.amets.attack_period_s));
  const double per_train = std::min(e.sampling_instants, (D - windows) * quiet_rate + windows * attack_rate + 1.0);
  e.broadcasts = per_train * all;
  const double copies_per_round = out0 + 2.0 * (edges - out0);  // one broadcast of every train
  const double network_rows = 2.0 * static_cast<double>(s.attacks.size() + s.failures.size()) +
                              static_cast<double>(s.timeline.size());

  const double ts_rows = grid_points(D, s.outputs.record_period_s) * all;
  const double packet_rows = e.identification_ticks * edges + per_train * copies_per_round;
  const double packet_bound = e.identification_ticks * edges + e.sampling_instants * copies_per_round;
  const double event_rows = per_train * n + network_rows;
  const double event_bound = 2.0 * e.sampling_instants * n + network_rows;
  if (s.outputs.timeseries) {
    e.files.push_back({"timeseries.csv", ts_rows, ts_rows, ts_rows * kTimeseriesRowBytes, ts_rows * kTimeseriesRowBytesMax});
  }
  if (s.outputs.packets) {
    e.files.push_back({"packets.csv", packet_rows, packet_bound, packet_rows * kPacketsRowBytes,
                       packet_bound * kPacketsRowBytesMax});
  }
  if (s.outputs.events) {
    e.files.push_back({"events.csv", event_rows, event_bound, event_rows * kEventsRowBytes, event_bound * kEventsRowBytesMax});
  }
  if (s.outputs.pcap) {  // one record per resolved copy: a packets.csv row
    e.files.push_back({"packets.pcap", packet_rows, packet_bound, kPcapFileHeaderBytes + packet_rows * kPcapRecordBytes,
                       kPcapFileHeaderBytes + packet_bound * kPcapRecordBytesMax});
  }
  double mat_memory = 0.0;
  if (s.outputs.mat) {  // from the CSVs written (outputs/mat_writer.h)
    const double ts = s.outputs.timeseries ? ts_rows : 0.0, pk = s.outputs.packets ? packet_rows : 0.0,
                 ev = s.outputs.events ? event_rows : 0.0;
    const double pk_bound = s.outputs.packets ? packet_bound : 0.0, ev_bound = s.outputs.events ? event_bound : 0.0;
    e.files.push_back({"results.mat", ts + pk + ev, ts + pk_bound + ev_bound, (ts + pk + ev) * kMatBytesPerRow,
                       ts * kMatTimeseriesRowMax + pk_bound * kMatPacketsRowMax + ev_bound * kMatEventsRowMax});
    // + the summary as one tree (its struct in results.mat is made from to_json).
    mat_memory = std::max({ts * kMatTimeseriesRowMemory, pk * kMatPacketsRowMemory, ev * kMatEventsRowMemory}) +
                 all * kSummaryTreeBytesPerTrain;
  }
  for (const FileEstimate& f : e.files) {
    e.output_bytes += f.bytes;
    e.output_bytes_bound += f.bytes_bound;
  }
  // Engine events: one per sampling instant, τ_I tick and record instant, plus a delivery per copy.
  e.engine_events = e.sampling_instants + e.identification_ticks + grid_points(D, s.outputs.record_period_s) + packet_rows;
  // Memory: the rows of one slice (the whole run if shorter) wait in memory, whatever the files;
  // under the row budget a slice ends at the first sampling instant past slice_rows rows
  // (Simulation::run), so it holds at most slice_rows plus one sampling period's rows. Packet
  // copies are drained only up to the oldest one still in flight: on a network with delays
  // (gsmr: ~1 s end to end at 4.8 kbit/s) the copies opened meanwhile stay too, so there the
  // packet rows keep the whole slice's share (the estimate before the budget).
  const double slice = std::min(D, std::max(slice_s, h));
  const double slice_share = D > 0.0 ? slice / D : 1.0;
  double share = slice_share;
  const double all_rows = ts_rows + packet_rows + event_rows;
  if (slice_rows > 0 && D > 0.0 && all_rows > 0.0) {
    share = std::min(share, (static_cast<double>(slice_rows) + all_rows * std::min(h, D) / D) / all_rows);
  }
  const double packet_share = s.network.model == "ideal" ? share : slice_share;
  const double hand_over = static_cast<double>(kHandOverRows);
  // (with or without timeseries.csv: the report's plots and an observer read them there too)
  const double handed_ts = std::min(ts_rows, share * ts_rows + 2.0 * hand_over) * kTimeseriesRowMemory;
  const double handed_packets =
      s.outputs.packets
          ? std::min({packet_rows, packet_share * packet_rows + hand_over, static_cast<double>(kMostHandedPacketRows)}) *
                kHandedPacketRowMemory
          : 0.0;
  e.memory_bytes = kBaseMemoryBytes + share * (ts_rows * kTimeseriesRowMemory + event_rows * kEventRowMemory) + handed_ts +
                   packet_share * packet_rows * kPacketRowMemory + handed_packets;
  // results.mat is written after the simulation is freed: its columns replace the slice's rows.
  e.memory_bytes = std::max(e.memory_bytes, kBaseMemoryBytes + mat_memory);
  // What each train holds for the whole run: its simulation and record, and the report's plots:
  // every train's series a point per record instant, each follower's inter-event points one per
  // broadcast, both thinned to at most 2 cap, in vectors grown by doubling (their capacity is
  // kept when thinning halves them).
  e.fleet_memory_bytes = all * kTrainMemoryBytes;
  if (report) {
    const std::size_t trains = total_trains(s);
    auto held = [](double points, std::size_t cap) {
      return static_cast<double>(std::bit_ceil(static_cast<std::size_t>(std::min(points, 2.0 * static_cast<double>(cap)))));
    };
    e.fleet_memory_bytes += all * held(grid_points(D, s.outputs.record_period_s), report_series_cap(trains)) * kReportSeriesPointBytes +
                            n * held(per_train, report_events_cap(trains)) * kReportEventPointBytes;
  }
  e.memory_bytes += e.fleet_memory_bytes;
  if (s.network.line.enabled) e.memory_bytes += static_cast<double>(line_cell_count(s.network.line)) * kLineCellMemoryBytes;
  return e;
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 5) {
    bytes /= 1000.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return buf;
}

namespace {

std::string count_text(double x) {
  char buf[32];
  if (x < 1e6) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", x);
  }
  return buf;
}

}  // namespace

std::string RunEstimate::to_text() const {
  std::string out = "estimate: " + count_text(sampling_instants) + " sampling instants, " +
                    count_text(identification_ticks) + " identification ticks, ~" + count_text(engine_events) +
                    " events; memory ~" + format_bytes(memory_bytes) + "\n";
  out += "  output ~" + format_bytes(output_bytes) + " (at most " + format_bytes(output_bytes_bound) + ")";
  for (std::size_t i = 0; i < files.size(); ++i) {
    const FileEstimate& f = files[i];
    out += (i ? ", " : ": ") + f.name + " " + count_text(f.rows) + " rows ~" + format_bytes(f.bytes) + " (<= " +
           format_bytes(f.bytes_bound) + ")";
  }
  return out + "\n";
}

void check_run_budget(const Scenario& s, const RunEstimate& e, const RunBudget& budget) {
  const bool output = budget.max_output_bytes > 0 && e.output_bytes > static_cast<double>(budget.max_output_bytes);
  const bool memory = budget.max_memory_bytes > 0 && e.memory_bytes > static_cast<double>(budget.max_memory_bytes);
  if (!output && !memory) return;
  std::string what = s.file + ": error: the run is too large: ";
  if (output) {
    what += "its output is estimated at " + format_bytes(e.output_bytes) + " (over --max-output-size " +
            format_bytes(static_cast<double>(budget.max_output_bytes)) + ")";
    const FileEstimate* biggest = nullptr;
    for (const FileEstimate& f : e.files) {
      if (!biggest || f.bytes > biggest->bytes) biggest = &f;
    }
    if (biggest) what += ", most of it " + biggest->name + " (" + count_text(biggest->rows) + " rows, " + format_bytes(biggest->bytes) + ")";
  }
  if (memory) {
    what += std::string(output ? "; " : "") + "its memory is estimated at " + format_bytes(e.memory_bytes) +
            " (over --max-memory " + format_bytes(static_cast<double>(budget.max_memory_bytes)) + ")";
  }
  what += "; expected a smaller run: a larger outputs.record_period, fewer outputs.files, a shorter "
          "simulation.duration, a larger simulation.sampling_period or detector.period, ";
  if (memory && s.network.line.enabled) what += "fewer network.line cells (a larger cell_spacing), ";
  what += "or raise the limit (--max-output-size, --max-memory)";
  throw RunTooLargeError(what);
}

std::optional<std::uint64_t> parse_byte_size(std::string_view text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr == begin || !(value > 0.0) || !std::isfinite(value)) return std::nullopt;
  std::string unit(ptr, end);
  for (char& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  double scale = 1.0;
  if (!unit.empty() && unit != "b") {
    const std::string_view prefixes = "kmgt";
    const std::size_t p = prefixes.find(unit[0]);
    const std::string rest = unit.substr(1);
    if (p == std::string_view::npos || !(rest.empty() || rest == "b" || rest == "ib")) return std::nullopt;
    scale = std::pow(1024.0, static_cast<double>(p + 1));
  }
  const double bytes = std::round(value * scale);
  if (!(bytes >= 1.0) || bytes > 1.8e19) return std::nullopt;
  return static_cast<std::uint64_t>(bytes);
}

}  // namespace railcosim::scenarios
