#pragma once
// Simulated time: a signed 64-bit count of nanoseconds. Integer so that nothing accumulates
// floating-point error (ns-3's Time and OMNeT++'s simtime_t make the same choice); double seconds
// appear only at the explicit conversions below, inside numerical code. Range: about +-292 years.
#include <compare>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

namespace railcosim::core {

class Time {
 public:
  constexpr Time() = default;
  static constexpr Time from_ns(std::int64_t ns) { return Time(ns); }
  // Rounds to the nearest nanosecond. Throws std::invalid_argument for NaN, infinity or a value
  // outside the representable range.
  static Time from_seconds(double seconds);
  static constexpr Time zero() { return Time(0); }
  static constexpr Time max() { return Time(std::numeric_limits<std::int64_t>::max()); }

  constexpr std::int64_t ns() const { return ns_; }
  // Correctly rounded: one division by the exact 1e9 (ns * 1e-9 would round twice).
  constexpr double seconds() const { return static_cast<double>(ns_) / 1e9; }
  // Exact decimal seconds, e.g. "12.5" or "0.000000001": for logs and CSV files.
  std::string to_string() const;
  // The same text written at `out` (room for kMaxChars), returning its end: for the CSV writers,
  // which print some 10^5 times per run and need no string of their own.
  static constexpr std::size_t kMaxChars = 24;  // the longest, "-9223372036.854775808", has 21
  char* format(char* out) const;
  // The double nearest to to_string()'s decimal, i.e. what a reader of a CSV file gets back
  // (std::strtod of the text), without the text: seconds() wherever that is exact (see time.cpp).
  double decimal_seconds() const;

  constexpr auto operator<=>(const Time&) const = default;
  constexpr Time operator+(Time o) const { return Time(ns_ + o.ns_); }
  constexpr Time operator-(Time o) const { return Time(ns_ - o.ns_); }
  constexpr Time& operator+=(Time o) { ns_ += o.ns_; return *this; }
  constexpr Time& operator-=(Time o) { ns_ -= o.ns_; return *this; }
  // Throws std::overflow_error instead of wrapping (a grid index far beyond the range of Time).
  constexpr Time operator*(std::int64_t k) const {
    std::int64_t r = 0;
    if (__builtin_mul_overflow(ns_, k, &r)) throw_overflow();
    return Time(r);
  }
  constexpr std::int64_t operator/(Time o) const { return ns_ / o.ns_; }  // whole periods
  constexpr Time operator%(Time o) const { return Time(ns_ % o.ns_); }

 private:
  constexpr explicit Time(std::int64_t ns) : ns_(ns) {}
  [[noreturn]] static void throw_overflow();
  std::int64_t ns_ = 0;
};

constexpr Time nanoseconds(std::int64_t n) { return Time::from_ns(n); }
constexpr Time microseconds(std::int64_t n) { return Time::from_ns(n * 1'000); }
constexpr Time milliseconds(std::int64_t n) { return Time::from_ns(n * 1'000'000); }
constexpr Time whole_seconds(std::int64_t n) { return Time::from_ns(n * 1'000'000'000); }

}  // namespace railcosim::core
