#pragma once
// GSM-R cells and RBC areas laid out along one line by kilometre posts (positions in m, the
// trains' position coordinate). A train is covered by every cell whose [from, to) holds its
// position; it is supervised by the RBC whose area holds it: RBC r has [border_{r-1}, border_r)
// (border_{-1} = -inf, border_R = +inf). net/line_handover.h moves the trains between them.
// Defaults and their sources: docs/sources.md §5 (handover figures).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/time.h"

namespace railcosim::net {

struct LineLayout {
  struct Cell {
    double from_m = 0.0;
    double to_m = 0.0;  // exclusive
  };
  std::vector<Cell> cells;            // cell c is the network's cell:<c>
  std::vector<double> rbc_borders_m;  // ascending; R borders = R + 1 RBC areas
  // The accepting RBC's session is opened when the train is this far before the border (the
  // RBC transition order at the announcement balise group).
  double rbc_announce_m = 2000.0;
  // Time to set up the radio session with the accepting RBC: the GSM-R connection establishment
  // delay, 8.5 s (SUBSET-037 Annex E, "refer to Subset-093"; docs/sources.md §5 [N1]).
  core::Time session_setup = core::milliseconds(8500);
  // Radio interruption at a change of serving cell (GSM hard handover; docs/sources.md §5:
  // not retrieved, engineering value below SUBSET-093's transmission interference period).
  core::Time cell_gap = core::milliseconds(300);
  // Onboard radios for ETCS: 2 opens the accepting RBC's session while the handing-over RBC
  // still supervises (no gap if ready at the border); 1 opens it only at the border (gap =
  // session_setup).
  int radios = 2;
  core::Time check_period = core::milliseconds(100);  // how often positions are checked

  // At most this many cells: a line of 10^6 cells (4 million km at the default 4 km spacing, 100
  // m cells over a 100 000 km line) is far beyond a railway line, and the run holds ~500 B per cell
  // (scenarios/run_estimate.h): the scenario loader refuses more before building any of them.
  static constexpr std::size_t kMaxCells = 1'000'000;
  // Cells of length `spacing` from 0 to `length`, each extended by overlap/2 on both sides
  // (overlap > 0: neighbouring cells both cover the overlap: redundant coverage there).
  // Throws std::invalid_argument for more than kMaxCells.
  static std::vector<Cell> regular_cells(double length_m, double spacing_m, double overlap_m);
  // ceil(length / spacing), as a double so that a huge count is seen before any cast or allocation.
  static double regular_count(double length_m, double spacing_m);
  // Cell k of regular_cells(length, spacing, overlap), computed alone.
  static Cell regular_cell(std::size_t k, double length_m, double spacing_m, double overlap_m);
  // Throws std::invalid_argument naming the offending entry.
  void validate() const;
  std::uint32_t rbc_count() const { return static_cast<std::uint32_t>(rbc_borders_m.size() + 1); }
  std::uint32_t rbc_at(double x) const;
};

// Where a layout's cells are, without building them (regular cells in O(1), explicit ones merged
// into their covered ranges): what the scenario loader checks start positions and `section:`
// targets against before anything is allocated per cell. Answers as CellIndex would.
class LineCoverage {
 public:
  static LineCoverage regular(double length_m, double spacing_m, double overlap_m);
  static LineCoverage explicit_cells(std::vector<LineLayout::Cell> cells);
  // Some cell has from <= x < to.
  bool covers(double x) const;
  // Some cell's coverage intersects [from, to) (CellIndex::cells_in is not empty).
  bool meets(double from_m, double to_m) const;
  // The covered ranges, ascending and disjoint (a regular layout: one).
  const std::vector<LineLayout::Cell>& ranges() const { return ranges_; }
  // "[-200, 20200) m", "[0, 10000), [12000, 20000) m" (at most 4 ranges, then "... (7 ranges)").
  std::string ranges_text() const;

 private:
  // A regular layout's cells near x: the candidates that may cover it.
  bool regular_meets(double from_m, double to_m) const;
  bool regular_ = false;
  double length_m_ = 0.0, spacing_m_ = 0.0, overlap_m_ = 0.0;
  std::size_t count_ = 0;
  std::vector<LineLayout::Cell> ranges_;
};

// Which cells cover a position: the line cut at every cell end into segments, each with its
// covering cells (ascending). O(log cells) per lookup.
class CellIndex {
 public:
  explicit CellIndex(const std::vector<LineLayout::Cell>& cells);
  std::size_t segment_of(double x) const;
  const std::vector<std::uint32_t>& covering(std::size_t segment) const { return covering_[segment]; }
  // Cells whose coverage intersects [from, to).
  std::vector<std::uint32_t> cells_in(double from_m, double to_m) const;

 private:
  std::vector<double> cuts_;                        // ascending; segment k = [cuts_[k-1], cuts_[k])
  std::vector<std::vector<std::uint32_t>> covering_;  // cuts_.size() + 1 segments
  std::vector<LineLayout::Cell> cells_;
};

}  // namespace railcosim::net
