#include "outputs/mat_writer.h"

#include <matio.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <vector>

#include "outputs/buffered_file.h"
#include "outputs/csv_reader.h"
#include "outputs/matio_library.h"
#include "outputs/run_record.h"

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;

// matio reports through a process-wide log function (stderr by default); ours keeps the last
// message of this thread for the WriteError instead. Installed once (the pointer never changes).
// While a file is read back (verify), every error or warning is kept as well: matio's reader
// goes on past a damaged variable and says so only there.
thread_local std::string matio_message;
thread_local std::string* matio_complaints = nullptr;
void capture_matio_log(int level, char* message) {
  matio_message = message ? message : "";
  if (matio_complaints != nullptr && level <= MATIO_LOG_LEVEL_WARNING && matio_complaints->empty()) {
    *matio_complaints = matio_message;
  }
}
void install_matio_log() {
  static std::once_flag once;
  std::call_once(once, [] { matio().LogInitFunc("railcosim", capture_matio_log); });
}

struct VarFree {
  void operator()(matvar_t* v) const { matio().VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarFree>;

// UTF-8 -> UTF-16 code units (MATLAB's char). Invalid bytes become U+FFFD.
std::u16string utf16(const std::string& s) {
  std::u16string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    char32_t c = 0xFFFD;
    std::size_t n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    if (n == 1) {
      c = b;
    } else if (n > 1 && i + n <= s.size()) {
      c = b & (0x7F >> n);
      for (std::size_t k = 1; k < n; ++k) {
        const auto t = static_cast<unsigned char>(s[i + k]);
        if ((t >> 6) != 0x2) {
          c = 0xFFFD;
          n = k;
          break;
        }
        c = (c << 6) | (t & 0x3F);
      }
    } else {
      n = 1;
    }
    i += n;
    if (c >= 0x10000) {
      c -= 0x10000;
      out.push_back(static_cast<char16_t>(0xD800 + (c >> 10)));
      out.push_back(static_cast<char16_t>(0xDC00 + (c & 0x3FF)));
    } else {
      out.push_back(static_cast<char16_t>(c));
    }
  }
  return out;
}

matvar_t* check(matvar_t* v, const char* what) {
  if (!v) throw std::runtime_error(std::string("matio could not create ") + what);
  return v;
}

// rows x width char matrix (column-major), each string padded with spaces. Data copied.
Var char_matrix(const std::vector<std::u16string>& rows) {
  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.size());
  std::vector<char16_t> data(rows.size() * width, u' ');
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < rows[r].size(); ++c) data[c * rows.size() + r] = rows[r][c];
  }
  size_t dims[2] = {rows.size(), width};
  if (rows.empty() || width == 0) dims[0] = dims[1] = 0;
  return Var(check(matio().VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT16, 2, dims, data.empty() ? nullptr : data.data(), 0),
                   "a char array"));
}

Var empty_double() {
  size_t dims[2] = {0, 0};
  return Var(check(matio().VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, nullptr, 0), "[]"));
}

Var doubles(const std::vector<double>& v, bool column) {
  size_t dims[2] = {column ? v.size() : 1, column ? 1 : v.size()};
  if (v.empty()) return empty_double();
  return Var(check(matio().VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(v.data()), 0),
                   "a double array"));
}

// A struct with `names` fields, 1x1; takes ownership of `values` (same order).
Var make_struct(const char* name, const std::vector<std::string>& names, std::vector<Var> values) {
  std::vector<const char*> fields;
  for (const auto& n : names) fields.push_back(n.c_str());
  fields.push_back(nullptr);
  size_t dims[2] = {1, 1};
  Var s(check(matio().VarCreateStruct2(name, 2, dims, fields.data()), "a struct"));
  for (std::size_t i = 0; i < names.size(); ++i) {
    matio().VarSetStructFieldByIndex(s.get(), i, 0, values[i].release());  // the struct owns it now
  }
  return s;
}

constexpr double kExactInteger = 9007199254740992.0;  // 2^53

