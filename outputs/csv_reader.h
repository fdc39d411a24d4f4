#pragma once
// A strict RFC 4180 reader for the run folder's CSV files (`railcosim report DIR`), record by
// record, so a file of any size is read in constant memory. Every problem is a CsvError whose
// text is `file:line: error: ...`: a file that ends inside a line (truncated), a record with more
// or fewer fields than the header, a missing column, a field that is not a number, an
// unterminated quote, a control byte.
//
// Why our own: no C++ CSV library is packaged in Debian bookworm that we could depend on
// (libcsv3 is a C callback parser without line numbers; rapidcsv, csv-parser and
// fast-cpp-csv-parser are not packaged), and the grammar is small: fields separated by ',',
// records ended by LF or CRLF, a field may be quoted ("...") with "" for a quote inside, and a
// quoted field may hold ',' and line ends.
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace railcosim::outputs {

// A damaged or incomplete run folder read back (`railcosim report DIR`, exit status 2): the text
// is `FILE:LINE: error: ...`, or `FILE: error: ...` when no line applies (a missing file).
class DamagedInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CsvError : public DamagedInputError {
 public:
  using DamagedInputError::DamagedInputError;
};

class CsvReader {
 public:
  // Opens `path` and reads the header record. Throws CsvError if it cannot be opened or the
  // header is bad (empty file, duplicate column).
  explicit CsvReader(std::string path);

  const std::vector<std::string>& header() const { return header_; }
  // Index of a header column. Throws CsvError "missing column" naming the file.
  std::size_t column(std::string_view name) const;
  bool has_column(std::string_view name) const;

  // Reads the next record; false at the end of the file. Throws CsvError on a damaged record.
  bool next();
  // The current record (after next() returned true).
  const std::string& field(std::size_t column) const { return fields_.at(column); }
  // A field as a number: a decimal or exponent form, nan, inf or -inf, and nothing else. Empty
  // is an error unless allow_empty (then NaN).
  double number(std::size_t column, bool allow_empty = false) const;
  std::int64_t integer(std::size_t column) const;
  // The line the current record starts on (the header is line 1).
  std::size_t line() const { return record_line_; }
  const std::string& path() const { return path_; }

  // Throws CsvError "path:line: error: message" for the current record.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  // Reads one record into fields_; false if the file ended before its first byte.
  bool read_record();
  [[noreturn]] void fail_at(std::size_t line, const std::string& message) const;

  std::string path_;
  std::ifstream in_;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
  std::size_t line_ = 1;         // line of the next byte
  std::size_t record_line_ = 1;  // line the current record starts on
};

}  // namespace railcosim::outputs
