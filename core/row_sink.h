#pragma once
// Where drained rows go. RecordTable::drain() hands every row it holds to a RowSink, in append
// order, and then forgets them: a run can stream its tables to files between scheduler slices
// while no table grows with simulated time. The engine never formats or writes anything itself;
// sinks live above it (outputs/).
#include <cstddef>

namespace railcosim::core {

class RecordTable;

class RowSink {
 public:
  virtual ~RowSink() = default;
  // One row of `table` (read it with table.at(index, column) / format_cell). Valid only during
  // the call: the table drops its rows after the drain.
  virtual void row(const RecordTable& table, std::size_t index) = 0;
};

}  // namespace railcosim::core
