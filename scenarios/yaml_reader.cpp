#include "scenarios/yaml_reader.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace railcosim::scenarios {
namespace {

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string with_unit(const std::string& what, std::string_view unit) {
  if (unit.empty()) return what;
  return what + " (" + std::string(unit) + ")";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = up;
    }
  }
  return row[b.size()];
}

bool is_yaml_special_float(const std::string& s) {
  static const char* const kSpecial[] = {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF",
                                         "+.inf", "+.Inf", "+.INF", "-.inf", "-.Inf", "-.INF"};
  return std::any_of(std::begin(kSpecial), std::end(kSpecial), [&](const char* k) { return s == k; });
}

const YamlNode& scalar_or_fail(const YamlNode& node, const std::string& path, const std::string& expected) {
  if (node.kind != YamlNode::Kind::scalar) {
    fail(node.mark, path + " is " + to_string(node.kind), expected);
  }
  return node;
}

}  // namespace

void fail(const SourceMark& at, const std::string& problem, const std::string& expected) {
  throw ValidationError(at, problem, expected);
}

std::string range_text(const Range& range) {
  const auto [lo, hi, lo_open, hi_open] = range;
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("a number in ") + (lo_open ? "(" : "[") + number_text(lo) + ", " +
           number_text(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string("a number ") + (lo_open ? "> " : ">= ") + number_text(lo);
  if (has_hi) return std::string("a number ") + (hi_open ? "< " : "<= ") + number_text(hi);
  return "a finite number";
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(1, std::min(word.size(), best.size()) / 3);
  return best_distance <= limit ? best : std::string();
}

std::string join(const std::vector<std::string>& words, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += separator;
    out += words[i];
  }
  return out;
}

namespace {

enum class NumberText { number, not_a_number, not_finite, too_small, too_large };

// Whether a number that from_chars found out of range underflows (rounds to 0) rather than
// overflows: the power of ten of its first non-zero digit, exponent included, is negative (out of
// range is below ~2.5e-324 or above ~1.8e308 in magnitude, so the sign decides).
bool underflows(std::string_view s) {
  long long power = 0;  // of the first non-zero digit of the digits before the exponent
  bool found = false, point = false;
  std::size_t i = s.starts_with('-') ? 1 : 0;
  for (; i < s.size() && s[i] != 'e' && s[i] != 'E'; ++i) {
    if (s[i] == '.') {
      point = true;
    } else if (!found && s[i] != '0') {
      found = true;
      power = point ? power - 1 : 0;
    } else if (found) {
      if (!point) ++power;
    } else if (point) {
      --power;  // a zero between the point and the first non-zero digit
    }
  }
  long long exponent = 0;
  const bool negative = i + 1 < s.size() && s[i + 1] == '-';
  for (std::size_t j = i + 1; j < s.size(); ++j) {
    if (s[j] >= '0' && s[j] <= '9') exponent = std::min(exponent * 10 + (s[j] - '0'), 1'000'000'000'000LL);
  }
  return power + (negative ? -exponent : exponent) < 0;
}

// The number grammar of read_number, in one place (scalar_number shares it).
NumberText parse_number_text(const YamlNode& node, double& value) {
  const std::string& s = node.scalar;
  if (is_yaml_special_float(s) || s == "nan" || s == "NaN" || s == "inf" || s == "-inf" ||
      s == "infinity") {
    return NumberText::not_finite;
  }
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (s.empty() || node.quoted || ptr != end ||
      (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    return NumberText::not_a_number;
  }
  if (ec == std::errc::result_out_of_range) return underflows(s) ? NumberText::too_small : NumberText::too_large;
  if (!std::isfinite(value)) return NumberText::not_finite;
  return NumberText::number;
}

}  // namespace

double read_number(const YamlNode& node, const std::string& path, Range range, std::string_view unit) {
  const std::string expected = "expected " + with_unit(range_text(range), unit);
  scalar_or_fail(node, path, expected);
  const std::string& s = node.scalar;
  double value = 0.0;
  switch (parse_number_text(node, value)) {
    case NumberText::not_finite: fail(node.mark, path + " = " + s + " is not a finite number", expected);
    case NumberText::too_small:
      fail(node.mark, path + " = " + s + " is too small in magnitude: it rounds to 0 in double precision", expected);
    case NumberText::too_large:
      fail(node.mark, path + " = " + s + " is too large in magnitude: it rounds to infinity in double precision", expected);
    case NumberText::not_a_number: fail(node.mark, path + " = '" + s + "' is not a number", expected);
    case NumberText::number: break;
  }
  if (!range.contains(value)) fail(node.mark, path + " = " + s + " is out of range", expected);
  return value;
}

std::optional<double> scalar_number(const YamlNode& node) {
  double value = 0.0;
  if (node.kind != YamlNode::Kind::scalar || parse_number_text(node, value) != NumberText::number) return std::nullopt;
  return value;
}

std::int64_t read_integer(const YamlNode& node, const std::string& path, std::int64_t lo, std::int64_t hi) {
  const std::string expected =
      "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  scalar_or_fail(node, path, expected);
  const std::string& s = node.scalar;
  std::int64_t value = 0;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || node.quoted || ptr != s.data() + s.size() || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    fail(node.mark, path + " = '" + s + "' is not an integer", expected);
  }
  // Digits past 64 bits are an integer too, out of the range (it said "not an integer").
  if (ec == std::errc::result_out_of_range || value < lo || value > hi) {
    fail(node.mark, path + " = " + s + " is out of range", expected);
  }
  return value;
}

