#include "campaigns/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>

#include <boost/math/distributions/students_t.hpp>

namespace railcosim::campaigns {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kLinkCauses[] = {"attack", "loss", "queue", "failure"};

// Hyndman & Fan type 7 on sorted values: x[h] with h = (n - 1) p, linearly interpolated.
double quantile_sorted(const std::vector<double>& x, double p) {
  const double h = static_cast<double>(x.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  return x[lo] + (h - static_cast<double>(lo)) * (x[lo + 1] - x[lo]);
}

// One run's metrics (absent when the run has no value for it).
using RunMetrics = std::map<std::string, double>;

RunMetrics run_metrics(const RunRow& run, const std::vector<const TrainRow*>& trains) {
  RunMetrics m;
  auto put = [&](const char* name, double v) {
    if (std::isfinite(v)) m[name] = v;  // NaN / inf: no value (e.g. the spacing of a fleet stopped at once)
  };
  if (!trains.empty()) {
    double peak_p = -INFINITY, final_p = -INFINITY, peak_v = -INFINITY, final_v = -INFINITY, peak_a = -INFINITY;
    double spacing = INFINITY, suppressed = 0, sent = 0, attack = 0, loss = 0, queue = 0, failure = 0;
    double false_alarms = 0, missed = 0, delay_sum = 0;
    std::uint64_t delays = 0;
    for (const TrainRow* row : trains) {
      const outputs::TrainNumbers& t = row->numbers;
      peak_p = std::max(peak_p, t.peak_abs_position_error_m);
      final_p = std::max(final_p, t.final_abs_position_error_m);
      peak_v = std::max(peak_v, t.peak_abs_velocity_error_mps);
      final_v = std::max(final_v, t.final_abs_velocity_error_mps);
      peak_a = std::max(peak_a, t.peak_abs_acceleration_demand_mps2);
      spacing = std::min(spacing, t.min_spacing_m);
      suppressed += t.suppressed_ratio;
      sent += static_cast<double>(t.packets_sent);
      attack += static_cast<double>(t.packets_dropped.attack);
      loss += static_cast<double>(t.packets_dropped.loss);
      queue += static_cast<double>(t.packets_dropped.queue);
      failure += static_cast<double>(t.packets_dropped.failure);
      false_alarms += static_cast<double>(t.detector.false_alarms);
      missed += static_cast<double>(t.detector.missed_detections);
      for (double d : t.detector.detection_delays_s) {
        delay_sum += d;
        ++delays;
      }
    }
    put("max_peak_abs_position_error_m", peak_p);
    put("max_final_abs_position_error_m", final_p);
    put("max_peak_abs_velocity_error_mps", peak_v);
    put("max_final_abs_velocity_error_mps", final_v);
    put("max_peak_abs_acceleration_demand_mps2", peak_a);
    put("min_spacing_m", spacing);
    put("mean_suppressed_ratio", suppressed / static_cast<double>(trains.size()));
    put("packets_sent", sent);
    put("packets_dropped_attack", attack);
    put("packets_dropped_loss", loss);
    put("packets_dropped_queue", queue);
    put("packets_dropped_failure", failure);
    put("false_alarms", false_alarms);
    put("missed_detections", missed);
    if (delays > 0) put("mean_detection_delay_s", delay_sum / static_cast<double>(delays));
  }
  put("position_deviation_m", run.position_deviation_m);
  put("velocity_deviation_mps", run.velocity_deviation_mps);
  return m;
}

std::string value_of(const RunRow& run, std::size_t column) {
  return column < run.values.size() ? run.values[column].text : std::string();
}

nlohmann::ordered_json number(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

nlohmann::ordered_json stats_json(const MetricStats& s) {
  nlohmann::ordered_json j;
  j["n"] = s.n;
  j["mean"] = number(s.mean);
  j["sd"] = number(s.sd);
  j["q05"] = number(s.q05);
  j["q50"] = number(s.q50);
  j["q95"] = number(s.q95);
  if (s.ci95_low && s.ci95_high) {
    j["ci95"] = nlohmann::ordered_json::array({number(*s.ci95_low), number(*s.ci95_high)});
  } else {
    j["ci95"] = nullptr;
  }
  return j;
}

nlohmann::ordered_json outcomes_json(const std::map<std::string, std::uint64_t>& outcomes) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (OutcomeClass c : kOutcomeClasses) {
    const auto it = outcomes.find(to_string(c));
    j[to_string(c)] = it == outcomes.end() ? 0 : it->second;
  }
  return j;
}

}  // namespace

MetricStats describe(std::vector<double> values) {
  MetricStats s;
  s.n = values.size();
  if (values.empty()) {
    s.mean = s.sd = s.q05 = s.q50 = s.q95 = kNaN;
    return s;
  }
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double v : values) sum += v;
  const double n = static_cast<double>(values.size());
  s.mean = sum / n;
  s.q05 = quantile_sorted(values, 0.05);
  s.q50 = quantile_sorted(values, 0.50);
  s.q95 = quantile_sorted(values, 0.95);
  if (values.size() < 2) {
    s.sd = kNaN;
    return s;
  }
  double squares = 0;  // two passes: no cancellation when the spread is small against the mean
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(squares / (n - 1));
  const double t = boost::math::quantile(boost::math::students_t_distribution<double>(n - 1), 0.975);
  const double half = t * s.sd / std::sqrt(n);
  s.ci95_low = s.mean - half;
  s.ci95_high = s.mean + half;
  return s;
}

