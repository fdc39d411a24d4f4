// trains::all_finite (the fleet's per-instant state check): false as soon as one value is NaN or
// ±infinity, wherever it is, for every length the packed loop and its tails see; true for
// finite values of every kind, the largest, the smallest subnormal and -0 included.
#include "trains/all_finite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace railcosim::trains {
namespace {

TEST(AllFinite, EveryNonFiniteValueAtEveryPositionOfEveryLengthIsFound) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  const double finite[] = {0.0, -0.0, 1.5, -3e300, std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::min()};
  for (std::size_t n = 0; n <= 21; ++n) {
    std::vector<double> z(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = finite[i % std::size(finite)];
    EXPECT_TRUE(all_finite(z.data(), n)) << "n = " << n;
    for (std::size_t at = 0; at < n; ++at) {
      for (double b : bad) {
        std::vector<double> w = z;
        w[at] = b;
        EXPECT_FALSE(all_finite(w.data(), n)) << "n = " << n << ", " << b << " at " << at;
      }
    }
  }
}

TEST(AllFinite, ValuesWhoseSumOverflowsAreStillFinite) {
  // x * 0 is summed, not x: a sum of the values themselves would overflow to infinity here.
  const double big = std::numeric_limits<double>::max();
  const std::vector<double> z{big, big, big, big, big, big, big};
  EXPECT_TRUE(all_finite(z.data(), z.size()));
}

}  // namespace
}  // namespace railcosim::trains
