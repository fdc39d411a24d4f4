#include "outputs/report_series.h"

#include <algorithm>
#include <cmath>

#include "outputs/csv_reader.h"
#include "scenarios/run_estimate.h"

namespace railcosim::outputs {
namespace {

// A time as the CSV file has it, read back: the same double either way of feeding.
double as_read(core::Time t) { return t.decimal_seconds(); }

template <class V>
void keep_even(V& v) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < v.size(); i += 2) v[j++] = v[i];
  v.resize(j);
}

constexpr const char* kTableColumns[] = {"position_error", "velocity_error", "position", "velocity",
                                         "accel_demand", "beta", "threshold"};
constexpr const char* kCsvColumns[] = {"position_error_m", "velocity_error_mps", "position_m", "velocity_mps",
                                       "accel_demand_mps2", "beta", "threshold"};

// Buckets 2j and 2j+1 become bucket j.
void merge_even(std::vector<double>& v, double (*combine)(double, double)) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < v.size(); i += 2) v[j++] = i + 1 < v.size() ? combine(v[i], v[i + 1]) : v[i];
  v.resize(j);
}

double smaller(double a, double b) { return std::fmin(a, b); }
double larger(double a, double b) { return std::fmax(a, b); }

}  // namespace

ReportSeries::ReportSeries(std::size_t trains)
    // ~12k points per plot in total (1500 per train for the paper's four trains), at least 64
    // per train (scenarios/run_estimate.h: the run's memory estimate counts them).
    : series_cap_(scenarios::report_series_cap(trains)), points_cap_(scenarios::report_events_cap(trains)) {
  series_sink_.self = this;
  events_sink_.self = this;
}

ReportSeries::ReportSeries(const ReportSeries& other)
    : has_timeseries(other.has_timeseries), has_events(other.has_events), series_cap_(other.series_cap_),
      points_cap_(other.points_cap_), series_(other.series_), inter_event_(other.inter_event_),
      series_sink_(other.series_sink_), events_sink_(other.events_sink_) {
  series_sink_.self = this;
  events_sink_.self = this;
}

ReportSeries::ReportSeries(ReportSeries&& other) noexcept
    : has_timeseries(other.has_timeseries), has_events(other.has_events), series_cap_(other.series_cap_),
      points_cap_(other.points_cap_), series_(std::move(other.series_)),
      inter_event_(std::move(other.inter_event_)), series_sink_(std::move(other.series_sink_)),
      events_sink_(std::move(other.events_sink_)) {
  series_sink_.self = this;
  events_sink_.self = this;
}

ReportSeries& ReportSeries::operator=(const ReportSeries& other) {
  if (this != &other) *this = ReportSeries(other);
  return *this;
}

ReportSeries& ReportSeries::operator=(ReportSeries&& other) noexcept {
  has_timeseries = other.has_timeseries;
  has_events = other.has_events;
  series_cap_ = other.series_cap_;
  points_cap_ = other.points_cap_;
  series_ = std::move(other.series_);
  inter_event_ = std::move(other.inter_event_);
  series_sink_ = std::move(other.series_sink_);
  events_sink_ = std::move(other.events_sink_);
  series_sink_.self = this;
  events_sink_.self = this;
  return *this;
}

void ReportSeries::kept(ThinnedSeries& s) {
  if (s.t.size() < 2 * series_cap_) return;
  keep_even(s.t);
  for (auto& y : s.y) keep_even(y);
  for (auto& v : s.low) merge_even(v, smaller);
  for (auto& v : s.high) merge_even(v, larger);
  s.stride *= 2;
}

void ReportSeries::kept(ThinnedPoints& p) {
  if (p.x.size() < 2 * points_cap_) return;
  keep_even(p.x);
  keep_even(p.y);
  p.stride *= 2;
}