// `name`: of the top-level variable (an object), null for a field or cell.
Var from_json(const nlohmann::ordered_json& j, const char* name = nullptr) {
  using T = nlohmann::ordered_json::value_t;
  size_t one[2] = {1, 1};
  switch (j.type()) {
    case T::object: {
      std::vector<std::string> names;
      std::vector<Var> values;
      std::set<std::string> seen;
      for (const auto& [key, value] : j.items()) {
        names.push_back(mat_field_name(key));
        if (!seen.insert(names.back()).second) {
          throw std::runtime_error("two summary.json keys map to the MATLAB name " + names.back());
        }
        values.push_back(from_json(value));
      }
      return make_struct(name, names, std::move(values));
    }
    case T::array: {
      if (j.empty()) return empty_double();
      bool numbers = true;
      for (const auto& e : j) {
        numbers = numbers && (e.is_number_float() || (e.is_number_integer() &&
                                                      std::fabs(e.get<double>()) <= kExactInteger));
      }
      if (numbers) {
        std::vector<double> v;
        for (const auto& e : j) v.push_back(e.get<double>());
        return doubles(v, false);
      }
      size_t dims[2] = {1, j.size()};
      Var cell(check(matio().VarCreate(nullptr, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0), "a cell array"));
      int i = 0;
      for (const auto& e : j) matio().VarSetCell(cell.get(), i++, from_json(e).release());
      return cell;
    }
    case T::string: return char_matrix({utf16(j.get<std::string>())});  // '' is 0x0
    case T::boolean: {
      std::uint8_t b = j.get<bool>() ? 1 : 0;
      return Var(check(matio().VarCreate(nullptr, MAT_C_UINT8, MAT_T_UINT8, 2, one, &b, MAT_F_LOGICAL), "a logical"));
    }
    case T::number_unsigned: {
      std::uint64_t u = j.get<std::uint64_t>();
      if (static_cast<double>(u) <= kExactInteger) return doubles({static_cast<double>(u)}, false);
      return Var(check(matio().VarCreate(nullptr, MAT_C_UINT64, MAT_T_UINT64, 2, one, &u, 0), "a uint64"));
    }
    case T::number_integer: {
      std::int64_t v = j.get<std::int64_t>();
      if (std::fabs(static_cast<double>(v)) <= kExactInteger) return doubles({static_cast<double>(v)}, false);
      return Var(check(matio().VarCreate(nullptr, MAT_C_INT64, MAT_T_INT64, 2, one, &v, 0), "an int64"));
    }
    case T::number_float: return doubles({j.get<double>()}, false);
    default: return empty_double();  // null (summary.json's non-finite numbers), discarded
  }
}

// The text columns of the run folder's CSV files; every other column is a number.
bool is_text_column(const std::string& file, const std::string& column) {
  if (file == "events.csv") return column == "event" || column == "detail";
  if (file == "packets.csv") return column == "kind" || column == "outcome" || column == "link";
  return false;
}

// One CSV file's columns, read record by record. make() returns the struct variable, whose fields
// point at this object's arrays (MAT_F_DONT_COPY_DATA: no second copy): keep it alive until the
// variable is written. Numbers: 8 bytes per field; text: the characters, then the padded matrix.
class CsvColumns {
 public:
  explicit CsvColumns(const fs::path& path) {
    CsvReader csv(path.string());
    const std::string file = path.filename().string();
    header_ = csv.header();
    columns_.resize(header_.size());
    for (std::size_t c = 0; c < header_.size(); ++c) columns_[c].text = is_text_column(file, header_[c]);
    while (csv.next()) {
      for (std::size_t c = 0; c < header_.size(); ++c) {
        Column& col = columns_[c];
        if (col.text) {
          col.chars += utf16(csv.field(c));
          col.ends.push_back(col.chars.size());
        } else {
          col.numbers.push_back(csv.number(c, /*allow_empty=*/true));
        }
      }
      ++rows_;
    }
    for (Column& col : columns_) {
      if (!col.text) continue;
      // rows x width, column-major, padded with spaces.
      std::size_t width = 0;
      for (std::size_t r = 0, begin = 0; r < rows_; begin = col.ends[r++]) width = std::max(width, col.ends[r] - begin);
      col.width = width;
      col.matrix.assign(rows_ * width, u' ');
      for (std::size_t r = 0, begin = 0; r < rows_; begin = col.ends[r++]) {
        for (std::size_t k = begin; k < col.ends[r]; ++k) col.matrix[(k - begin) * rows_ + r] = col.chars[k];
      }
      std::u16string().swap(col.chars);
      std::vector<std::size_t>().swap(col.ends);
    }
  }

