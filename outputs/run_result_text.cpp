#include "outputs/run_result_text.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <vector>

namespace railcosim::outputs {
namespace {

// `digits` significant digits; values of 10^digits and more whole (no exponent for a large error).
std::string num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "non-finite";
  char text[64];
  if (std::fabs(v) >= std::pow(10.0, digits)) {
    std::snprintf(text, sizeof text, "%.0f", v);
  } else {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
  }
  return text;
}

std::string seconds(double v) { return num(v, 4); }

// 17344 -> "17 344".
std::string count(std::uint64_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ' ';
    out += digits[i];
  }
  return out;
}

// part / whole with one decimal; 99.96 % is "> 99.9 %", not "100.0 %" (and 0.04 % is "< 0.1 %").
std::string percent(std::uint64_t part, std::uint64_t whole) {
  const double p = 100.0 * static_cast<double>(part) / static_cast<double>(whole);
  char text[32];
  if (part < whole && p > 99.95) return "> 99.9 %";
  if (part > 0 && p < 0.05) return "< 0.1 %";
  std::snprintf(text, sizeof text, "%.1f %%", p);
  return text;
}

std::string plural(std::uint64_t n, const char* one, const char* many) { return n == 1 ? one : many; }

// "train 3", "trains 2, 3", "trains 1, 2, 3 and 12 more".
std::string trains_text(const std::vector<std::uint32_t>& ids) {
  constexpr std::size_t kShown = 3;
  std::string out = ids.size() == 1 ? "train " : "trains ";
  for (std::size_t i = 0; i < ids.size() && i < kShown; ++i) out += (i ? ", " : "") + std::to_string(ids[i]);
  if (ids.size() > kShown) out += " and " + std::to_string(ids.size() - kShown) + " more";
  return out;
}

// The follower with the largest value (a non-finite value counts as the largest; ties: the first).
const TrainNumbers& largest(const std::vector<TrainNumbers>& trains, double TrainNumbers::*value) {
  auto key = [value](const TrainNumbers& t) {
    const double v = std::fabs(t.*value);
    return std::isnan(v) ? INFINITY : v;
  };
  return *std::max_element(trains.begin(), trains.end(),
                           [&](const TrainNumbers& a, const TrainNumbers& b) { return key(a) < key(b); });
}

std::string where(const TrainNumbers& t, double TrainNumbers::*value, const char* unit) {
  const double v = t.*value;
  return num(v) + (std::isfinite(v) ? std::string(" ") + unit : std::string()) + " (train " + std::to_string(t.id) + ")";
}

std::string outcome_line(const RunRecord& r) {
  std::string out = "outcome: ";
  out += r.diverged() ? "diverged at t = " + seconds(r.diverged_at_s) + " s of " + seconds(r.duration_s) + " s"
                      : "completed, " + seconds(r.duration_s) + " s simulated";
  out += ", " + std::to_string(r.trains.size()) + plural(r.trains.size(), " follower", " followers");
  if (!r.network.empty()) out += ", " + r.network + " network";
  out += "; warnings: ";
  if (r.warnings.empty()) out += "none";
  for (std::size_t i = 0; i < r.warnings.size(); ++i) out += (i ? ", " : "") + r.warnings[i].code;
  return out + "\n";
}

std::string errors_line(const RunRecord& r) {
  if (r.trains.empty()) return "errors: no followers\n";
  using T = TrainNumbers;
  const auto& fp = largest(r.trains, &T::final_abs_position_error_m);
  const auto& pp = largest(r.trains, &T::peak_abs_position_error_m);
  const auto& fv = largest(r.trains, &T::final_abs_velocity_error_mps);
  const auto& pv = largest(r.trains, &T::peak_abs_velocity_error_mps);
  return "errors: |position| final " + where(fp, &T::final_abs_position_error_m, "m") + ", peak " +
         where(pp, &T::peak_abs_position_error_m, "m") + "; |velocity| final " +
         where(fv, &T::final_abs_velocity_error_mps, "m/s") + ", peak " +
         where(pv, &T::peak_abs_velocity_error_mps, "m/s") + "\n";
}

