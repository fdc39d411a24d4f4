#pragma once
// Archives (core/parameter.h) that read declared parameters from a scenario file's tree:
//   KeysArchive  the keys a section declares, in order (the strict reader's allowed keys);
//   ReadArchive  reads each declared key that is present, with the declared range and unit, into
//                the field (absent: the field keeps its value, the default). Errors are the
//                ValidationErrors of scenarios/yaml_reader.h.
// read_declared() is the one call a section reader makes.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/parameter.h"
#include "core/time.h"
#include "scenarios/yaml_reader.h"

namespace railcosim::scenarios {

class KeysArchive {
 public:
  template <class T>
  void operator()(const core::ParamInfo& info, T&) { keys.emplace_back(info.key); }
  template <class T, class W>
  void operator()(const core::ParamInfo& info, T&, const W&) { keys.emplace_back(info.key); }
  template <class F>
  void group(std::string_view key, F&&) { keys.emplace_back(key); }

  std::vector<std::string> keys;
};

class ReadArchive {
 public:
  explicit ReadArchive(const Fields& fields) : f_(fields) {}

  void operator()(const core::ParamInfo& info, double& v) {
    v = info.required ? f_.required_number(info.key, info.range, info.unit) : f_.number(info.key, info.range, info.unit, v);
  }
  void operator()(const core::ParamInfo& info, std::optional<double>& v) {
    if (f_.has(info.key)) v = f_.number(info.key, info.range, info.unit, 0.0);
  }
  void operator()(const core::ParamInfo& info, std::uint64_t& v) { v = static_cast<std::uint64_t>(integer(info, static_cast<std::int64_t>(v))); }
  void operator()(const core::ParamInfo& info, std::uint32_t& v) { v = static_cast<std::uint32_t>(integer(info, v)); }
  void operator()(const core::ParamInfo& info, std::optional<std::uint32_t>& v) {
    if (f_.has(info.key)) v = static_cast<std::uint32_t>(integer(info, 0));
  }
  void operator()(const core::ParamInfo& info, bool& v) {
    if (info.choices.size() == 2) {  // a word pair {false, true}
      const std::string word = f_.choice(info.key, choices(info), std::string(info.choices[v ? 1 : 0]));
      v = word == info.choices[1];
    } else {
      v = f_.boolean(info.key, v);
    }
  }
  void operator()(const core::ParamInfo& info, std::string& v) {
    v = info.choices.empty() ? f_.string(info.key, v) : f_.choice(info.key, choices(info), v);
  }
  void operator()(const core::ParamInfo& info, std::vector<double>& v) {
    if (const YamlNode* node = f_.get(info.key)) v = read_numbers(*node, f_.path_of(info.key), 0, info.range, info.unit);
  }
  template <class F>
  void group(std::string_view key, F&& describe_members) {
    const YamlNode* node = f_.get(key);
    if (!node) return;
    KeysArchive keys;
    describe_members(keys);
    const Fields sub(*node, f_.path_of(key), keys.keys);
    ReadArchive inner(sub);
    describe_members(inner);
  }

 private:
  static std::vector<std::string> choices(const core::ParamInfo& info) {
    return {info.choices.begin(), info.choices.end()};
  }
  std::int64_t integer(const core::ParamInfo& info, std::int64_t fallback) const {
    constexpr auto kMax = std::numeric_limits<std::int64_t>::max();
    const auto lo = static_cast<std::int64_t>(info.range.lo > -9e18 ? info.range.lo : -kMax);
    const auto hi = info.range.hi < 9e18 ? static_cast<std::int64_t>(info.range.hi) : kMax;
    return f_.integer(info.key, lo, hi, fallback);
  }

  const Fields& f_;
};

// Reads the declared keys of `value` (describe(archive, value)) from the mapping `node`, which may
// also hold `extra` keys (structure the caller reads). Returns the checked mapping.
template <class T>
Fields read_declared(const YamlNode& node, std::string path, T& value, const std::vector<std::string>& extra = {}) {
  KeysArchive keys;
  describe(keys, value);
  keys.keys.insert(keys.keys.end(), extra.begin(), extra.end());
  Fields fields(node, std::move(path), keys.keys);
  ReadArchive read(fields);
  describe(read, value);
  return fields;
}

}  // namespace railcosim::scenarios
