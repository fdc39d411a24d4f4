#include "outputs/general_number.h"

#include <cmath>
#include <cstdint>

namespace railcosim::outputs {
namespace {

// 10^k for k in [0, 22]: exact doubles.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

std::to_chars_result exact(char* first, char* last, double v, int precision) {
  return std::to_chars(first, last, v, std::chars_format::general, precision);
}

}  // namespace

std::to_chars_result to_chars_general(char* first, char* last, double v, int precision) {
  if (precision < 1 || precision > 15 || last - first < 32 + precision) return exact(first, last, v, precision);
  const double a = std::fabs(v);
  // %.Pg prints fixed notation for a decimal exponent X in [-4, P); the fast path takes
  // [1e-4, 10^P) and finds X by comparing with powers of ten: exactly, since 10^0 .. 10^22 are
  // doubles and the doubles nearest 10^-1 .. 10^-4 lie above the real powers (so a double below
  // one of them is below the real power too).
  if (!(a >= 1e-4) || !(a < kPow10[precision])) return exact(first, last, v, precision);
  int x = a >= 1e-1 ? -1 : a >= 1e-2 ? -2 : a >= 1e-3 ? -3 : -4;
  if (a >= 1.0) {
    x = 0;
    while (x + 1 < precision && a >= kPow10[x + 1]) ++x;
  }
  // a * 10^(P - 1 - X), whose integer part has P digits: the scale is an exact power of ten (at
  // most 10^18), so the product is the exact one rounded once, within 2^-53 of it relative. Its
  // fraction decides the rounding unless that error could carry it across a half (then the
  // exact path; round-half-even included); across an integer it changes nothing: the exact
  // value rounds to the same integer as the product.
  const int shift = precision - 1 - x;
  const double scaled = a * kPow10[shift];
  const double whole = std::floor(scaled);
  const double fraction = scaled - whole;  // exact: scaled < 2^53
  if (std::fabs(fraction - 0.5) <= scaled * 0x1p-51) return exact(first, last, v, precision);
  std::uint64_t digits = static_cast<std::uint64_t>(whole) + (fraction > 0.5 ? 1 : 0);
  const auto low = static_cast<std::uint64_t>(kPow10[precision - 1]);
  const auto high = static_cast<std::uint64_t>(kPow10[precision]);
  if (digits < low || digits >= high) return exact(first, last, v, precision);
  // The P digits, most significant first.
  char d[16];
  for (int i = precision - 1; i >= 0; --i) {
    d[i] = static_cast<char>('0' + digits % 10);
    digits /= 10;
  }
  int used = precision;  // trailing zeros after the point are dropped (%g without '#')
  const int integer_digits = x >= 0 ? x + 1 : 0;
  while (used > integer_digits && d[used - 1] == '0') --used;
  char* p = first;
  if (std::signbit(v)) *p++ = '-';
  if (x >= 0) {
    for (int i = 0; i < integer_digits; ++i) *p++ = d[i];
    if (used > integer_digits) {
      *p++ = '.';
      for (int i = integer_digits; i < used; ++i) *p++ = d[i];
    }
  } else {
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -x - 1; ++i) *p++ = '0';
    for (int i = 0; i < used; ++i) *p++ = d[i];
  }
  return {p, std::errc{}};
}

}  // namespace railcosim::outputs
