#include "outputs/run_streams.h"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "outputs/packet_accounting.h"
#include "scenarios/platoons.h"
#include "scenarios/run_options.h"

namespace railcosim::outputs {
namespace {

// Hands each row to up to three sinks (a file, the report's plots, an observer); null ones are skipped.
struct Fanout : core::RowSink {
  core::RowSink* sinks[3];
  Fanout(core::RowSink* a, core::RowSink* b, core::RowSink* c = nullptr) : sinks{a, b, c} {}
  void row(const core::RecordTable& table, std::size_t index) override {
    for (core::RowSink* s : sinks) {
      if (s) s->row(table, index);
    }
  }
};

}  // namespace

RunStreams::RunStreams(scenarios::Simulation& sim, const std::string& dir, bool report_series)
    : sim_(sim), series_(scenarios::total_trains(sim.scenario())), keep_series_(report_series) {
  namespace fs = std::filesystem;
  const scenarios::OutputSpec& o = sim.scenario().outputs;
  const std::string& prefix = sim.fleet_config().table_prefix;
  series_table_ = sim.recorder().find(prefix + "series");
  events_table_ = sim.recorder().find(prefix + "events");
  if (series_table_) series_handed_.emplace(series_table_->name(), series_table_->columns());
  // The report of the run is the one `railcosim report` makes of its folder: no time plots
  // without timeseries.csv, no trigger-interval plot without events.csv (docs/outputs.md).
  series_.has_timeseries = o.timeseries;
  series_.has_events = o.events;
  auto open = [&](const char* name) {
    files_.emplace_back(name);
    return std::make_unique<BufferedFile>((fs::path(dir) / name).string());
  };
  if (o.timeseries) {
    timeseries_file_ = open("timeseries.csv");
    timeseries_ = std::make_unique<TimeseriesCsv>(timeseries_file_->stream());
  }
  if (o.packets) {
    packets_file_ = open("packets.csv");
    write_packets_csv_header(packets_file_->stream());
  }
  if (o.events) {
    events_file_ = open("events.csv");
    events_ = std::make_unique<EventsCsv>(events_file_->stream(), sim);
  }
  if (o.pcap) {
    files_.emplace_back("packets.pcap");
    sim.packet_log().keep_messages(true);
    pcap_ = std::make_unique<PcapWriter>((fs::path(dir) / "packets.pcap").string(), sim.packet_log());
  }
}

RunStreams::~RunStreams() = default;

void RunStreams::drain() { drain_slice(false); }

void RunStreams::drain_slice(bool last) {
  if (events_table_) {
    Fanout sink(events_.get(), keep_series_ ? &series_.events_sink() : nullptr);
    events_table_->drain(sink);
  }
  if (events_) events_->advance(sim_.slice_end());
  // Drained even when packets.csv is not written: the log must not grow with simulated time.
  bool here = false;  // more rows than the writer is handed: the rest of this slice's are written here
  sim_.packet_log().drain_resolved([this, &here](const net::CopyRow& r) {
    if (pcap_) pcap_->add(r);
    if (!packets_file_) return;
    if (!here && packets_next_.size() == scenarios::kMostHandedPacketRows) {
      writer_.wait();  // its rows come first; then the file is this thread's
      for (const net::CopyRow& held : packets_next_) write_packet_row(held);
      packets_next_.clear();
      here = true;
    }
    if (here) return write_packet_row(r);
    net::CopyRow& c = packets_next_.emplace_back();  // without the body: packets.csv does not print it
    static_cast<net::CopyRowCore&>(c) = r;
    c.link = r.link;
    c.attack = r.attack;
  });
  if (pcap_) {
    // A copy the log still holds may be resolved already (behind an in-flight one) or resolve
    // later, at or after the end of the slice: everything before the earliest of those is final.
    core::Time bound = sim_.slice_end();
    if (const std::optional<core::Time> t = sim_.packet_log().earliest_resolution_held()) bound = std::min(bound, *t);
    pcap_->advance(bound);
  }
  // Handing over wakes the writer's thread, ~10 us on a virtual machine: only once enough rows
  // are held (the paper case: every ~15 slices instead of every slice).
  const std::size_t held = (series_table_ ? series_table_->rows() : 0) + packets_next_.size();
  if (!last && held < scenarios::kHandOverRows) return;
  writer_.wait();  // the previous rows are written: what was handed over is free again
  if (series_table_) series_table_->hand_over(*series_handed_);
  packets_handed_.swap(packets_next_);
  packets_next_.clear();
  if (packets_file_) {
    // links() spells the names of links added since on this thread (it writes a cache).
    const std::vector<std::string>& links = sim_.packet_log().links();
    links_handed_.insert(links_handed_.end(), links.begin() + static_cast<std::ptrdiff_t>(links_handed_.size()), links.end());
  }
  writer_.post([this] { write_handed(); });
}

void RunStreams::write_handed() {
  if (series_handed_) {
    Fanout sink(timeseries_.get(), keep_series_ ? &series_.series_sink() : nullptr, series_observer_);
    series_handed_->drain(sink);
  }
  if (packets_file_) {
    for (const net::CopyRow& r : packets_handed_) write_packets_csv_row(packets_file_->stream(), r, links_handed_);
  }
}

void RunStreams::finish() {
  drain_slice(true);
  if (events_) events_->finish();
  writer_.wait();  // the writer is idle from here on: the rest is written on this thread
  sim_.packet_log().drain_all([this](const net::CopyRow& r) { write_packet(r); });
  for (auto* f : {timeseries_file_.get(), packets_file_.get(), events_file_.get()}) {
    if (f) f->commit();
  }
  if (pcap_) pcap_->commit();
}

void RunStreams::write_packet(const net::CopyRow& row) {
  if (pcap_) pcap_->add(row);
  if (packets_file_) write_packet_row(row);
}

void RunStreams::write_packet_row(const net::CopyRow& row) {
  write_packets_csv_row(packets_file_->stream(), row, sim_.packet_log().links());
}

}  // namespace railcosim::outputs
