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
#include <memory>
#include <string>
#include <vector>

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

  // Also hands every time-series row to `observer` (nullptr: none); must outlive this.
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
};

}  // namespace railcosim::outputs
