#include "net/line_layout.h"

#include <algorithm>
#include <charconv>
#include <iterator>
#include <cmath>
#include <stdexcept>

namespace railcosim::net {

std::vector<LineLayout::Cell> LineLayout::regular_cells(double length_m, double spacing_m, double overlap_m) {
  if (!(length_m > 0.0) || !(spacing_m > 0.0) || !(overlap_m >= 0.0) || !(overlap_m < spacing_m)) {
    throw std::invalid_argument("line: need length > 0, spacing > 0 and 0 <= overlap < spacing");
  }
  const double count = regular_count(length_m, spacing_m);
  if (!(count <= static_cast<double>(kMaxCells))) {
    throw std::invalid_argument("line: length / spacing gives more than " + std::to_string(kMaxCells) + " cells");
  }
  std::vector<Cell> out;
  const auto n = static_cast<std::size_t>(count);
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) out.push_back(regular_cell(k, length_m, spacing_m, overlap_m));
  return out;
}

double LineLayout::regular_count(double length_m, double spacing_m) { return std::ceil(length_m / spacing_m); }

LineLayout::Cell LineLayout::regular_cell(std::size_t k, double length_m, double spacing_m, double overlap_m) {
  const double a = static_cast<double>(k) * spacing_m;
  return {a - 0.5 * overlap_m, std::min(length_m, a + spacing_m) + 0.5 * overlap_m};
}

void LineLayout::validate() const {
  if (cells.empty()) throw std::invalid_argument("line: no cells");
  if (cells.size() > kMaxCells) throw std::invalid_argument("line: more than " + std::to_string(kMaxCells) + " cells");
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (!(cells[c].to_m > cells[c].from_m)) {
      throw std::invalid_argument("line: cell " + std::to_string(c) + " has to <= from");
    }
  }
  for (std::size_t r = 1; r < rbc_borders_m.size(); ++r) {
    if (!(rbc_borders_m[r] > rbc_borders_m[r - 1])) {
      throw std::invalid_argument("line: RBC borders must be ascending (border " + std::to_string(r) + ")");
    }
  }
  if (!(rbc_announce_m >= 0.0)) throw std::invalid_argument("line: rbc_announce must be >= 0");
  if (session_setup < core::Time::zero() || cell_gap < core::Time::zero()) {
    throw std::invalid_argument("line: session_setup and cell_gap must be >= 0");
  }
  if (radios != 1 && radios != 2) throw std::invalid_argument("line: radios must be 1 or 2");
  if (check_period <= core::Time::zero()) throw std::invalid_argument("line: check_period must be > 0");
}

std::uint32_t LineLayout::rbc_at(double x) const {
  return static_cast<std::uint32_t>(std::upper_bound(rbc_borders_m.begin(), rbc_borders_m.end(), x) -
                                    rbc_borders_m.begin());
}

LineCoverage LineCoverage::regular(double length_m, double spacing_m, double overlap_m) {
  LineCoverage out;
  out.regular_ = true;
  out.length_m_ = length_m;
  out.spacing_m_ = spacing_m;
  out.overlap_m_ = overlap_m;
  const double count = LineLayout::regular_count(length_m, spacing_m);
  if (!(count >= 1.0 && count <= static_cast<double>(LineLayout::kMaxCells))) {
    throw std::invalid_argument("line: need 1 to " + std::to_string(LineLayout::kMaxCells) + " cells");
  }
  out.count_ = static_cast<std::size_t>(count);
  out.ranges_.push_back({LineLayout::regular_cell(0, length_m, spacing_m, overlap_m).from_m,
                         LineLayout::regular_cell(out.count_ - 1, length_m, spacing_m, overlap_m).to_m});
  return out;
}