  Var make(const char* var_name) {
    std::vector<std::string> names;
    std::vector<Var> values;
    for (std::size_t c = 0; c < header_.size(); ++c) {
      Column& col = columns_[c];
      names.push_back(mat_field_name(header_[c]));
      if (col.text) {
        // rows x 0 when every field is empty: a row per record, as the other columns have.
        size_t dims[2] = {rows_, col.width};
        values.push_back(Var(check(matio().VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT16, 2, dims,
                                                 col.matrix.empty() ? nullptr : col.matrix.data(), MAT_F_DONT_COPY_DATA),
                                   "a char column")));
      } else {
        // A column of a file with no rows is 0x1 (a column vector of no rows).
        size_t dims[2] = {rows_, 1};
        values.push_back(Var(check(matio().VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                                                 col.numbers.empty() ? nullptr : col.numbers.data(), MAT_F_DONT_COPY_DATA),
                                   "a column")));
      }
    }
    return make_struct(var_name, names, std::move(values));
  }

 private:
  struct Column {
    bool text = false;
    std::vector<double> numbers;
    std::u16string chars;           // text while reading: every field, concatenated
    std::vector<std::size_t> ends;  // end of each field in chars
    std::vector<char16_t> matrix;   // text after reading: rows x width
    std::size_t width = 0;
  };
  std::vector<std::string> header_;
  std::vector<Column> columns_;
  std::size_t rows_ = 0;
};

class MatFile {
 public:
  MatFile(const std::string& path, const std::string& header) : path_(path) {
    errno = 0;  // so that fail() names this call's error, if any
    mat_ = matio().CreateVer(path.c_str(), header.c_str(), MAT_FT_MAT5);
    if (!mat_) fail("cannot create");
  }
  ~MatFile() {
    if (mat_) matio().Close(mat_);
  }
  void write(matvar_t* v) {
    errno = 0;
    if (matio().VarWrite(mat_, v, MAT_COMPRESSION_ZLIB) != 0) fail("cannot write");
    ++written_;
  }
  void close() {
    errno = 0;
    const int rc = matio().Close(mat_);
    mat_ = nullptr;
    if (rc != 0) fail("cannot write");
  }
  int written() const { return written_; }
  [[noreturn]] void fail(const char* action) const {
    const int error = errno;
    std::string why = matio_message.empty() ? (error ? std::strerror(error) : "libmatio failed") : matio_message;
    throw WriteError(std::string(action) + " " + path_ + ": " + why);
  }

 private:
  std::string path_;
  mat_t* mat_ = nullptr;
  int written_ = 0;
};

// MAT v5's layout, walked by hand: after the 128-byte header, one tagged element per variable
// (miCOMPRESSED: type 15, then its size in bytes; the zlib stream follows, unpadded; miMATRIX,
// type 14, where libmatio has no zlib), ending exactly at the end of the file. matio does not
// check every write (its element sizes are filled in by a seek back, its stdio buffers flushed
// unchecked) nor, when reading, that an element ends inside the file: a file cut short by a full
// disk or a file size limit can still open, list its variables and even read them, matio only
// logging the damage. Returns what is wrong, or "".
std::string layout_problem(const std::string& path, int variables) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return std::strerror(errno);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, std::fclose);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return ec.message();
  char header[128];
  if (std::fread(header, 1, sizeof header, f) != sizeof header) return "shorter than its 128-byte header";
  // Written on this machine: its tags are in this machine's byte order, whichever it is.
  if (!(header[126] == 'I' && header[127] == 'M') && !(header[126] == 'M' && header[127] == 'I')) {
    return "not a MAT v5 file (no byte-order mark)";
  }
  std::uintmax_t at = sizeof header;
  int elements = 0;
  while (at < size) {
    std::uint32_t tag[2];
    if (size - at < sizeof tag || std::fseek(f, static_cast<long>(at), SEEK_SET) != 0 ||
        std::fread(tag, 1, sizeof tag, f) != sizeof tag) {
      return "a variable's tag is cut off at byte " + std::to_string(at);
    }
    // miCOMPRESSED (15): the zlib stream, unpadded; miMATRIX (14, a libmatio without zlib): padded
    // to 8 bytes.
    const bool compressed = tag[0] == 15, matrix = tag[0] == 14;
    if ((!compressed && !matrix) || tag[1] == 0) {
      return "variable " + std::to_string(elements + 1) + " at byte " + std::to_string(at) +
             " is not a non-empty variable (type " + std::to_string(tag[0]) + ", " + std::to_string(tag[1]) + " bytes)";
    }
    const std::uintmax_t bytes = matrix ? (std::uintmax_t{tag[1]} + 7) / 8 * 8 : tag[1];
    if (bytes > size - at - sizeof tag) {
      return "variable " + std::to_string(elements + 1) + " ends past the end of the file (" + std::to_string(size) + " bytes)";
    }
    at += sizeof tag + bytes;
    ++elements;
  }
  if (elements != variables) {
    return std::to_string(elements) + " of " + std::to_string(variables) + " variables read back";
  }
  return "";
}

