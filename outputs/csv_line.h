#pragma once
// One line of a CSV file assembled in place and written with one call. The writers of
// timeseries.csv, events.csv and packets.csv format some 10^5 cells per paper-case run: a stream
// insertion, a temporary std::string or an out-of-line std::string::push_back per cell cost more
// than the simulation of the row. Each cell has the text the files have always had; a line of up
// to 512 bytes needs no allocation.
#include <charconv>
#include <concepts>
#include <cstring>
#include <iosfwd>
#include <memory>
#include <string_view>

#include "core/time.h"

namespace railcosim::outputs {

class CsvLine {
 public:
  CsvLine() = default;
  CsvLine(const CsvLine&) = delete;  // points into itself
  CsvLine& operator=(const CsvLine&) = delete;

  // Time::to_string's text: exact decimal seconds.
  void time(core::Time t) { end_ = t.format(room(core::Time::kMaxChars)); }
  template <std::integral I>
    requires(sizeof(I) <= 8)  // at most 20 characters: within kMaxNumber
  void integer(I v) {
    end_ = std::to_chars(room(kMaxNumber), cap_, v).ptr;
  }
  // core::format_cell's text of a real: shortest round trip, "nan" (whatever its sign), "inf",
  // "-inf".
  void real(double v);
  // std::to_chars' shortest round-trip text as it is: a NaN keeps its sign ("-nan").
  void shortest(double v);
  void text(std::string_view s) {
    std::memcpy(room(s.size()), s.data(), s.size());
    end_ += s.size();
  }
  void put(char c) {
    *room(1) = c;
    ++end_;
  }

  std::string_view view() const { return {begin_, static_cast<std::size_t>(end_ - begin_)}; }
  // Writes the text (one ostream::write) and empties the line.
  void write(std::ostream& out);

 private:
  static constexpr std::size_t kMaxNumber = 32;  // "-2.2250738585072014e-308" has 24, any integer 20
  // Where the next n bytes go (growing the buffer if they do not fit).
  char* room(std::size_t n) {
    if (static_cast<std::size_t>(cap_ - end_) < n) grow(n);
    return end_;
  }
  void grow(std::size_t n);

  char inline_[512];
  std::unique_ptr<char[]> heap_;
  char* begin_ = inline_;
  char* end_ = inline_;
  char* cap_ = inline_ + sizeof inline_;
};

}  // namespace railcosim::outputs
