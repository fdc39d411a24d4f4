#include "net/line_handover.h"

#include <algorithm>

namespace railcosim::net {
namespace {

// The covering cells of a segment with `serving` first if it is among them.
std::vector<std::uint32_t> ordered(const std::vector<std::uint32_t>& covering, std::uint32_t serving) {
  std::vector<std::uint32_t> out;
  if (std::find(covering.begin(), covering.end(), serving) != covering.end()) out.push_back(serving);
  for (std::uint32_t c : covering) {
    if (c != serving) out.push_back(c);
  }
  return out;
}

}  // namespace

void LineHandover::initial(const LineLayout& layout, const std::vector<double>& positions,
                           std::vector<std::vector<NodeId>>& covers, std::vector<std::uint32_t>& rbc_of) {
  layout.validate();
  const CellIndex index(layout.cells);
  covers.assign(layout.cells.size(), {});
  rbc_of.clear();
  for (std::size_t n = 0; n < positions.size(); ++n) {
    const auto& cells = index.covering(index.segment_of(positions[n]));
    if (cells.empty()) {
      throw std::invalid_argument("line: no cell covers the start position " + std::to_string(positions[n]) +
                                  " m of train " + std::to_string(n));
    }
    for (std::uint32_t c : cells) covers[c].push_back(static_cast<NodeId>(n));
    rbc_of.push_back(layout.rbc_at(positions[n]));
  }
}

LineHandover::LineHandover(core::Scheduler& scheduler, GsmrNetwork& network, LineLayout layout,
                           Position position, core::RecordTable* events)
    : scheduler_(scheduler),
      network_(network),
      layout_(std::move(layout)),
      index_(layout_.cells),
      position_(std::move(position)),
      events_(events) {
  layout_.validate();
  trains_.resize(network_.node_count());
  for (std::size_t n = 0; n < trains_.size(); ++n) trains_[n].segment = index_.segment_of(position_(static_cast<NodeId>(n)));
  process_ = std::make_unique<core::PeriodicProcess>(
      scheduler_, scheduler_.now() + layout_.check_period, layout_.check_period,
      [this](std::int64_t, core::Time t) { check(t); }, "line handover", core::Phase::link_state);
}

void LineHandover::event(core::Time t, NodeId train, const char* kind, double a, double b) {
  if (events_ == nullptr) return;
  events_->append({core::Cell::of_time(t), core::Cell::of_int(train), events_->symbol(kind), core::Cell::of_real(a),
                   core::Cell::of_real(b)});
}

void LineHandover::check(core::Time t) {
  for (std::size_t n = 0; n < trains_.size(); ++n) {
    const auto node = static_cast<NodeId>(n);
    Train& tr = trains_[n];
    const double x = position_(node);
    // Cells.
    const std::size_t seg = index_.segment_of(x);
    if (seg != tr.segment) {
      tr.segment = seg;
      const auto& covering = index_.covering(seg);
      if (!covering.empty()) {
        const std::uint32_t serving = network_.cells_of(node).front();
        std::vector<std::uint32_t> cells = ordered(covering, serving);
        if (cells.front() != serving) {
          ++counts_.cell;
          event(t, node, "cell_handover", serving, cells.front());
          if (layout_.cell_gap > core::Time::zero()) {
            network_.set_gap(node, t + layout_.cell_gap);
            ++counts_.gaps;
            counts_.gap_s += layout_.cell_gap.seconds();
            event(t, node, "radio_gap", layout_.cell_gap.seconds(), 0.0);
          }
        }
        if (!std::ranges::equal(cells, network_.cells_of(node))) network_.serve(node, std::move(cells));
      }
    }
    // RBC.
    const std::uint32_t current = network_.rbc_of(node);
    const std::uint32_t area = layout_.rbc_at(x);
    if (area == current) {
      if (layout_.radios == 2 && tr.accepting < 0 && current + 1 < layout_.rbc_count() &&
          x >= layout_.rbc_borders_m[current] - layout_.rbc_announce_m) {
        tr.accepting = current + 1;
        tr.ready_at = t + layout_.session_setup;
        event(t, node, "rbc_session", current, static_cast<double>(tr.accepting));
      }
      continue;
    }
    if (tr.accepting != static_cast<std::int64_t>(area)) {  // no session opened in advance
      tr.accepting = area;
      tr.ready_at = t + layout_.session_setup;
      event(t, node, "rbc_session", current, area);
    }
    ++counts_.rbc;
    event(t, node, "rbc_handover", current, area);
    network_.set_rbc(node, area);
    if (tr.ready_at > t) {
      network_.set_gap(node, tr.ready_at);
      ++counts_.gaps;
      counts_.gap_s += (tr.ready_at - t).seconds();
      event(t, node, "radio_gap", (tr.ready_at - t).seconds(), 1.0);
    }
    tr.accepting = -1;
  }
}

}  // namespace railcosim::net
