// net/line_layout.h: which cells cover a position, RBC areas by borders.
#include <gtest/gtest.h>

#include <vector>

#include "net/line_layout.h"

namespace railcosim::net {
namespace {

TEST(LineLayout, RegularCellsWithOverlapCoverTheOverlapTwice) {
  const auto cells = LineLayout::regular_cells(10000.0, 4000.0, 400.0);
  ASSERT_EQ(cells.size(), 3u);  // ceil(10 / 4)
  EXPECT_DOUBLE_EQ(cells[0].from_m, -200.0);
  EXPECT_DOUBLE_EQ(cells[1].to_m, 8200.0);
  EXPECT_DOUBLE_EQ(cells[2].to_m, 10200.0);  // the last one ends at the line's end
  const CellIndex index(cells);
  EXPECT_EQ(index.covering(index.segment_of(1000.0)), (std::vector<std::uint32_t>{0}));
  EXPECT_EQ(index.covering(index.segment_of(3900.0)), (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(index.covering(index.segment_of(4200.0)), (std::vector<std::uint32_t>{1}));  // to is exclusive
  EXPECT_TRUE(index.covering(index.segment_of(20000.0)).empty());
  EXPECT_EQ(index.cells_in(4300.0, 8100.0), (std::vector<std::uint32_t>{1, 2}));
}

TEST(LineLayout, RbcAreasAreHalfOpenBetweenBorders) {
  LineLayout l;
  l.cells = {{0.0, 1.0}};
  l.rbc_borders_m = {50000.0, 100000.0};
  EXPECT_EQ(l.rbc_count(), 3u);
  EXPECT_EQ(l.rbc_at(-5.0), 0u);
  EXPECT_EQ(l.rbc_at(49999.9), 0u);
  EXPECT_EQ(l.rbc_at(50000.0), 1u);
  EXPECT_EQ(l.rbc_at(1e9), 2u);
  l.rbc_borders_m = {2.0, 1.0};
  EXPECT_THROW(l.validate(), std::invalid_argument);
}

// LineCoverage answers as CellIndex over the built cells (the loader checks with the one what the
// run then does with the other), here on a grid of positions and stretches around every cell end.
TEST(LineCoverage, AgreesWithTheCellIndexOfTheBuiltCells) {
  struct Layout {
    LineCoverage coverage;
    std::vector<LineLayout::Cell> cells;
  };
  const std::vector<LineLayout::Cell> gaps = {{12000.0, 20000.0}, {0.0, 10000.0}, {9000.0, 9500.0}, {20000.0, 21000.0}};
  const std::vector<Layout> layouts = {
      {LineCoverage::regular(10000.0, 4000.0, 400.0), LineLayout::regular_cells(10000.0, 4000.0, 400.0)},
      {LineCoverage::regular(100.0, 0.1, 0.0), LineLayout::regular_cells(100.0, 0.1, 0.0)},  // 0.1 inexact
      {LineCoverage::regular(1.0, 4000.0, 0.0), LineLayout::regular_cells(1.0, 4000.0, 0.0)},
      {LineCoverage::explicit_cells(gaps), gaps}};
  for (const Layout& l : layouts) {
    const CellIndex index(l.cells);
    std::vector<double> points = {-1e9, 1e9};
    for (const LineLayout::Cell& c : l.cells) {
      for (double x : {c.from_m, c.to_m}) {
        for (double d : {-1.0, -1e-9, 0.0, 1e-9, 1.0}) points.push_back(x + d);
      }
    }
    for (double x : points) {
      EXPECT_EQ(l.coverage.covers(x), !index.covering(index.segment_of(x)).empty()) << x;
      for (double w : {1e-6, 0.5, 1000.0, 3000.0}) {
        EXPECT_EQ(l.coverage.meets(x, x + w), !index.cells_in(x, x + w).empty()) << x << " + " << w;
      }
    }
  }
  EXPECT_EQ(LineCoverage::explicit_cells(gaps).ranges_text(), "[0, 10000), [12000, 21000) m");
  EXPECT_EQ(LineCoverage::regular(10000.0, 4000.0, 400.0).ranges_text(), "[-200, 10200) m");
}

}  // namespace
}  // namespace railcosim::net
