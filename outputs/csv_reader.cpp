#include "outputs/csv_reader.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace railcosim::outputs {
namespace {

std::string shown(const std::string& field) {
  std::string s = field.size() > 40 ? field.substr(0, 40) + "..." : field;
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  return "'" + s + "'";
}

}  // namespace

CsvReader::CsvReader(std::string path) : path_(std::move(path)), in_(path_, std::ios::binary) {
  if (!in_) throw CsvError(path_ + ": error: cannot open the file");
  if (!read_record()) fail_at(1, "the file is empty (no header line)");
  header_ = std::move(fields_);
  for (std::size_t i = 0; i < header_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (header_[i] == header_[j]) fail_at(1, "column '" + header_[i] + "' appears twice in the header");
    }
  }
}

bool CsvReader::has_column(std::string_view name) const {
  for (const std::string& h : header_) {
    if (h == name) return true;
  }
  return false;
}

std::size_t CsvReader::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  fail_at(1, "missing column '" + std::string(name) + "' in the header");
}

bool CsvReader::next() {
  if (!read_record()) return false;
  if (fields_.size() != header_.size()) {
    fail_at(record_line_, "the record has " + std::to_string(fields_.size()) + " field(s), the header has " +
                              std::to_string(header_.size()));
  }
  return true;
}

bool CsvReader::read_record() {
  fields_.clear();
  record_line_ = line_;
  std::streambuf* buf = in_.rdbuf();
  using traits = std::char_traits<char>;
  int c = buf->sbumpc();
  if (c == traits::eof()) return false;
  std::string field;
  bool quoted = false;       // inside a quoted field
  bool was_quoted = false;   // the current field was quoted (only a separator may follow)
  for (;; c = buf->sbumpc()) {
    if (c == traits::eof()) {
      if (quoted) fail_at(record_line_, "the file ends inside a quoted field (truncated?)");
      fail_at(line_, "the file ends inside a line (truncated?): the last line has no line end");
    }
    const auto ch = static_cast<char>(c);
    const auto byte = static_cast<unsigned char>(c);
    if (quoted) {
      if (ch == '"') {
        if (buf->sgetc() == '"') {
          buf->sbumpc();
          field += '"';
        } else {
          quoted = false;
        }
      } else {
        if (ch == '\n') ++line_;
        field += ch;
      }
      continue;
    }
    if (ch == ',') {
      fields_.push_back(std::move(field));
      field.clear();
      was_quoted = false;
    } else if (ch == '\n' || (ch == '\r' && buf->sgetc() == '\n')) {
      if (ch == '\r') buf->sbumpc();
      fields_.push_back(std::move(field));
      ++line_;
      return true;
    } else if (ch == '"') {
      if (!field.empty() || was_quoted) fail_at(line_, "a quote inside an unquoted field");
      quoted = was_quoted = true;
    } else if (was_quoted) {
      fail_at(line_, "text after the closing quote of a field");
    } else if ((byte < 0x20 && ch != '\t') || byte == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(byte));
      fail_at(line_, std::string("unexpected control byte ") + hex + " (a damaged file?)");
    } else {
      field += ch;
    }
  }
}

double CsvReader::number(std::size_t column, bool allow_empty) const {
  const std::string& s = field(column);
  if (s.empty()) {
    if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
    fail("column '" + header_.at(column) + "' is empty, expected a number");
  }
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) {
    fail("column '" + header_.at(column) + "': " + shown(s) + " is not a number");
  }
  return v;
}

std::int64_t CsvReader::integer(std::size_t column) const {
  const std::string& s = field(column);
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    fail("column '" + header_.at(column) + "': " + shown(s) + " is not an integer");
  }
  return v;
}

void CsvReader::fail(const std::string& message) const { fail_at(record_line_, message); }

void CsvReader::fail_at(std::size_t line, const std::string& message) const {
  throw CsvError(path_ + ":" + std::to_string(line) + ": error: " + message);
}

}  // namespace railcosim::outputs
