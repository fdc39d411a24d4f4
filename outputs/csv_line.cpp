#include "outputs/csv_line.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <utility>

namespace railcosim::outputs {
void CsvLine::shortest(double v) { end_ = std::to_chars(room(kMaxNumber), cap_, v).ptr; }

void CsvLine::real(double v) {
  // std::to_chars writes "inf" and "-inf" as format_cell does, but "-nan" for a NaN with its
  // sign bit set (x86's default NaN): format_cell writes "nan" for every NaN.
  if (std::isnan(v)) {
    text("nan");
  } else {
    shortest(v);
  }
}

void CsvLine::write(std::ostream& out) {
  out.write(begin_, static_cast<std::streamsize>(end_ - begin_));
  end_ = begin_;
}

void CsvLine::grow(std::size_t n) {
  const std::size_t size = static_cast<std::size_t>(end_ - begin_);
  const std::size_t capacity = std::max(2 * static_cast<std::size_t>(cap_ - begin_), size + n);
  std::unique_ptr<char[]> bigger(new char[capacity]);
  std::memcpy(bigger.get(), begin_, size);
  heap_ = std::move(bigger);
  begin_ = heap_.get();
  end_ = begin_ + size;
  cap_ = begin_ + capacity;
}

}  // namespace railcosim::outputs
