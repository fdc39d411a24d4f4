#pragma once
// Strict, typed reading of a YamlNode tree. Every failure is a ValidationError at the position of
// the offending key or value: unknown keys (with a "did you mean" hint), missing required keys,
// wrong types, non-finite or out-of-range numbers, values outside a fixed set.
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/parameter.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::scenarios {

// An allowed interval of numbers (the declarations' core::ParamRange).
using Range = core::ParamRange;
// Describes a range in messages: "a number > 0", "a number in [0, 1]", "a finite number".
std::string range_text(const Range& range);

// The closest of `candidates` to `word` if it is close enough to be a typo, else empty.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);
// "a, b, c"
std::string join(const std::vector<std::string>& words, std::string_view separator = ", ");

// Reads the scalar/list value of one node. `path` names it in messages (e.g. "simulation.duration");
// `unit` (e.g. "s") is appended to the expectation.
double read_number(const YamlNode& node, const std::string& path, Range range,
                   std::string_view unit = "");
std::int64_t read_integer(const YamlNode& node, const std::string& path, std::int64_t lo,
                          std::int64_t hi);
// The finite number a plain scalar is, by read_number's rules (any range), or nullopt where
// read_number would say "not a number", "not a finite number" or "too small/large in magnitude"
// (a quoted or !!str scalar, a word, nan, inf, 1e-400, 1e400, a list). Campaigns store a swept
// value so (docs/campaigns.md).
std::optional<double> scalar_number(const YamlNode& node);
bool read_bool(const YamlNode& node, const std::string& path);
std::string read_string(const YamlNode& node, const std::string& path);
// One of `choices` (with a did-you-mean hint otherwise).
std::string read_choice(const YamlNode& node, const std::string& path,
                        const std::vector<std::string>& choices);
// A list of numbers; `size` 0 means any non-zero length.
std::vector<double> read_numbers(const YamlNode& node, const std::string& path, std::size_t size,
                                 Range range, std::string_view unit = "");
// A rows x cols matrix given as a list of rows.
std::vector<std::vector<double>> read_matrix(const YamlNode& node, const std::string& path,
                                             std::size_t rows, std::size_t cols);
const std::vector<YamlNode>& read_list(const YamlNode& node, const std::string& path);

[[noreturn]] void fail(const SourceMark& at, const std::string& problem, const std::string& expected);

// One mapping, read strictly: the constructor rejects any key that is not in `allowed`.
class Fields {
 public:
  Fields(const YamlNode& node, std::string path, std::vector<std::string> allowed);

  const YamlNode& node() const { return node_; }
  const std::string& path() const { return path_; }
  std::string path_of(std::string_view key) const;
  bool has(std::string_view key) const { return node_.find(key) != nullptr; }
  const YamlNode* get(std::string_view key) const { return node_.find(key); }
  // Throws "missing required key" (at the mapping) when absent; `expected` describes the value.
  const YamlNode& require(std::string_view key, const std::string& expected) const;
  const SourceMark& key_mark(std::string_view key) const;

  double number(std::string_view key, Range range, std::string_view unit, double fallback) const;
  double required_number(std::string_view key, Range range, std::string_view unit) const;
  std::int64_t integer(std::string_view key, std::int64_t lo, std::int64_t hi, std::int64_t fallback) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string choice(std::string_view key, const std::vector<std::string>& choices,
                     std::string fallback) const;
  std::string string(std::string_view key, std::string fallback) const;

 private:
  const YamlNode& node_;
  std::string path_;
};

}  // namespace railcosim::scenarios