// Reads the file back: its layout (above), then every variable in full (inflated), so that a
// write that failed without telling shows here.
void verify(const std::string& path, int variables) {
  if (const std::string problem = layout_problem(path, variables); !problem.empty()) {
    throw WriteError("cannot write " + path + ": it does not read back whole (a write failed that libmatio did not report): " + problem);
  }
  std::string complaint;
  matio_complaints = &complaint;
  struct Reset {
    ~Reset() { matio_complaints = nullptr; }
  } reset;
  mat_t* mat = matio().Open(path.c_str(), MAT_ACC_RDONLY);
  if (!mat) throw WriteError("cannot write " + path + ": it cannot be read back");
  int n = 0;
  while (matvar_t* v = matio().VarReadNext(mat)) {
    matio().VarFree(v);
    ++n;
  }
  matio().Close(mat);
  if (!complaint.empty()) throw WriteError("cannot write " + path + ": it does not read back whole (a write failed that libmatio did not report): " + complaint);
  if (n != variables) {
    throw WriteError("cannot write " + path + ": " + std::to_string(n) + " of " + std::to_string(variables) +
                     " variables read back");
  }
}

}  // namespace

std::string mat_field_name(const std::string& key) {
  std::string out;
  for (char c : key) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    out.push_back(ok ? c : '_');
  }
  if (out.empty() || !((out[0] >= 'a' && out[0] <= 'z') || (out[0] >= 'A' && out[0] <= 'Z'))) out = "x" + out;
  if (out.size() > 63) out.resize(63);
  return out;
}

void write_results_mat(const std::string& dir_text, const nlohmann::ordered_json& summary) {
  install_matio_log();
  matio_message.clear();
  const fs::path dir(dir_text);
  const std::string path = (dir / "results.mat").string();
  const std::string tmp = path + ".tmp";
  // The 116-byte text header without matio's default creation date: same run, same bytes.
  const std::string header =
      std::string("MATLAB 5.0 MAT-file, Created by: railcosim ") + railcosim_version() + " (docs/outputs.md)";
  try {
    {
      MatFile mat(tmp, header.substr(0, 116));
      if (!summary.is_object()) throw std::logic_error("write_results_mat: the summary is not an object");
      mat.write(from_json(summary, "summary").get());
      for (const auto& [file, var] : {std::pair{"timeseries.csv", "timeseries"}, std::pair{"events.csv", "events"},
                                      std::pair{"packets.csv", "packets"}}) {
        if (!fs::exists(dir / file)) continue;
        CsvColumns columns(dir / file);
        Var s = columns.make(var);
        mat.write(s.get());
      }
      const int variables = mat.written();
      mat.close();
      verify(tmp, variables);
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw WriteError("cannot rename " + tmp + " to " + path + ": " + ec.message());
  } catch (const WriteError&) {
    std::remove(tmp.c_str());
    throw;
  } catch (const std::exception& e) {  // matio could not build a variable, a CSV could not be read back
    std::remove(tmp.c_str());
    throw WriteError("cannot write " + path + ": " + e.what());
  }
}

}  // namespace railcosim::outputs