LineCoverage LineCoverage::explicit_cells(std::vector<LineLayout::Cell> cells) {
  LineCoverage out;
  std::sort(cells.begin(), cells.end(), [](const LineLayout::Cell& a, const LineLayout::Cell& b) { return a.from_m < b.from_m; });
  for (const LineLayout::Cell& c : cells) {
    // [a, b) and [b, c) leave no gap: merged.
    if (!out.ranges_.empty() && c.from_m <= out.ranges_.back().to_m) {
      out.ranges_.back().to_m = std::max(out.ranges_.back().to_m, c.to_m);
    } else {
      out.ranges_.push_back(c);
    }
  }
  return out;
}

bool LineCoverage::regular_meets(double from_m, double to_m) const {
  // Cell k starts at k spacing - overlap/2: the cells that may reach [from, to) are next to the
  // one starting at or before max(from, line start), give or take rounding.
  const double x = std::max(from_m, ranges_.front().from_m);
  const double k = std::floor((x + 0.5 * overlap_m_) / spacing_m_);
  const double first = std::clamp(k - 1.0, 0.0, static_cast<double>(count_ - 1));
  const double last = std::clamp(k + 1.0, 0.0, static_cast<double>(count_ - 1));
  for (auto c = static_cast<std::size_t>(first); c <= static_cast<std::size_t>(last); ++c) {
    const LineLayout::Cell cell = LineLayout::regular_cell(c, length_m_, spacing_m_, overlap_m_);
    if (cell.from_m < to_m && cell.to_m > from_m) return true;
  }
  return false;
}

bool LineCoverage::covers(double x) const {
  // A cell [from, to) holds x iff it meets [x, the next double): from <= x < to.
  return meets(x, std::nextafter(x, HUGE_VAL));
}

bool LineCoverage::meets(double from_m, double to_m) const {
  if (!(to_m > from_m)) return false;
  if (regular_) return regular_meets(from_m, to_m);
  // The first range ending after `from` is the only candidate.
  const auto it = std::upper_bound(ranges_.begin(), ranges_.end(), from_m,
                                   [](double v, const LineLayout::Cell& r) { return v < r.to_m; });
  return it != ranges_.end() && it->from_m < to_m;
}

std::string LineCoverage::ranges_text() const {
  auto num = [](double v) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    return ec == std::errc() ? std::string(buf, end) : std::string("nan");
  };
  std::string out;
  const std::size_t shown = std::min<std::size_t>(ranges_.size(), 4);
  for (std::size_t i = 0; i < shown; ++i) {
    out += (i ? ", [" : "[") + num(ranges_[i].from_m) + ", " + num(ranges_[i].to_m) + ")";
  }
  out += " m";
  if (shown < ranges_.size()) out += " ... (" + std::to_string(ranges_.size()) + " ranges)";
  return out;
}

CellIndex::CellIndex(const std::vector<LineLayout::Cell>& cells) : cells_(cells) {
  for (const LineLayout::Cell& c : cells) {
    cuts_.push_back(c.from_m);
    cuts_.push_back(c.to_m);
  }
  std::sort(cuts_.begin(), cuts_.end());
  cuts_.erase(std::unique(cuts_.begin(), cuts_.end()), cuts_.end());
  covering_.resize(cuts_.size() + 1);
  // Segment k (k >= 1) is [cuts_[k-1], cuts_[k]); a cell covers it iff from <= cuts_[k-1] < to.
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const std::size_t first = static_cast<std::size_t>(
        std::lower_bound(cuts_.begin(), cuts_.end(), cells[c].from_m) - cuts_.begin()) + 1;
    for (std::size_t k = first; k < covering_.size() && cuts_[k - 1] < cells[c].to_m; ++k) {
      covering_[k].push_back(static_cast<std::uint32_t>(c));
    }
  }
}

std::size_t CellIndex::segment_of(double x) const {
  return static_cast<std::size_t>(std::upper_bound(cuts_.begin(), cuts_.end(), x) - cuts_.begin());
}

std::vector<std::uint32_t> CellIndex::cells_in(double from_m, double to_m) const {
  std::vector<std::uint32_t> out;
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    if (cells_[c].from_m < to_m && cells_[c].to_m > from_m) out.push_back(static_cast<std::uint32_t>(c));
  }
  return out;
}

}  // namespace railcosim::net
