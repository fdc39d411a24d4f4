#include "campaigns/outcome.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace railcosim::campaigns {

double safety_distance_m(const OutcomeThresholds& thresholds, const scenarios::Scenario& s) {
  if (thresholds.safety_distance_m) return *thresholds.safety_distance_m;
  double v = std::fabs(s.leader.velocity_mps);
  double b = s.leader.vehicle.max_braking_decel_mps2;
  for (const scenarios::TrainSpec& f : s.followers) {
    v = std::max(v, std::fabs(f.velocity_mps));
    b = std::min(b, f.vehicle.max_braking_decel_mps2);
  }
  return v * v / (2.0 * b);
}

Classification classify(const outputs::RunRecord& attacked, const GoldenFacts& golden, const Deviation& deviation,
                        const OutcomeThresholds& thresholds, double safety_distance) {
  double min_spacing = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t missed = 0;
  for (const outputs::TrainNumbers& t : attacked.trains) {
    if (std::isfinite(t.min_spacing_m)) min_spacing = std::isnan(min_spacing) ? t.min_spacing_m : std::min(min_spacing, t.min_spacing_m);
    missed += t.detector.missed_detections;
  }
  // NaN compares false: an undefined spacing is no breach.
  const bool spacing_breach = min_spacing < safety_distance && !(golden.min_spacing_m < safety_distance);
  std::string reasons;
  auto add = [&reasons](const char* r) {
    if (!reasons.empty()) reasons += ',';
    reasons += r;
  };
  if (spacing_breach) add("spacing");
  if (attacked.diverged() && !golden.diverged) add("diverged");
  if (missed > 0) add("missed_detection");
  if (!reasons.empty()) return {OutcomeClass::severe, reasons};
  if (deviation.identical) return {OutcomeClass::non_effective, ""};
  if (deviation.position_m <= thresholds.negligible_position_m && deviation.velocity_mps <= thresholds.negligible_velocity_mps) {
    return {OutcomeClass::negligible, ""};
  }
  return {OutcomeClass::benign, ""};
}

}  // namespace railcosim::campaigns
