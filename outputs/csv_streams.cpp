#include "outputs/csv_streams.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <charconv>
#include <ostream>
#include <stdexcept>

#include "outputs/csv_line.h"
#include "scenarios/platoons.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {

std::string num(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

std::string line(core::Time t, const std::string& train, const std::string& event, const std::string& value,
                 const std::string& detail) {
  std::string s = t.to_string();
  s += ',';
  s += train;
  s += ',';
  s += event;
  s += ',';
  s += value;
  s += ',';
  s += detail;
  s += '\n';
  return s;
}

// Appends exactly core::format_cell(table, row, column), without its temporary string.
void append_cell(CsvLine& out, const core::RecordTable& table, std::size_t row, std::size_t column) {
  const core::Cell c = table.at(row, column);
  switch (table.columns()[column].kind) {
    case core::ColumnKind::integer: out.integer(c.integer); break;
    case core::ColumnKind::real: out.real(c.real); break;
    case core::ColumnKind::time: out.time(core::Time::from_ns(c.integer)); break;
    case core::ColumnKind::symbol: out.text(table.symbol_text(c.integer)); break;
  }
}

}  // namespace

TimeseriesCsv::TimeseriesCsv(std::ostream& out) : out_(out) {
  out_ << "t_s,train,position_m,velocity_mps,position_error_m,velocity_error_mps,accel_demand_mps2,threshold,beta,"
          "accel_applied_mps2,force_n,est_position_error_m,est_velocity_error_mps,disturbance_mps2,"
          "disturbance_estimate_mps2\n";
}

void TimeseriesCsv::row(const core::RecordTable& table, std::size_t index) {
  if (columns_.empty()) {
    for (const char* n : {"t", "train", "position", "velocity", "position_error", "velocity_error", "accel_demand",
                          "threshold", "beta", "accel_applied", "force", "xhat_position", "xhat_velocity",
                          "disturbance", "disturbance_estimate"}) {
      columns_.push_back(table.column_index(n));
    }
  }
  // Each cell is core::format_cell's text (outputs/csv_line.h: why not through the stream).
  CsvLine line;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (c) line.put(',');
    append_cell(line, table, index, columns_[c]);
  }
  line.put('\n');
  line.write(out_);
}

EventsCsv::EventsCsv(std::ostream& out, const scenarios::Simulation& sim) : out_(out), sim_(sim) {
  out_ << "t_s,train,event,value,detail\n";
  // The rows added to the fleet's, in the order the stable sort has always used: per attack
  // interval its start and end, then the timeline actions.
  const auto& attacks = sim.attack_rows();
  for (std::size_t a = 0; a < attacks.size(); ++a) {
    added_.push_back({attacks[a].start, attacks[a].end, Added::Kind::attack_start, a, {}});
    added_.push_back({attacks[a].end, attacks[a].end, Added::Kind::attack_end, a, {}});
  }
  for (const scenarios::TimelineAction& a : sim.scenario().timeline) {
    const core::Time t = core::Time::from_seconds(a.at_s);
    switch (a.kind) {
      case scenarios::TimelineAction::Kind::leader_brake:
        // Every platoon's leader brakes (one platoon: train 0).
        for (const net::NodeId leader : scenarios::platoon_offsets(sim.scenario())) {
          added_.push_back({t, t, Added::Kind::text, 0,
                            line(t, std::to_string(leader), "leader_brake", num(a.speed_mps), "decel=" + num(a.decel_mps2))});
        }
        break;
      case scenarios::TimelineAction::Kind::gust:
        added_.push_back({t, t, Added::Kind::text, 0,
                          line(t, std::to_string(a.train), "gust", num(a.amplitude_n), "duration=" + num(a.duration_s))});
        break;
      case scenarios::TimelineAction::Kind::link_fail:
      case scenarios::TimelineAction::Kind::link_recover:
      case scenarios::TimelineAction::Kind::attack_start:
      case scenarios::TimelineAction::Kind::attack_end:
        break;  // appear as failure_/attack_ rows above
      case scenarios::TimelineAction::Kind::set:
        added_.push_back({t, t, Added::Kind::text, 0, line(t, "", "set", a.value_text, a.parameter)});
        break;
    }
  }
  std::stable_sort(added_.begin(), added_.end(), [](const Added& x, const Added& y) { return x.t < y.t; });
}