template <class TimeOf>
void ReportSeries::offer(ThinnedSeries& s, TimeOf time_of,
                         const std::array<double, static_cast<std::size_t>(Plotted::count)>& v) {
  if (!take(s.offered, s.stride)) {
    for (std::size_t k = 0; k < v.size(); ++k) {
      s.low[k].back() = std::fmin(s.low[k].back(), v[k]);
      s.high[k].back() = std::fmax(s.high[k].back(), v[k]);
    }
    return;
  }
  s.t.push_back(time_of());
  for (std::size_t k = 0; k < v.size(); ++k) {
    s.y[k].push_back(v[k]);
    s.low[k].push_back(v[k]);
    s.high[k].push_back(v[k]);
  }
  kept(s);
}

void ReportSeries::SeriesSink::row(const core::RecordTable& table, std::size_t r) {
  if (!known) {
    t = table.column_index("t");
    train = table.column_index("train");
    for (std::size_t k = 0; k < columns.size(); ++k) columns[k] = table.column_index(kTableColumns[k]);
    known = true;
  }
  std::array<double, static_cast<std::size_t>(Plotted::count)> v{};
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const core::Cell c = table.at(r, columns[k]);
    v[k] = table.columns()[columns[k]].kind == core::ColumnKind::real ? c.real : static_cast<double>(c.integer);
  }
  const std::int64_t ns = table.at(r, t).integer;
  self->offer(self->series_[table.at(r, train).integer], [ns] { return as_read(core::Time::from_ns(ns)); }, v);
}

void ReportSeries::EventsSink::row(const core::RecordTable& table, std::size_t r) {
  if (!known) {
    t = table.column_index("t");
    train = table.column_index("train");
    kind = table.column_index("kind");
    known = true;
  }
  const std::string& k = table.symbol_text(table.at(r, kind).integer);
  if (k != "trigger" && k != "attempt" && k != "hello" && k != "heartbeat") return;
  const std::int64_t id = table.at(r, train).integer;
  const core::Time now = core::Time::from_ns(table.at(r, t).integer);
  auto [it, first] = last_send.try_emplace(id, now);
  if (first) return;
  const core::Time interval = now - it->second;
  it->second = now;
  if (k == "hello") return;
  ThinnedPoints& p = self->inter_event_[id];
  if (!take(p.offered, p.stride)) return;
  p.x.push_back(as_read(now));
  p.y.push_back(as_read(interval));
  self->kept(p);
}

void ReportSeries::read_timeseries(CsvReader& csv) {
  const std::size_t ct = csv.column("t_s"), ctrain = csv.column("train");
  std::array<std::size_t, static_cast<std::size_t>(Plotted::count)> cols{};
  for (std::size_t k = 0; k < cols.size(); ++k) cols[k] = csv.column(kCsvColumns[k]);
  // Every column must be a number, plotted or not: a damaged file is an error, not a gap.
  while (csv.next()) {
    for (std::size_t c = 0; c < csv.header().size(); ++c) {
      if (c != ctrain) csv.number(c);
    }
    std::array<double, static_cast<std::size_t>(Plotted::count)> v{};
    for (std::size_t k = 0; k < cols.size(); ++k) v[k] = csv.number(cols[k]);
    const double t = csv.number(ct);
    offer(series_[csv.integer(ctrain)], [t] { return t; }, v);
  }
}

void ReportSeries::read_events(CsvReader& csv) {
  const std::size_t ct = csv.column("t_s"), ctrain = csv.column("train"), ce = csv.column("event"),
                    cv = csv.column("value");
  csv.column("detail");
  while (csv.next()) {
    const double t = csv.number(ct);
    const std::string& e = csv.field(ce);
    if (e.empty()) csv.fail("column 'event' is empty");
    if ((e != "trigger" && e != "attempt" && e != "heartbeat") || csv.field(cv).empty()) continue;
    const double value = csv.number(cv);
    ThinnedPoints& p = inter_event_[csv.integer(ctrain)];
    if (!take(p.offered, p.stride)) continue;
    p.x.push_back(t);
    p.y.push_back(value);
    kept(p);
  }
}

}  // namespace railcosim::outputs
