#include "outputs/run_streams.h"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "outputs/packet_accounting.h"
#include "scenarios/platoons.h"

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

void RunStreams::drain() {
  if (series_table_) {
    Fanout sink(timeseries_.get(), keep_series_ ? &series_.series_sink() : nullptr, series_observer_);
    series_table_->drain(sink);
  }
  if (events_table_) {
    Fanout sink(events_.get(), keep_series_ ? &series_.events_sink() : nullptr);
    events_table_->drain(sink);
  }
  if (events_) events_->advance(sim_.slice_end());
  // Drained even when packets.csv is not written: the log must not grow with simulated time.
  sim_.packet_log().drain_resolved([this](const net::CopyRow& r) { write_packet(r); });
  if (pcap_) {
    // A copy the log still holds may be resolved already (behind an in-flight one) or resolve
    // later, at or after the end of the slice: everything before the earliest of those is final.
    core::Time bound = sim_.slice_end();
    if (const std::optional<core::Time> t = sim_.packet_log().earliest_resolution_held()) bound = std::min(bound, *t);
    pcap_->advance(bound);
  }
}

void RunStreams::finish() {
  drain();
  if (events_) events_->finish();
  sim_.packet_log().drain_all([this](const net::CopyRow& r) { write_packet(r); });
  for (auto* f : {timeseries_file_.get(), packets_file_.get(), events_file_.get()}) {
    if (f) f->commit();
  }
  if (pcap_) pcap_->commit();
}

void RunStreams::write_packet(const net::CopyRow& row) {
  if (pcap_) pcap_->add(row);
  if (packets_file_) write_packets_csv_row(packets_file_->stream(), row, sim_.packet_log().links());
}

}  // namespace railcosim::outputs
