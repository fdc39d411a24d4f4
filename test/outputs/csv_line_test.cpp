// CsvLine: the cells of the CSV writers, assembled in place, must be the text core::format_cell
// (and std::to_chars, Time::to_string) give, whatever the value and however long the line.
#include "outputs/csv_line.h"

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/record_table.h"

namespace railcosim::outputs {
namespace {

using core::Cell;
using core::ColumnKind;

std::string to_chars_text(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// Values where the text has a special case or an extreme length.
std::vector<double> special_reals() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {0.0, -0.0, 0.1, -1.5, 1e300, -2.2250738585072014e-308, std::numeric_limits<double>::denorm_min(),
          std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
          std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), nan, -nan};
}

TEST(CsvLine, CellsAreTheTextOfFormatCell) {
  core::Recorder rec;
  core::RecordTable& t = rec.table("cells", {{"t", ColumnKind::time}, {"n", ColumnKind::integer},
                                             {"x", ColumnKind::real}, {"s", ColumnKind::symbol}});
  std::mt19937_64 rng(12);
  std::vector<double> reals = special_reals();
  for (int i = 0; i < 2000; ++i) reals.push_back(std::bit_cast<double>(rng()));  // every exponent, NaNs too
  for (int i = 0; i < 2000; ++i) reals.push_back(std::uniform_real_distribution<double>(-1e5, 1e5)(rng));
  const std::vector<std::int64_t> ints{0, -1, std::numeric_limits<std::int64_t>::min(),
                                       std::numeric_limits<std::int64_t>::max()};
  for (std::size_t i = 0; i < reals.size(); ++i) {
    const std::int64_t n = i < ints.size() ? ints[i] : static_cast<std::int64_t>(rng());
    t.append({Cell::of_time(core::Time::from_ns(n)), Cell::of_int(n), Cell::of_real(reals[i]),
              t.symbol(i % 2 ? "attack" : "queue")});
  }
  for (std::size_t r = 0; r < t.rows(); ++r) {
    CsvLine line;
    line.time(core::Time::from_ns(t.at(r, 0).integer));
    line.put(',');
    line.integer(t.at(r, 1).integer);
    line.put(',');
    line.real(t.at(r, 2).real);
    line.put(',');
    line.text(t.symbol_text(t.at(r, 3).integer));
    const std::string want = core::format_cell(t, r, 0) + ',' + core::format_cell(t, r, 1) + ',' +
                             core::format_cell(t, r, 2) + ',' + core::format_cell(t, r, 3);
    ASSERT_EQ(line.view(), want) << "row " << r;
  }
}

TEST(CsvLine, ShortestIsToCharsAsItIsANaNWithItsSign) {
  for (double v : special_reals()) {
    CsvLine line;
    line.shortest(v);
    EXPECT_EQ(line.view(), to_chars_text(v));
  }
  const double negative_nan = -std::numeric_limits<double>::quiet_NaN();
  CsvLine shortest, real;
  shortest.shortest(negative_nan);
  real.real(negative_nan);
  EXPECT_EQ(shortest.view(), "-nan");
  EXPECT_EQ(real.view(), "nan");  // format_cell's text for every NaN
}

TEST(CsvLine, IntegersOfEveryWidthAndSign) {
  CsvLine line;
  line.integer(std::uint32_t{4'294'967'295u});
  line.put(' ');
  line.integer(std::int32_t{-7});
  line.put(' ');
  line.integer(std::numeric_limits<std::uint64_t>::max());
  line.put(' ');
  line.integer(std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(line.view(), "4294967295 -7 18446744073709551615 -9223372036854775808");
}

TEST(CsvLine, ALineLongerThanItsInlineBufferIsKeptWhole) {
  std::string want;
  CsvLine line;
  for (int i = 0; i < 400; ++i) {
    const std::string word = "cell" + std::to_string(i);
    line.text(word);
    line.put(',');
    line.time(core::Time::from_ns(-1'000'000'007LL * i));
    line.put(';');
    want += word + ',' + core::Time::from_ns(-1'000'000'007LL * i).to_string() + ';';
  }
  ASSERT_GT(want.size(), 4096u);
  EXPECT_EQ(line.view(), want);
  std::ostringstream out;
  line.write(out);
  EXPECT_EQ(out.str(), want);
}

TEST(CsvLine, WriteEmptiesTheLineForTheNext) {
  std::ostringstream out;
  CsvLine line;
  line.text("a,b\n");
  line.write(out);
  EXPECT_TRUE(line.view().empty());
  line.integer(1);
  line.put('\n');
  line.write(out);
  EXPECT_EQ(out.str(), "a,b\n1\n");
}

}  // namespace
}  // namespace railcosim::outputs