bool read_bool(const YamlNode& node, const std::string& path) {
  const std::string expected = "expected true or false";
  scalar_or_fail(node, path, expected);
  if (!node.quoted && node.scalar == "true") return true;
  if (!node.quoted && node.scalar == "false") return false;
  fail(node.mark, path + " = '" + node.scalar + "' is not a boolean", expected);
}

std::string read_string(const YamlNode& node, const std::string& path) {
  scalar_or_fail(node, path, "expected text");
  return node.scalar;
}

std::string read_choice(const YamlNode& node, const std::string& path, const std::vector<std::string>& choices) {
  const std::string expected = "expected one of: " + join(choices);
  scalar_or_fail(node, path, expected);
  if (std::find(choices.begin(), choices.end(), node.scalar) != choices.end()) return node.scalar;
  const std::string hint = did_you_mean(node.scalar, choices);
  if (!hint.empty()) {
    fail(node.mark, path + " = '" + node.scalar + "' is not known", "did you mean '" + hint + "'?");
  }
  fail(node.mark, path + " = '" + node.scalar + "' is not known", expected);
}

const std::vector<YamlNode>& read_list(const YamlNode& node, const std::string& path) {
  if (node.kind != YamlNode::Kind::sequence) {
    fail(node.mark, path + " is " + to_string(node.kind), "expected a list");
  }
  return node.items;
}

std::vector<double> read_numbers(const YamlNode& node, const std::string& path, std::size_t size,
                                 Range range, std::string_view unit) {
  const std::string what = size == 0 ? "a non-empty list of numbers"
                                     : "a list of " + std::to_string(size) + " numbers";
  if (node.kind != YamlNode::Kind::sequence) {
    fail(node.mark, path + " is " + to_string(node.kind), "expected " + with_unit(what, unit));
  }
  if ((size != 0 && node.items.size() != size) || node.items.empty()) {
    fail(node.mark, path + " has " + std::to_string(node.items.size()) + " entries",
         "expected " + with_unit(what, unit));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.items.size(); ++i) {
    out.push_back(read_number(node.items[i], path + "[" + std::to_string(i) + "]", range, unit));
  }
  return out;
}

std::vector<std::vector<double>> read_matrix(const YamlNode& node, const std::string& path,
                                             std::size_t rows, std::size_t cols) {
  const std::string what = "expected a " + std::to_string(rows) + "x" + std::to_string(cols) +
                           " matrix as a list of " + std::to_string(rows) + " rows";
  if (node.kind != YamlNode::Kind::sequence) fail(node.mark, path + " is " + to_string(node.kind), what);
  if (node.items.size() != rows) {
    fail(node.mark, path + " has " + std::to_string(node.items.size()) + " rows", what);
  }
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < rows; ++i) {
    out.push_back(read_numbers(node.items[i], path + "[" + std::to_string(i) + "]", cols, Range::any()));
  }
  return out;
}

Fields::Fields(const YamlNode& node, std::string path, std::vector<std::string> allowed)
    : node_(node), path_(std::move(path)) {
  const std::string where = path_.empty() ? std::string("at the top level") : "in " + path_;
  if (node.kind != YamlNode::Kind::map) {
    fail(node.mark, (path_.empty() ? std::string("the scenario") : path_) + " is " + to_string(node.kind),
         "expected a mapping with keys: " + join(allowed));
  }
  for (std::size_t i = 0; i < node.keys.size(); ++i) {
    const std::string& key = node.keys[i];
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string hint = did_you_mean(key, allowed);
    if (!hint.empty()) fail(node.key_marks[i], "unknown key '" + key + "' " + where, "did you mean '" + hint + "'?");
    fail(node.key_marks[i], "unknown key '" + key + "' " + where, "expected one of: " + join(allowed));
  }
}

std::string Fields::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const SourceMark& Fields::key_mark(std::string_view key) const {
  for (std::size_t i = 0; i < node_.keys.size(); ++i) {
    if (node_.keys[i] == key) return node_.key_marks[i];
  }
  return node_.mark;
}

const YamlNode& Fields::require(std::string_view key, const std::string& expected) const {
  if (const YamlNode* v = node_.find(key)) return *v;
  fail(node_.mark,
       "missing required key '" + std::string(key) + "' " +
           (path_.empty() ? std::string("at the top level") : "in " + path_),
       "expected " + expected);
}

double Fields::number(std::string_view key, Range range, std::string_view unit, double fallback) const {
  const YamlNode* v = get(key);
  return v ? read_number(*v, path_of(key), range, unit) : fallback;
}

double Fields::required_number(std::string_view key, Range range, std::string_view unit) const {
  return read_number(require(key, with_unit(range_text(range), unit)), path_of(key), range, unit);
}

std::int64_t Fields::integer(std::string_view key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) const {
  const YamlNode* v = get(key);
  return v ? read_integer(*v, path_of(key), lo, hi) : fallback;
}

bool Fields::boolean(std::string_view key, bool fallback) const {
  const YamlNode* v = get(key);
  return v ? read_bool(*v, path_of(key)) : fallback;
}

std::string Fields::choice(std::string_view key, const std::vector<std::string>& choices, std::string fallback) const {
  const YamlNode* v = get(key);
  return v ? read_choice(*v, path_of(key), choices) : fallback;
}

std::string Fields::string(std::string_view key, std::string fallback) const {
  const YamlNode* v = get(key);
  return v ? read_string(*v, path_of(key)) : fallback;
}

}  // namespace railcosim::scenarios