std::string packets_line(const RunRecord& r) {
  std::uint64_t samples = 0, suppressed = 0, sent = 0;
  const TrainNumbers* lowest = nullptr;  // the train with the lowest suppressed share
  for (const TrainNumbers& t : r.trains) {
    samples += t.samples;
    suppressed += t.packets_suppressed;
    sent += t.packets_sent;
    // Compared as suppressed_a / samples_a < suppressed_b / samples_b, without rounding.
    if (t.samples > 0 && (!lowest || static_cast<double>(t.packets_suppressed) * static_cast<double>(lowest->samples) <
                                         static_cast<double>(lowest->packets_suppressed) * static_cast<double>(t.samples))) {
      lowest = &t;
    }
  }
  std::string out = "packets: " + count(samples) + plural(samples, " sample", " samples");
  if (samples > 0) {
    out += ", " + percent(suppressed, samples) + " suppressed";
    if (r.trains.size() > 1) {
      out += " (lowest " + percent(lowest->packets_suppressed, lowest->samples) + ", train " +
             std::to_string(lowest->id) + ")";
    }
  }
  return out + "; " + count(sent) + " sent\n";
}

std::string drops_line(const RunRecord& r) {
  std::uint64_t copies = r.leader.packets_copies;
  DropCounts d = r.leader.packets_dropped;
  for (const TrainNumbers& t : r.trains) {
    copies += t.packets_copies;
    d.attack += t.packets_dropped.attack;
    d.loss += t.packets_dropped.loss;
    d.queue += t.packets_dropped.queue;
    d.failure += t.packets_dropped.failure;
  }
  std::string out = "drops: " + count(d.total()) + " of " + count(copies) + plural(copies, " copy", " copies");
  if (copies > 0) out += " (" + percent(d.total(), copies) + ")";
  return out + ": attack " + count(d.attack) + ", loss " + count(d.loss) + ", queue " + count(d.queue) +
         ", failure " + count(d.failure) + "\n";
}

std::string detection_line(const RunRecord& r) {
  std::vector<double> delays;
  std::vector<std::uint32_t> missing, alarming;  // trains with a missed detection, with a false alarm
  std::uint64_t missed = 0, false_alarms = 0;
  for (const TrainNumbers& t : r.trains) {
    delays.insert(delays.end(), t.detector.detection_delays_s.begin(), t.detector.detection_delays_s.end());
    missed += t.detector.missed_detections;
    false_alarms += t.detector.false_alarms;
    if (t.detector.missed_detections > 0) missing.push_back(t.id);
    if (t.detector.false_alarms > 0) alarming.push_back(t.id);
  }
  const std::uint64_t cut_offs = delays.size() + missed;
  std::string out = "detection: ";
  if (!r.detector_enabled) {
    // The detector's numbers are all 0 then: the attacks say who was cut off.
    std::vector<std::uint32_t> cut;
    for (const AttackNumbers& a : r.attacks) cut.insert(cut.end(), a.cut_off.begin(), a.cut_off.end());
    std::sort(cut.begin(), cut.end());
    cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
    out += "off (detector.enabled: false)";
    if (!cut.empty()) out += "; the attacks cut off " + trains_text(cut);
    return out + "\n";
  }
  if (cut_offs == 0) {
    out += "no train was cut off";
  } else {
    out += count(delays.size()) + " of " + count(cut_offs) + plural(cut_offs, " cut-off", " cut-offs") + " detected";
    if (delays.size() == 1) {
      out += " (delay " + seconds(delays.front()) + " s)";
    } else if (delays.size() > 1) {
      const auto [low, high] = std::minmax_element(delays.begin(), delays.end());
      const double mean = std::accumulate(delays.begin(), delays.end(), 0.0) / static_cast<double>(delays.size());
      out += " (delays " + seconds(*low) + "-" + seconds(*high) + " s, mean " + seconds(mean) + " s)";
    }
    out += ", " + count(missed) + " missed";
    if (missed > 0) out += " (" + trains_text(missing) + ")";
  }
  out += "; " + count(false_alarms) + plural(false_alarms, " false alarm", " false alarms");
  if (false_alarms > 0) out += " (" + trains_text(alarming) + ")";
  return out + "\n";
}

}  // namespace

std::string run_result_text(const RunRecord& record) {
  return outcome_line(record) + errors_line(record) + packets_line(record) + drops_line(record) +
         detection_line(record);
}

}  // namespace railcosim::outputs
