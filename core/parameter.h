#pragma once
// One declaration per model parameter, beside the model that owns it (ns-3's AddAttribute, Drake's
// Serialize/DRAKE_NVP). A model's declaration file (e.g. trains/amets_parameters.h) lists its
// fields once:
//
//   template <class Archive> void describe(Archive& a, AmetsParams& p) {
//     a(kRhoMin, p.rho_min);  // ParamInfo: key, unit, range, one-line help
//     ...
//   }
//
// and every consumer is an Archive: the scenario reader (scenarios/), the documentation generator
// (`railcosim params --markdown`, docs/scenarios.md), the defaults check in the tests. The default
// of a parameter is the value of the field in a default-constructed struct: never written twice.
// Nothing here knows about YAML.
//
// THE ARCHIVE CONCEPT. An Archive provides operator()(const ParamInfo&, T& field) for the field
// types the declarations use: double, bool, std::uint32_t, std::uint64_t, core::Time (seconds in
// files), std::vector<double>, std::string (one of info.choices), and for enums
// operator()(const ParamInfo&, E&, const std::array<Word<E>, N>&). A bool with two choices is a
// word pair {false word, true word}. Nested groups (a key whose value is a mapping) are
// group(key, [&](auto& sub) { describe(sub, p.member); }).
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

namespace railcosim::core {

// An allowed interval of numbers. Integers use the same interval (bounds are whole numbers).
struct ParamRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  constexpr bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  static constexpr ParamRange any() { return {}; }
  static constexpr ParamRange positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static constexpr ParamRange non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr ParamRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr ParamRange open_closed(double lo, double hi) { return {lo, hi, true, false}; }
  static constexpr ParamRange closed_open(double lo, double hi) { return {lo, hi, false, true}; }
  static constexpr ParamRange above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
};

struct ParamInfo {
  std::string_view key;   // the key in its section of a scenario file, e.g. "rho_max"
  std::string_view unit;  // unit of the value in the file ("s", "m/s^2"; "" = dimensionless)
  ParamRange range;       // allowed values (numbers, integers, each entry of a list)
  std::string_view help;  // one line: what it is and where it comes from
  // Words a text value may take (std::string fields, and bool fields as {false, true} words).
  std::span<const std::string_view> choices = {};
  double scale = 1.0;  // model value = file value * scale (t -> kg: 1000, kW -> W: 1000)
  bool required = false;
  // Set when the default is not a constant (e.g. "simulation.sampling_period"): docs show this.
  std::string_view default_note = {};
};

// One word of an enumerated parameter.
template <class E>
struct Word {
  std::string_view text;
  E value;
};

}  // namespace railcosim::core