CampaignStats compute_statistics(const CampaignData& data) {
  CampaignStats out;

  // Runs of each point, in run_id order (data.runs is ordered so).
  std::map<std::uint32_t, std::vector<const RunRow*>> by_point;
  for (const RunRow& run : data.runs) by_point[run.point].push_back(&run);

  // The campaign says which columns make points (grid and zip keys); a database without that
  // record: a column is sampled when some point has two runs with different values in it.
  std::vector<std::size_t> point_columns;
  for (std::size_t c = 0; c < data.columns.size(); ++c) {
    if (data.point_columns) {
      if (std::find(data.point_columns->begin(), data.point_columns->end(), data.columns[c]) != data.point_columns->end()) {
        point_columns.push_back(c);
        out.point_columns.push_back(data.columns[c]);
      }
      continue;
    }
    bool constant = true;
    for (const auto& [point, runs] : by_point) {
      for (const RunRow* run : runs) constant = constant && value_of(*run, c) == value_of(*runs.front(), c);
    }
    if (constant) {
      point_columns.push_back(c);
      out.point_columns.push_back(data.columns[c]);
    }
  }

  std::unordered_map<std::uint64_t, std::vector<const TrainRow*>> trains;
  for (const TrainRow& t : data.trains) trains[t.run_id].push_back(&t);
  // Link-view drops of each run: cause -> count and link -> count.
  struct Drops {
    std::map<std::string, double> by_cause, by_link;
  };
  std::unordered_map<std::uint64_t, Drops> drops;
  for (const PacketRow& p : data.packets) {
    if (p.sender) continue;  // the sender view counts the same copies again
    Drops& d = drops[p.run_id];
    d.by_cause[p.cause] += static_cast<double>(p.count);
    d.by_link[p.link] += static_cast<double>(p.count);
  }
  const std::vector<const TrainRow*> no_trains;
  const Drops no_drops;

  for (const auto& [point, runs] : by_point) {
    PointStats ps;
    ps.point = point;
    for (std::size_t c : point_columns) ps.values.push_back(value_of(*runs.front(), c));
    for (OutcomeClass c : kOutcomeClasses) ps.outcomes[to_string(c)] = 0;
    std::map<std::string, std::vector<double>> metric_values;
    std::vector<const Drops*> run_drops;
    std::set<std::string> links;
    for (const RunRow* run : runs) {
      ++ps.runs;
      if (run->outcome) ++ps.outcomes[to_string(*run->outcome)];
      if (run->status == RunStatus::failed) {
        ++ps.failed;
        continue;  // counted, never averaged
      }
      ++(run->status == RunStatus::completed ? ps.completed : ps.diverged);
      const auto t = trains.find(run->run_id);
      for (const auto& [name, v] : run_metrics(*run, t == trains.end() ? no_trains : t->second)) {
        metric_values[name].push_back(v);
      }
      const auto d = drops.find(run->run_id);
      run_drops.push_back(d == drops.end() ? &no_drops : &d->second);
      for (const auto& [link, n] : run_drops.back()->by_link) links.insert(link);
    }
    for (const auto& [name, values] : metric_values) ps.metrics[name] = describe(values);
    // A run without a row for a cause or link dropped none there: it counts as 0.
    auto per_run = [&](const std::string& key, auto member) {
      std::vector<double> values;
      for (const Drops* d : run_drops) {
        const auto& m = d->*member;
        const auto it = m.find(key);
        values.push_back(it == m.end() ? 0.0 : it->second);
      }
      return describe(values);
    };
    if (!run_drops.empty()) {
      for (const char* cause : kLinkCauses) ps.drops_by_cause[cause] = per_run(cause, &Drops::by_cause);
      for (const std::string& link : links) ps.drops_by_link[link] = per_run(link, &Drops::by_link);
    }
    out.points.push_back(std::move(ps));
  }
  return out;
}

