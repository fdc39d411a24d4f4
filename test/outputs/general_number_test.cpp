// outputs::to_chars_general must print exactly what std::to_chars (general, precision) prints:
// its fast path is checked against it on millions of numbers of every magnitude and sign, and on
// the cases where a fast path goes wrong first (halves, neighbours of powers of ten, roundings
// that carry to the next power, the ends of the fixed-notation range).
#include "outputs/general_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace railcosim::outputs {
namespace {

std::string expected(double v, int precision) {
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
  return std::string(buf, r.ptr);
}

std::string ours(double v, int precision) {
  char buf[400];
  const auto r = to_chars_general(buf, buf + sizeof buf, v, precision);
  EXPECT_EQ(r.ec, std::errc{});
  return std::string(buf, r.ptr);
}

TEST(GeneralNumber, RandomNumbersOfEveryMagnitudeAndPrecisionPrintAsToChars) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> mantissa(1.0, 10.0);
  std::uniform_int_distribution<int> exponent(-7, 17);
  std::uniform_int_distribution<int> precision(1, 17);
  for (int i = 0; i < 2'000'000; ++i) {
    const int p = i % 2 ? 6 : precision(rng);  // half at the report's 6 digits
    double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    if (i % 3 == 0) v = -v;
    ASSERT_EQ(ours(v, p), expected(v, p)) << "v = " << v << " (" << std::hexfloat << v << "), precision " << p;
  }
}

TEST(GeneralNumber, HalvesPowersOfTenAndTheirNeighboursPrintAsToChars) {
  std::vector<double> values{0.0, -0.0, 0.5, 1.5, 2.5, 0.25, 0.125, 1e-4, 9.99995e-5, 1e6, 999999.5, 999999.4999,
                             99999.95, 9.9999995, 0.00099999995, 123456.5, 1234565.0, 12345.65, 0.1234565,
                             std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()};
  for (int k = -6; k <= 17; ++k) {
    const double t = std::pow(10.0, k);
    for (double base : {t, 5 * t, 2.5 * t, 9.5 * t, 0.5 * t}) {
      double v = base;
      for (int step = 0; step < 4; ++step) v = std::nextafter(v, 0.0);
      for (int step = 0; step < 9; ++step, v = std::nextafter(v, INFINITY)) values.push_back(v);
    }
  }
  // Halves at the 6th significant digit, exactly representable: n + 0.5 for n of 5 or 6 digits.
  for (double n : {10000.0, 12344.0, 99999.0, 100000.0, 123455.0, 999998.0}) values.push_back(n + 0.5);
  for (double v : values) {
    for (int p = 1; p <= 17; ++p) {
      ASSERT_EQ(ours(v, p), expected(v, p)) << "v = " << std::hexfloat << v << ", precision " << p;
      ASSERT_EQ(ours(-v, p), expected(-v, p)) << "v = " << std::hexfloat << -v << ", precision " << p;
    }
  }
}

TEST(GeneralNumber, ATooSmallBufferIsLeftToToChars) {
  char buf[8];
  const auto r = to_chars_general(buf, buf + sizeof buf, 123.456, 6);
  EXPECT_EQ(std::string(buf, r.ptr), "123.456");
  char tiny[3];
  EXPECT_EQ(to_chars_general(tiny, tiny + sizeof tiny, 123.456, 6).ec, std::errc::value_too_large);
}

}  // namespace
}  // namespace railcosim::outputs
