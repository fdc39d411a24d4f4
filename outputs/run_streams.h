#pragma once
// The per-run files while the run goes: timeseries.csv, events.csv and packets.csv (as the
// scenario's outputs select them) are opened in the run's (temporary) folder under temporary
// names; drain(), called between scheduler slices (scenarios::Simulation::run's after_slice),
// moves the rows of the fleet's record tables to the files and to the report's thinned plots and
// forgets them; finish() writes what is left and renames the files. The simulation is never
// touched from an event handler, and no table grows with simulated time.
//
// packets.csv: each drain() hands the packet log's resolved copies (in open order, up to the
// oldest one still in flight) to the file and the log forgets them; finish() writes the rest,
// in-flight copies included. packets.pcap (outputs.pcap) gets the same rows (outputs/pcap_writer.h)
// and writes them in time order, up to the earliest resolution the log may still hand over.
//
// IN THE BACKGROUND. timeseries.csv (with the report's plots of it and the series observer) and
// packets.csv are formatted on a thread of their own (outputs/background_writer.h) while the
// run goes on. Once the series table and the packet rows collected since hold
// scenarios::kHandOverRows rows (and in finish()), drain() waits for the writer's previous job,
// hands the series table's rows over to a second table (core::RecordTable::hand_over, no copy)
// and the packet rows in a vector, and posts the next job. So besides a slice, up to a slice and
// 2 kHandOverRows more time-series rows are in memory, and the copies of packets.csv twice (those
// being written, those collected) up to scenarios::kMostHandedPacketRows each (the estimate counts
// them: scenarios/run_estimate.h); past that many, the rest of a slice's packets.csv rows are
// written on the calling thread. events.csv and packets.pcap, which read the
// simulation as they write, stay on the calling thread. The files are the same byte for byte:
// each is written by one thread, in the same order. An error of the writer's thread surfaces at
// the next hand-over (a drain() up to kHandOverRows rows later) or in finish().
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "outputs/background_writer.h"
#include "outputs/buffered_file.h"
#include "outputs/csv_streams.h"
#include "outputs/pcap_writer.h"
#include "outputs/report_series.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {

class RunStreams {
 public:
  // Opens the selected files in the existing folder `dir`. `simulation` must outlive this.
  // `report_series`: keep the report's thinned plots (false when no report is written: at 10^3
  // trains and more, over an hour, they are up to 24 KiB per train, about four times the 6 KiB
  // the simulation and record hold).
  RunStreams(scenarios::Simulation& simulation, const std::string& dir, bool report_series = true);
  ~RunStreams();
  RunStreams(const RunStreams&) = delete;
  RunStreams& operator=(const RunStreams&) = delete;

  // Also hands every time-series row to `observer` (nullptr: none), on the writer's thread (see
  // IN THE BACKGROUND; finish() returns after the last); must outlive this.
  void set_series_observer(core::RowSink* observer) { series_observer_ = observer; }

  // After a slice: every event up to simulation.slice_end() has been processed.
  void drain();
  // After Simulation::run(): the remaining rows; commits every file.
  void finish();

  // Empty (no train) when not kept.
  const ReportSeries& report_series() const { return series_; }
  // After finish(): hands the plots over (the streams are then of no further use).
  ReportSeries take_report_series() { return std::move(series_); }
  // The files written (names inside dir), in the order opened.
  const std::vector<std::string>& files() const { return files_; }

 private:
  void write_packet(const net::CopyRow& row);
  // Its packets.csv line, on the calling thread (the writer's job must not be running).
  void write_packet_row(const net::CopyRow& row);
  // drain(); `last`: hand everything over, however few rows.
  void drain_slice(bool last);
  // The writer's job for the rows handed over.
  void write_handed();

  scenarios::Simulation& sim_;
  ReportSeries series_;
  bool keep_series_;
  std::unique_ptr<BufferedFile> timeseries_file_, events_file_, packets_file_;
  std::unique_ptr<TimeseriesCsv> timeseries_;
  std::unique_ptr<EventsCsv> events_;
  std::unique_ptr<PcapWriter> pcap_;
  core::RecordTable* series_table_ = nullptr;
  core::RowSink* series_observer_ = nullptr;
  core::RecordTable* events_table_ = nullptr;
  std::vector<std::string> files_;
  // The writer's side: the series rows and packet rows of the batch being formatted, and the
  // log's link names as of its hand-over. The calling thread touches them only between the
  // writer's jobs.
  std::optional<core::RecordTable> series_handed_;
  std::vector<net::CopyRow> packets_handed_;
  std::vector<std::string> links_handed_;
  std::vector<net::CopyRow> packets_next_;  // the calling thread's: packet rows since the last hand-over
  // Last: destroyed (joined) first, while the files and sinks its jobs use still exist.
  BackgroundWriter writer_;
};

}  // namespace railcosim::outputs
