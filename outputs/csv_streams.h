#pragma once
// The CSV files of a run, formatted row by row as the fleet's record tables are drained
// (core::RowSink), so a run never holds more than one slice of rows. The same classes write the
// files of a finished in-memory Simulation (output_writer.h): one formatting path, byte for byte.
#include <cstdint>
#include <deque>
#include <iosfwd>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/record_table.h"
#include "net/packet_log.h"

namespace railcosim::scenarios {
class Simulation;
}

namespace railcosim::outputs {

// timeseries.csv from the "<prefix>series" table: writes the header at construction, then one
// line per row in the documented column order.
class TimeseriesCsv : public core::RowSink {
 public:
  explicit TimeseriesCsv(std::ostream& out);
  void row(const core::RecordTable& table, std::size_t index) override;

 private:
  std::ostream& out_;
  std::vector<std::size_t> columns_;  // table columns in CSV order, looked up on the first row
};

// events.csv: the fleet's event rows (fed through row(), in the order recorded) merged with the
// rows the network and the scenario add — attack/failure starts and ends, leader_brake, gust,
// set — in time order, each group in its own order, fleet rows first at equal times. This is
// exactly a stable sort of (fleet rows, attack rows, timeline rows) by time, done as a streaming
// merge: the added rows are known (by time) before the run, so a fleet row is written as soon as
// it arrives unless an added row is due before it.
//
// An added row is written once the run has passed its time (advance(done) says every event up
// to `done` has been processed: no fleet row at or before it can still come) and its text is
// final: an attack_start row names the followers the interval cut off, which the network may
// extend until the interval ends, so it waits for the end. Fleet rows that come after a waiting
// row are held (at most one attack interval's worth of rows).
class EventsCsv : public core::RowSink {
 public:
  // Writes the header. `simulation` must outlive this object (attack rows are read when due).
  EventsCsv(std::ostream& out, const scenarios::Simulation& simulation);
  // A fleet event row. Throws std::logic_error if it is earlier than a row already received.
  void row(const core::RecordTable& table, std::size_t index) override;
  // Every event with time <= done has been processed: writes every row that is final.
  void advance(core::Time done);
  // The run is over: writes everything still held.
  void finish();

 private:
  struct Added {
    core::Time t;
    core::Time final_at;  // its text is known once the run has passed this time
    enum class Kind { attack_start, attack_end, text } kind = Kind::text;
    std::size_t attack = 0;
    std::string line;  // Kind::text: the whole line
  };
  struct Held {
    core::Time t;
    std::string line;
  };
  void write_ready(core::Time done, bool all);
  std::string line_of(const Added& added) const;

  std::ostream& out_;
  const scenarios::Simulation& sim_;
  std::vector<Added> added_;  // sorted by time, stable
  std::size_t next_added_ = 0;
  std::deque<Held> held_;
  core::Time last_fleet_;
  bool any_fleet_ = false;
  std::unordered_map<std::int64_t, core::Time> last_send_;  // per train: its previous broadcast
  std::size_t ct_ = 0, ctrain_ = 0, ckind_ = 0, ch_ = 0, cthreshold_ = 0;
  bool columns_known_ = false;
};

// packets.csv is written by outputs/packet_accounting.h (the same rows as the packet counts).

}  // namespace railcosim::outputs