void EventsCsv::row(const core::RecordTable& ev, std::size_t r) {
  if (!columns_known_) {
    ct_ = ev.column_index("t");
    ctrain_ = ev.column_index("train");
    ckind_ = ev.column_index("kind");
    ch_ = ev.column_index("h");
    cthreshold_ = ev.column_index("threshold");
    columns_known_ = true;
  }
  const core::Time t = core::Time::from_ns(ev.at(r, ct_).integer);
  if (any_fleet_ && t < last_fleet_) {
    // The merge relies on the fleet recording in time order (it records at the current instant).
    throw std::logic_error("events.csv: a fleet event at " + t.to_string() + " s comes after one at " +
                           last_fleet_.to_string() + " s");
  }
  any_fleet_ = true;
  last_fleet_ = t;
  const std::int64_t train = ev.at(r, ctrain_).integer;
  const std::string& kind = ev.symbol_text(ev.at(r, ckind_).integer);
  const double h = ev.at(r, ch_).real, threshold = ev.at(r, cthreshold_).real;
  // t_s,train,event, then value,detail by kind (as line() writes them, in place).
  CsvLine text;
  text.time(t);
  text.put(',');
  text.integer(train);
  text.put(',');
  text.text(kind);
  text.put(',');
  if (kind == "trigger" || kind == "attempt" || kind == "hello" || kind == "heartbeat") {
    auto [it, first] = last_send_.try_emplace(train, t);
    if (!first) {
      text.time(t - it->second);  // the interval since its previous broadcast
      it->second = t;
    }
    text.put(',');
    if (kind != "hello") {
      text.text("h=");
      text.shortest(h);
      text.text(" threshold=");
      text.shortest(threshold);
    }
  } else if (kind == "beta_set" || kind == "beta_clear") {
    text.text(h > 0.5 ? "1," : "0,");
  } else if (kind == "cell_handover" || kind == "rbc_handover" || kind == "rbc_session") {
    // net/line_handover.h: h = the old cell/RBC, threshold = the new one.
    text.shortest(threshold);
    text.text(",from=");
    text.shortest(h);
  } else if (kind == "radio_gap") {  // h = the interruption (s), threshold 1 = RBC handover
    text.shortest(h);
    text.text(threshold > 0.5 ? ",cause=rbc_handover" : ",cause=cell_handover");
  } else {
    text.put(',');
  }
  text.put('\n');
  // Written at once unless an added row must come first (held_ keeps the order among fleet rows).
  if (held_.empty() && (next_added_ == added_.size() || t <= added_[next_added_].t)) {
    text.write(out_);
  } else {
    held_.push_back({t, std::string(text.view())});
  }
}

void EventsCsv::advance(core::Time done) { write_ready(done, false); }

void EventsCsv::finish() { write_ready(core::Time::max(), true); }

void EventsCsv::write_ready(core::Time done, bool all) {
  for (;;) {
    const bool added_left = next_added_ < added_.size();
    if (!held_.empty() && (!added_left || held_.front().t <= added_[next_added_].t)) {
      out_.write(held_.front().line.data(), static_cast<std::streamsize>(held_.front().line.size()));
      held_.pop_front();
      continue;
    }
    if (!added_left) return;
    const Added& a = added_[next_added_];
    if (!all && !(a.t <= done && a.final_at <= done)) return;
    out_ << line_of(a);
    ++next_added_;
  }
}

std::string EventsCsv::line_of(const Added& added) const {
  if (added.kind == Added::Kind::text) return added.line;
  const std::size_t a = added.attack;
  const net::AttackRow& r = sim_.attack_rows()[a];
  const auto& intervals = sim_.intervals();
  const bool failure = a < intervals.size() && intervals[a].failure;
  const std::string target = a < intervals.size() ? intervals[a].target : r.target;
  if (added.kind == Added::Kind::attack_end) {
    return line(r.end, "", failure ? "failure_end" : "attack_end", std::to_string(a), target);
  }
  std::string detail = target;
  detail += ' ';
  detail += net::to_string(r.classification);
  if (!r.cut_off.empty()) {
    detail += " cut_off=";
    for (std::size_t i = 0; i < r.cut_off.size(); ++i) {
      if (i) detail += ' ';
      detail += std::to_string(r.cut_off[i]);
    }
  }
  return line(r.start, "", failure ? "failure_start" : "attack_start", std::to_string(a), detail);
}

}  // namespace railcosim::outputs
