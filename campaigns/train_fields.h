#pragma once
// The per-follower numbers a campaign records, as one list of (column name, field): the
// database's schema, inserts, reads and runs.csv, and the MPI codec all walk it, so they cannot
// drift apart when outputs::TrainNumbers gains a field.
#include "outputs/run_record.h"

namespace railcosim::campaigns {

// Every TrainNumbers field but the id, in column order. Numbers is TrainNumbers, const or not.
template <class Numbers, class F>
void for_each_train_field(Numbers& t, F&& f) {
  f("samples", t.samples);
  f("packets_sent", t.packets_sent);
  f("packets_suppressed", t.packets_suppressed);
  f("suppressed_ratio", t.suppressed_ratio);
  f("packets_copies", t.packets_copies);
  f("packets_delivered", t.packets_delivered);
  f("dropped_attack", t.packets_dropped.attack);
  f("dropped_loss", t.packets_dropped.loss);
  f("dropped_queue", t.packets_dropped.queue);
  f("dropped_failure", t.packets_dropped.failure);
  f("attempts_under_attack", t.attempts_under_attack);
  f("min_inter_event_s", t.min_inter_event_s);
  f("mean_inter_event_s", t.mean_inter_event_s);
  f("peak_abs_position_error_m", t.peak_abs_position_error_m);
  f("final_abs_position_error_m", t.final_abs_position_error_m);
  f("peak_abs_velocity_error_mps", t.peak_abs_velocity_error_mps);
  f("final_abs_velocity_error_mps", t.final_abs_velocity_error_mps);
  f("peak_abs_acceleration_demand_mps2", t.peak_abs_acceleration_demand_mps2);
  f("min_spacing_m", t.min_spacing_m);
  f("true_alarms", t.detector.true_alarms);
  f("false_alarms", t.detector.false_alarms);
  f("missed_detections", t.detector.missed_detections);
  f("detection_delays_s", t.detector.detection_delays_s);
  f("flagged_time_s", t.detector.flagged_time_s);
}

}  // namespace railcosim::campaigns
