#pragma once
// The followers' positions and velocities at every recorded instant of a run (the fleet's
// time-series table, outputs.record_period apart): a golden run keeps its trace, and an attacked
// run of the same scenario and seed is compared with it row by row while it streams, so neither
// needs its rows in memory.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/row_sink.h"

namespace railcosim::campaigns {

// Rows in the table's order (instant-major, then train), the leader left out.
struct Trace {
  std::vector<double> position_m, velocity_mps;
  std::size_t rows() const { return position_m.size(); }
};

// Where a time-series row holds what a trace needs (found on the first row).
struct SeriesColumns {
  std::size_t train = 0, position = 0, velocity = 0;
  static SeriesColumns of(const core::RecordTable& table);
};

class TraceRecorder : public core::RowSink {
 public:
  explicit TraceRecorder(Trace& out) : out_(out) {}
  void row(const core::RecordTable& table, std::size_t index) override;

 private:
  Trace& out_;
  std::optional<SeriesColumns> columns_;
};

// How far a run strays from a golden trace: the maximum over the rows both have.
class TraceComparator : public core::RowSink {
 public:
  explicit TraceComparator(const Trace& golden) : golden_(golden) {}
  void row(const core::RecordTable& table, std::size_t index) override;

  double max_position_deviation_m() const { return position_; }
  double max_velocity_deviation_mps() const { return velocity_; }
  // Every row equal bit for bit, and as many rows as the golden run: "no difference".
  bool identical() const { return identical_ && compared_ == golden_.rows(); }

 private:
  const Trace& golden_;
  std::size_t compared_ = 0;
  double position_ = 0.0, velocity_ = 0.0;
  bool identical_ = true;
  std::optional<SeriesColumns> columns_;
};

}  // namespace railcosim::campaigns
