// SparseRows (trains/follower_dynamics.h): the step product over the non-zeros must give the very
// bits of Eigen's dense product, which the golden outputs were made with.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "trains/follower_dynamics.h"

namespace railcosim::trains {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// A matrix with exact zeros (+0 and -0) in paired and unpaired row patterns, values over many
// magnitudes, and a vector with zeros of both signs.
Eigen::MatrixXd random_matrix(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-30, 30);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) a(i, j) = std::ldexp(u(rng), e(rng));
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if ((i * 7 + j * 3) % 5 < 2) {
        a(i, j) = (i + j) % 2 ? 0.0 : -0.0;
        if (i % 2 == 0 && i + 1 < n && i % 4 == 0) a(i + 1, j) = 0.0;  // a shared pattern
      }
    }
  }
  return a;
}

TEST(SparseRows, ProductIsBitIdenticalToEigensDenseProduct) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int n : {1, 2, 3, 13, 15, 17, 40}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::MatrixXd a = random_matrix(rng, n);
      Eigen::VectorXd x(n);
      for (int j = 0; j < n; ++j) x(j) = j % 6 == 0 ? 0.0 : j % 6 == 1 ? -0.0 : std::ldexp(u(rng), trial % 20 - 10);
      const Eigen::VectorXd dense = a * x;
      Eigen::VectorXd sparse(n);
      SparseRows::of(a).times(x.data(), sparse.data());
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(bits(sparse(i)), bits(dense(i))) << "n=" << n << " trial=" << trial << " row " << i;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 50 * (1 + 2 + 3 + 13 + 15 + 17 + 40));
}

// Each block runs a kernel compiled for its column count (up to kUnrolledColumns, the loop
// beyond): rows in pairs of one pattern and single rows with every count from 0 to 30 non-zeros,
// compared bit for bit with the dense product.
TEST(SparseRows, EveryKernelGivesTheDenseProductsBitsForPairedAndSingleRowsOfEveryCount) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 31;
  std::set<std::pair<int, int>> seen;  // (rows, count) of the blocks built
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n + n, n);
    for (int count = 0; count < n; ++count) {
      // rows 2 count, 2 count + 1: one pattern of `count` non-zeros; row 2 n + count: alone.
      std::vector<int> cols(n);
      for (int j = 0; j < n; ++j) cols[j] = j;
      std::shuffle(cols.begin(), cols.end(), rng);
      for (int k = 0; k < count; ++k) {
        a(2 * count, cols[k]) = std::ldexp(u(rng), trial % 9 - 4);
        a(2 * count + 1, cols[k]) = std::ldexp(u(rng), trial % 7 - 3);
        a(2 * n + count, cols[(k + trial) % n]) = u(rng);
      }
    }
    Eigen::VectorXd x(n);
    for (int j = 0; j < n; ++j) x(j) = j % 5 == 0 ? -0.0 : std::ldexp(u(rng), j % 11 - 5);
    const Eigen::VectorXd dense = a * x;
    const SparseRows s = SparseRows::of(a);
    for (const SparseRows::Block& b : s.blocks) seen.insert({b.rows, b.count});
    Eigen::VectorXd sparse(a.rows());
    s.times(x.data(), sparse.data());
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      ASSERT_EQ(bits(sparse(i)), bits(dense(i))) << "trial " << trial << " row " << i;
    }
  }
  for (int count = 1; count < n; ++count) {
    EXPECT_TRUE(seen.count({2, count})) << "no pair block of " << count << " columns";
  }
  EXPECT_GT(n - 1, SparseRows::kUnrolledColumns);  // the loop kernel is exercised too
}

// Pairs where cheaper (SparseRows::of's cost model: a block 28, a column 7 alone, 10 in a pair):
// rows 0 and 1 share a pattern; rows 3 and 4 (one entry each, {3} and {0}) pair over both
// columns, their zeros included; row 2 stays alone (pairing it with 1 or 3 would cost as much
// or more). The zeros in a pair's union give the same products as skipping them.
TEST(SparseRows, KeepsOnlyTheNonZerosAndPairsRowsWhereThatIsCheaper) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(5, 4);
  a << 1, 0, 2, 0,   //
      3, 0, 4, 0,    // same pattern as row 0: one block of two rows
      0, 5, 0, -0.0,  // -0 is skipped
      0, 0, 0, 6,    //
      7, 0, 0, 0;
  const SparseRows s = SparseRows::of(a);
  EXPECT_EQ(s.rows(), 5);
  ASSERT_EQ(s.blocks.size(), 3u);
  EXPECT_EQ(s.blocks[0].rows, 2);
  EXPECT_EQ(s.blocks[0].count, 2);
  EXPECT_EQ(s.blocks[1].rows, 1);
  EXPECT_EQ(s.blocks[1].count, 1);
  EXPECT_EQ(s.blocks[2].rows, 2);
  EXPECT_EQ(s.blocks[2].count, 2);  // columns 0 and 3
  EXPECT_EQ(s.val.size(), 9u);
  const double x[4] = {1, 10, 100, 1000};
  double y[5];
  s.times(x, y);
  EXPECT_EQ(y[0], 201.0);
  EXPECT_EQ(y[1], 403.0);
  EXPECT_EQ(y[2], 50.0);
  EXPECT_EQ(y[3], 6000.0);
  EXPECT_EQ(y[4], 7.0);
}

// Adjacent single-entry rows (the held states) pair however far apart their columns are, and
// the union's zero products keep a -0 result's sign rule: each row is still + 0.0 at the end.
TEST(SparseRows, PairedSingleEntryRowsGiveTheDenseBitsWithZerosOfBothSigns) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 6);
  a(0, 5) = 1.0;
  a(1, 0) = -1.0;
  a(2, 2) = 0.5;
  a(3, 3) = -2.0;
  const SparseRows s = SparseRows::of(a);
  ASSERT_EQ(s.blocks.size(), 2u);
  EXPECT_EQ(s.blocks[0].rows, 2);
  EXPECT_EQ(s.blocks[1].rows, 2);
  for (const double v : {0.0, -0.0, 3.0, -1e-300}) {
    Eigen::VectorXd x = Eigen::VectorXd::Constant(6, v);
    x(1) = -0.0;
    const Eigen::VectorXd dense = a * x;
    double y[4];
    s.times(x.data(), y);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(bits(y[i]), bits(dense(i))) << "x = " << v << ", row " << i;
  }
}

}  // namespace
}  // namespace railcosim::trains