nlohmann::ordered_json to_json(const CampaignData& data, const CampaignStats& stats) {
  nlohmann::ordered_json j;
  auto& c = j["campaign"];
  c["name"] = data.name;
  c["description"] = data.description;
  c["file"] = data.campaign_file;
  c["sha256"] = data.sha256;
  c["columns"] = data.columns;
  c["point_columns"] = stats.point_columns;
  c["planned_runs"] = data.planned_runs;

  std::uint64_t completed = 0, diverged = 0, failed = 0;
  std::map<std::string, std::uint64_t> outcomes;
  std::vector<const RunRow*> failures;
  for (const RunRow& run : data.runs) {
    if (run.outcome) ++outcomes[to_string(*run.outcome)];
    switch (run.status) {
      case RunStatus::completed: ++completed; break;
      case RunStatus::diverged: ++diverged; break;
      case RunStatus::failed:
        ++failed;
        failures.push_back(&run);
        break;
    }
  }
  auto& r = j["runs"];
  r["recorded"] = data.runs.size();
  r["completed"] = completed;
  r["diverged"] = diverged;
  r["failed"] = failed;
  j["outcomes"] = outcomes_json(outcomes);

  std::sort(failures.begin(), failures.end(), [](const RunRow* a, const RunRow* b) { return a->run_id < b->run_id; });
  if (failures.size() > 100) failures.resize(100);  // runs.failed has the count; the database every message
  j["failures"] = nlohmann::ordered_json::array();
  for (const RunRow* run : failures) j["failures"].push_back({{"run_id", run->run_id}, {"error", run->error}});

  j["points"] = nlohmann::ordered_json::array();
  for (const PointStats& p : stats.points) {
    nlohmann::ordered_json pj;
    pj["point"] = p.point;
    pj["values"] = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < p.values.size() && i < stats.point_columns.size(); ++i) {
      pj["values"][stats.point_columns[i]] = p.values[i];
    }
    pj["runs"] = p.runs;
    pj["completed"] = p.completed;
    pj["diverged"] = p.diverged;
    pj["failed"] = p.failed;
    pj["outcomes"] = outcomes_json(p.outcomes);
    pj["metrics"] = nlohmann::ordered_json::object();
    for (const char* name : kMetricNames) {
      if (const auto it = p.metrics.find(name); it != p.metrics.end()) pj["metrics"][name] = stats_json(it->second);
    }
    pj["drops_by_cause"] = nlohmann::ordered_json::object();
    for (const auto& [cause, s] : p.drops_by_cause) pj["drops_by_cause"][cause] = stats_json(s);
    pj["drops_by_link"] = nlohmann::ordered_json::object();
    for (const auto& [link, s] : p.drops_by_link) pj["drops_by_link"][link] = stats_json(s);
    j["points"].push_back(std::move(pj));
  }
  return j;
}

}  // namespace railcosim::campaigns
