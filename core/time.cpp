#include "core/time.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace railcosim::core {

Time Time::from_seconds(double seconds) {
  if (!std::isfinite(seconds)) {
    throw std::invalid_argument("Time::from_seconds: time must be a finite number of seconds");
  }
  const double ns = std::nearbyint(seconds * 1e9);
  // 9.2e18 ns is the int64 limit; reject anything that would not round-trip.
  if (ns >= 9.2e18 || ns <= -9.2e18) {
    throw std::invalid_argument("Time::from_seconds: " + std::to_string(seconds) +
                                " s is outside the representable range (about +-292 years)");
  }
  return Time(static_cast<std::int64_t>(ns));
}

void Time::throw_overflow() {
  throw std::overflow_error("Time: a product overflows the range of simulated time (+-292 years)");
}

char* Time::format(char* out) const {
  // Work on the magnitude as unsigned, so that INT64_MIN has one too.
  const std::uint64_t v = ns_ < 0 ? 0 - static_cast<std::uint64_t>(ns_) : static_cast<std::uint64_t>(ns_);
  char* p = out;
  if (ns_ < 0) *p++ = '-';
  p = std::to_chars(p, out + kMaxChars, v / 1'000'000'000).ptr;
  std::uint64_t frac = v % 1'000'000'000;
  if (frac != 0) {
    char digits[9];
    for (int i = 8; i >= 0; --i) {
      digits[i] = static_cast<char>('0' + frac % 10);
      frac /= 10;
    }
    int len = 9;
    while (digits[len - 1] == '0') --len;
    *p++ = '.';
    for (int i = 0; i < len; ++i) *p++ = digits[i];
  }
  return p;
}

std::string Time::to_string() const {
  char buf[kMaxChars];
  return std::string(buf, format(buf));
}

double Time::decimal_seconds() const {
  // Up to 2^53 ns (about 104 days) double(ns_) is exact, and IEEE 754 division is correctly
  // rounded (to nearest, ties to even): ns_ / 1e9, with the exact 1e9, is the double nearest to
  // the exact quotient ns_ / 10^9 — which is the number to_string() writes, and strtod too
  // rounds that number correctly to nearest, ties to even. Both are one and the same rounding
  // of one and the same rational, hence the same double (signs included: both roundings are
  // symmetric, and 0 is +0 either way). Beyond 2^53 double(ns_) itself rounds, so the text is
  // parsed.
  constexpr std::int64_t kExact = std::int64_t{1} << 53;
  if (ns_ >= -kExact && ns_ <= kExact) return seconds();
  char buf[kMaxChars + 1];
  *format(buf) = '\0';
  return std::strtod(buf, nullptr);
}

}  // namespace railcosim::core
