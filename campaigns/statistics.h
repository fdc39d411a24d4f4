#pragma once
// Per-point statistics of a campaign (DIR/summary.json's `points`, the report's plots). A point
// pools all its Monte-Carlo samples and seeds. Failed runs are counted, never averaged.
//
// Metrics of one run (from its rows; the names are summary.json's keys):
//   max_peak_abs_position_error_m, max_final_abs_position_error_m,      max over followers
//   max_peak_abs_velocity_error_mps, max_final_abs_velocity_error_mps,
//   max_peak_abs_acceleration_demand_mps2,
//   min_spacing_m                                                         min over followers
//   mean_suppressed_ratio                                                 mean over followers
//   packets_sent, packets_dropped_attack, _loss, _queue, _failure        sums over followers
//   false_alarms, missed_detections                                       sums over followers
//   mean_detection_delay_s             mean over every detection of the run (absent: none)
//   position_deviation_m, velocity_deviation_mps                          vs the golden run
// Statistics of a metric over a point's runs that have it: n, mean, sd (n - 1), the 5/50/95 %
// quantiles (linear interpolation between order statistics, Hyndman & Fan type 7, as numpy's
// default), and the 95 % confidence interval of the mean, mean ± t(0.975, n - 1) sd / sqrt(n)
// (Student's t from Boost.Math; none for n < 2).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaigns/campaign_results.h"

namespace railcosim::campaigns {

// The per-run metrics above, in this order (summary.json's `metrics` keys follow it).
inline constexpr const char* kMetricNames[] = {
    "max_peak_abs_position_error_m",   "max_final_abs_position_error_m", "max_peak_abs_velocity_error_mps",
    "max_final_abs_velocity_error_mps", "max_peak_abs_acceleration_demand_mps2", "min_spacing_m",
    "mean_suppressed_ratio",            "packets_sent",                   "packets_dropped_attack",
    "packets_dropped_loss",             "packets_dropped_queue",          "packets_dropped_failure",
    "false_alarms",                     "missed_detections",              "mean_detection_delay_s",
    "position_deviation_m",             "velocity_deviation_mps"};

// n = 0: every number NaN. n = 1: sd NaN (undefined with n - 1), no CI.
struct MetricStats {
  std::uint64_t n = 0;
  double mean = 0.0, sd = 0.0, q05 = 0.0, q50 = 0.0, q95 = 0.0;
  std::optional<double> ci95_low, ci95_high;
};

MetricStats describe(std::vector<double> values);

struct PointStats {
  std::uint32_t point = 0;
  std::vector<std::string> values;  // the grid/zip coordinates (sampled columns are not)
  std::uint64_t runs = 0, completed = 0, diverged = 0, failed = 0;
  std::map<std::string, std::uint64_t> outcomes;  // class name -> runs (every class present)
  std::map<std::string, MetricStats> metrics;     // by metric name (list in the header comment)
  // Dropped copies per run, by cause and by link (over the point's runs that completed or diverged),
  // from the packet rows of the link view. Causes: attack, loss, queue, failure (always all four
  // when some run completed or diverged); links: those with a drop in some run of the point.
  std::map<std::string, MetricStats> drops_by_cause;
  std::map<std::string, MetricStats> drops_by_link;
};

struct CampaignStats {
  std::vector<std::string> point_columns;  // grid and zip key paths
  std::vector<PointStats> points;          // ordered by point
};

// Point columns: data.columns minus those whose values differ within a point (sampled ones).
CampaignStats compute_statistics(const CampaignData& data);

// DIR/summary.json: campaign identity, run counts, `points` with the statistics above. Contains
// no wall times, so it is byte-identical at any thread count. Non-finite numbers are null.
nlohmann::ordered_json to_json(const CampaignData& data, const CampaignStats& stats);

}  // namespace railcosim::campaigns
