#include "core/record_table.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace railcosim::core {
namespace {

bool same_columns(const std::vector<Column>& a, const std::vector<Column>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || a[i].kind != b[i].kind) return false;
  }
  return true;
}

}  // namespace

RecordTable::RecordTable(std::string name, std::vector<Column> columns)
    : name_(std::move(name)), columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("RecordTable '" + name_ + "' needs columns");
}

std::size_t RecordTable::column_index(std::string_view name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].name == name) return i;
  }
  throw std::out_of_range("table '" + name_ + "' has no column '" + std::string(name) + "'");
}

void RecordTable::append(std::initializer_list<Cell> row) {
  if (row.size() != columns_.size()) {
    throw std::invalid_argument("table '" + name_ + "': a row has " + std::to_string(row.size()) +
                                " cells, the table has " + std::to_string(columns_.size()) +
                                " columns");
  }
  grow_to(size_ + row.size());
  for (const Cell& c : row) {
    blocks_[size_ >> kBlockBits][size_ & (kBlockCells - 1)] = c;
    ++size_;
  }
}

void RecordTable::grow_to(std::size_t cells) {
  while (blocks_.size() * kBlockCells < cells) blocks_.push_back(std::make_unique<Cell[]>(kBlockCells));
}

void RecordTable::reserve(std::size_t rows) { grow_to(rows * columns_.size()); }

void RecordTable::drain(RowSink& sink) {
  const std::size_t n = rows();
  for (std::size_t r = 0; r < n; ++r) sink.row(*this, r);
  // The blocks stay: the next slice reuses them, so memory stays at one slice's rows.
  size_ = 0;
  drained_ += n;
}

void RecordTable::hand_over(RecordTable& to) {
  if (!same_columns(to.columns_, columns_)) throw std::invalid_argument("table '" + name_ + "': hand_over to a table with other columns");
  if (to.size_ != 0) throw std::logic_error("table '" + name_ + "': hand_over to a table that still holds rows");
  const std::size_t n = rows();
  blocks_.swap(to.blocks_);
  std::swap(size_, to.size_);
  drained_ += n;
  for (std::size_t code = to.symbols_.size(); code < symbols_.size(); ++code) {
    to.symbols_.push_back(symbols_[code]);
    to.symbol_codes_.emplace(symbols_[code], static_cast<std::int64_t>(code));
  }
}

Cell RecordTable::symbol(std::string_view text) {
  auto it = symbol_codes_.find(text);
  if (it != symbol_codes_.end()) return Cell::of_int(it->second);
  const auto code = static_cast<std::int64_t>(symbols_.size());
  symbols_.emplace_back(text);
  symbol_codes_.emplace(std::string(text), code);
  return Cell::of_int(code);
}

RecordTable& Recorder::table(const std::string& name, const std::vector<Column>& columns) {
  if (RecordTable* t = find(name)) {
    if (!same_columns(t->columns(), columns)) throw std::invalid_argument("table '" + name + "' exists with other columns");
    return *t;
  }
  tables_.emplace_back(name, columns);
  return tables_.back();
}

RecordTable* Recorder::find(std::string_view name) {
  for (auto& t : tables_) {
    if (t.name() == name) return &t;
  }
  return nullptr;
}
const RecordTable* Recorder::find(std::string_view name) const {
  return const_cast<Recorder*>(this)->find(name);
}

std::string format_cell(const RecordTable& table, std::size_t row, std::size_t column) {
  const Cell c = table.at(row, column);
  switch (table.columns()[column].kind) {
    case ColumnKind::time: return Time::from_ns(c.integer).to_string();
    case ColumnKind::integer: return std::to_string(c.integer);
    case ColumnKind::symbol: return table.symbol_text(c.integer);
    case ColumnKind::real: {
      if (std::isnan(c.real)) return "nan";
      if (std::isinf(c.real)) return c.real > 0 ? "inf" : "-inf";
      char buf[32];
      auto r = std::to_chars(buf, buf + sizeof buf, c.real);
      return std::string(buf, r.ptr);
    }
  }
  return {};
}

}  // namespace railcosim::core
