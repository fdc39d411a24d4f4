#pragma once
// Recording hooks. Models append typed rows to tables while the simulation runs; nothing is
// formatted as text inside the event loop. Writers (CSV, JSON) either read the tables after the
// run or, for long runs, drain() them into a RowSink between scheduler slices (core/row_sink.h),
// or hand_over() them to another table drained elsewhere, so that only a bounded number of rows
// is ever held.
// A symbol column stores small integer codes with a per-table dictionary, so that names such as
// "attack" or "train3" cost one integer per row.
#include <cstdint>
#include <deque>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/row_sink.h"
#include "core/time.h"

namespace railcosim::core {

enum class ColumnKind : std::uint8_t { time, integer, real, symbol };

struct Column {
  std::string name;
  ColumnKind kind;
};

// One cell of a row: an 8-byte value whose meaning comes from its column's kind.
union Cell {
  std::int64_t integer;
  double real;
  static Cell of_time(Time t) { Cell c; c.integer = t.ns(); return c; }
  static Cell of_int(std::int64_t v) { Cell c; c.integer = v; return c; }
  static Cell of_real(double v) { Cell c; c.real = v; return c; }
};

class RecordTable {
 public:
  RecordTable(std::string name, std::vector<Column> columns);

  const std::string& name() const { return name_; }
  const std::vector<Column>& columns() const { return columns_; }
  std::size_t column_index(std::string_view name) const;  // throws std::out_of_range
  // Rows held now (appended and not yet drained).
  std::size_t rows() const { return columns_.empty() ? 0 : size_ / columns_.size(); }
  // Rows ever appended, drained or not.
  std::uint64_t appended() const { return drained_ + rows(); }

  // Appends one row; the number of cells must equal the number of columns.
  void append(std::initializer_list<Cell> row);
  // The code of a symbol (interned on first use). Use it in a symbol column.
  Cell symbol(std::string_view text);
  const std::string& symbol_text(std::int64_t code) const { return symbols_.at(code); }

  Cell at(std::size_t row, std::size_t column) const {
    const std::size_t i = row * columns_.size() + column;
    return blocks_[i >> kBlockBits][i & (kBlockCells - 1)];
  }
  void reserve(std::size_t rows);

  // Hands every held row to `sink` in append order, then forgets them (the symbol dictionary
  // stays: codes remain valid). Row indices restart at 0. If the sink throws, the table keeps
  // all its rows (a failed run is abandoned anyway).
  void drain(RowSink& sink);
  // Moves every held row to `to` (a table with the same columns that holds no rows) without
  // copying a cell: `to` takes this table's blocks and gives its own back for the next rows, and
  // learns the symbols added since, so that its rows read the same. The rows count as drained
  // here. Afterwards the two tables share nothing: `to` may be drained on another thread while
  // this one is appended to (outputs/run_streams.h).
  void hand_over(RecordTable& to);

 private:
  std::string name_;
  std::vector<Column> columns_;
  // The cells held, row after row, in blocks of kBlockCells (32 KiB) kept across drains: a slice
  // of a large fleet is megabytes of rows, which a vector grown by doubling held up to twice
  // (and copied at every growth; issue 12, scale).
  static constexpr std::size_t kBlockBits = 12;
  static constexpr std::size_t kBlockCells = std::size_t{1} << kBlockBits;
  void grow_to(std::size_t cells);
  std::vector<std::unique_ptr<Cell[]>> blocks_;
  std::size_t size_ = 0;  // cells held
  std::uint64_t drained_ = 0;
  // Transparent hashing: looking a symbol up does not build a std::string.
  struct TextHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  std::vector<std::string> symbols_;
  std::unordered_map<std::string, std::int64_t, TextHash, std::equal_to<>> symbol_codes_;
};

// The set of tables of one simulation, addressable by name.
class Recorder {
 public:
  // Creates the table, or returns the existing one after checking its columns are the same.
  // The reference stays valid for the Recorder's lifetime.
  RecordTable& table(const std::string& name, const std::vector<Column>& columns);
  RecordTable* find(std::string_view name);
  const RecordTable* find(std::string_view name) const;
  const std::deque<RecordTable>& tables() const { return tables_; }

 private:
  std::deque<RecordTable> tables_;  // a deque: references to a table stay valid as tables are added
};

// Formats a cell for CSV: times as exact decimal seconds, reals in the shortest form that reads
// back to the same double, symbols as their text.
std::string format_cell(const RecordTable& table, std::size_t row, std::size_t column);

}  // namespace railcosim::core
