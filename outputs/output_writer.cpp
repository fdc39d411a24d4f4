#include "outputs/output_writer.h"

#include <algorithm>

#include "outputs/buffered_file.h"

#include "core/record_table.h"
#include "outputs/csv_streams.h"
#include "outputs/packet_accounting.h"

namespace railcosim::outputs {
namespace {

const core::RecordTable* table(const scenarios::Simulation& sim, const std::string& suffix) {
  return sim.recorder().find(sim.fleet_config().table_prefix + suffix);
}

// Every row a table still holds, without draining it.
void feed(const core::RecordTable* t, core::RowSink& sink) {
  if (!t) return;
  for (std::size_t r = 0; r < t->rows(); ++r) sink.row(*t, r);
}

}  // namespace

nlohmann::ordered_json make_summary(const scenarios::Simulation& sim) { return to_json(make_run_record(sim)); }

void write_timeseries_csv(const scenarios::Simulation& sim, std::ostream& out) {
  TimeseriesCsv csv(out);
  feed(table(sim, "series"), csv);
}

void write_packets_csv(const scenarios::Simulation& sim, std::ostream& out) {
  write_held_packets_csv(out, sim.packet_log());
}

void write_events_csv(const scenarios::Simulation& sim, std::ostream& out) {
  EventsCsv csv(out, sim);
  feed(table(sim, "events"), csv);
  csv.finish();
}

void write_file_atomically(const std::string& path, const std::string& text,
                           std::optional<std::filesystem::perms> mode) {
  // BufferedFile checks every write and the close, and removes path.tmp if anything fails.
  BufferedFile file(path, std::min<std::size_t>(text.size() + 1, std::size_t{1} << 16));
  file.stream() << text;
  if (mode) file.set_permissions(*mode);
  file.commit();
}

}  // namespace railcosim::outputs
