#pragma once
// What a run says about one follower (FleetSummary::followers): message counts, tracking peaks
// and the detector's record against the ground truth. Produced by trains::Agent::summary().
#include <cstdint>
#include <limits>
#include <vector>

#include "core/time.h"
#include "net/identification_detector.h"
#include "net/message.h"

namespace railcosim::trains {

// An interval during which a follower was truly cut off from the leader (ground truth:
// DeliveryModel::reaches_leader, observed at the follower's sampling instants), since the start.
struct CutOffInterval {
  core::Time start;
  core::Time end;     // first sampling instant at which the train was connected again
  bool open = false;  // still cut off at the end of the run (end = the run's end)
};

struct FollowerSummary {
  net::NodeId train = 0;
  std::uint64_t samples = 0;      // AMETS decisions (the hello at t_0 and every evaluation)
  std::uint64_t sent = 0;         // state_sample broadcasts (hello + triggers + heartbeats + attempts)
  std::uint64_t suppressed = 0;   // samples that did not trigger
  std::uint64_t attempts = 0;     // of the sent ones: periodic attempts while β_i = 1 (14), counted by (31)
  std::uint64_t missing_attempts = 0;  // periodic attempts while β_i = 0 but a source sample is missing
  std::uint64_t heartbeats = 0;   // of the sent ones: FleetConfig::follower_heartbeat
  std::uint64_t estimates_sent = 0;
  double discarded_share = 0.0;   // suppressed / samples
  double min_inter_event = 0.0;   // s, between consecutive state_sample broadcasts
  double mean_inter_event = 0.0;  // s
  double peak_abs_position_error = 0.0;  // m, over the whole run
  double peak_abs_velocity_error = 0.0;  // m/s
  double final_abs_position_error = 0.0;
  double final_abs_velocity_error = 0.0;
  double peak_abs_demand = 0.0;   // m/s^2, |u| demanded by (19)
  double peak_abs_applied = 0.0;  // m/s^2, after force limits
  double min_spacing = std::numeric_limits<double>::infinity();  // m, S_{i-1} - S_i
  double final_abs_disturbance_error = 0.0;  // |F (d - d̂)| at the end, m/s^2
  std::uint64_t beta_changes = 0;
  std::uint64_t false_alarms = 0;    // β set to 1 while the train was connected
  std::uint64_t cut_offs = 0;        // onsets of the ground-truth cut-off
  double max_detection_delay = 0.0;  // s, onset of the cut-off -> β = 1 (over detected onsets)
  std::uint64_t missed_detections = 0;
  // Exact detector record: every change of β_i (net::IdentificationDetector::changes(), with
  // the ground truth at that instant) and the ground-truth cut-off intervals; from them:
  std::vector<net::BetaChange> beta_log;
  std::vector<CutOffInterval> cut_off_intervals;
  std::uint64_t true_alarms = 0;  // β set to 1 while truly cut off
  // Per cut-off interval that was detected, in order: its start -> the first β = 1 within it
  // (0 if β was already 1 at the start). Intervals without β = 1 count in missed_detections.
  std::vector<double> detection_delays;
  double flagged_time = 0.0;  // s with β_i = 1, up to the run's end (or divergence)
};

}  // namespace railcosim::trains
