#pragma once
// The identification-signal DoS detector of the paper's section 3.1, one state object per
// follower.
//
// SIGNAL. The leader emits I0(t) = ln(α·(t+1)) + ε every τ_I, t in seconds since the start of the
// run. We read the paper's "ln α(t+1)" as ln(α·(t+1)) = ln α + ln(t+1): with α > 1, ε > 0 and
// t >= 0 it is > 0 and strictly increasing, as the paper requires (the other reading,
// (ln α)·(t+1), is also positive and increasing; nothing below depends on the choice except the
// values, see identification_signal()). Each follower keeps I_i = the largest value it has
// received (initially 0) and relays it to its listeners according to the RelayPolicy.
//
// β RULE (paper, section 3.1, with its three "failure to update" cases):
//   * a received value larger than I_i updates I_i and sets β_i = 0 (a path to the leader works);
//   * if I_i has not increased during (t0, t0 + W], where t0 is the last increase (or the start
//     of the run) and W = detection_window() = τ_I + guard, then β_i = 1 once that closed window
//     is over: evaluate(t) returns 1 iff t - t0 > W. The right end is included because a relay
//     sent exactly τ_I after the previous one must count; so the earliest instant at which β can
//     be 1 is deadline() = t0 + W + 1 ns (the first instant after the window);
//   * a neighbour that is not triggering still relays (case 3), so a connected train keeps
//     seeing increases and is not flagged.
// With the paper's W = τ_I (guard = 0) this is exact only when every hop delivers with zero
// jitter; on a network with delay variation d_max - d_min per path, choose guard >= that
// variation (see docs/model.md §4 for where the paper's 0 % false-positive claim holds).
//
// USE FROM AN EVENT LOOP (all calls with non-decreasing t; nothing here schedules events):
//   * Phase::delivery: on_signal(t, value) for every identification value delivered to the train
//     (also for a value piggy-backed on a state sample under RelayPolicy::piggyback);
//   * Phase::control, at each sampling instant (and/or at deadline(), which the caller may
//     schedule): evaluate(t, truly_cut_off) -> β_i(t). `truly_cut_off` is the ground truth from
//     the network (DeliveryModel::reaches_leader), used only for the record and statistics;
//   * at each relay opportunity (a τ_I tick, or any control instant for on_change):
//     if (should_relay(t, triggering_now)) { send best(); mark_relayed(t); }
// The object holds no reference to the scheduler or the network; it is a plain value.
#include <cstdint>
#include <vector>

#include "core/time.h"
#include "net/message.h"

namespace railcosim::net {

// When a follower forwards the largest identification value it has received.
enum class RelayPolicy : std::uint8_t {
  when_not_triggering,  // paper: at each τ_I tick, only if the train is not triggering then
  always,               // at every τ_I tick, whether triggering or not
  on_change,            // whenever best() has grown since the last relay (at any control instant)
  piggyback,            // as when_not_triggering, and every triggered state sample carries best()
};
const char* to_string(RelayPolicy policy);

struct IdentificationParams {
  double alpha = 2.0;        // α > 1
  double epsilon = 0.1;      // ε > 0
  core::Time tau_i = core::milliseconds(50);  // τ_I: emission / relay period (scenario default)
  core::Time guard = core::Time::zero();      // extra tolerance added to τ_I for delay jitter
  // The first window starts at start + warmup: the signal needs about depth x (τ_I + one delivery
  // time) to reach a train `depth` hops from the leader after the start, and with I_i = 0 and
  // no warm-up the paper's rule would flag distant trains during that time.
  core::Time warmup = core::Time::zero();
  RelayPolicy policy = RelayPolicy::when_not_triggering;
  // On-air size of one identification message (ETCS-like header + one value); see GsmrConfig.
  std::uint32_t size_bytes = 0;  // 0 = let the delivery model choose its default size

  core::Time detection_window() const { return tau_i + guard; }
  // Throws std::invalid_argument naming the offending parameter.
  void validate() const;
};

// I0(t) = ln(alpha * (t_seconds + 1)) + epsilon.
double identification_signal(const IdentificationParams& params, core::Time t);

// One change of β_i, with the ground truth at that instant.
struct BetaChange {
  core::Time time;
  NodeId train = 0;
  bool beta = false;           // new value of β_i
  bool truly_cut_off = false;  // ground truth at `time` (network reachability from the leader)
  double best = 0.0;           // I_i at `time`
};

// Counts over every evaluate() call: (β, truth) pairs.
struct DetectorCounts {
  std::uint64_t evaluations = 0;
  std::uint64_t true_positive = 0;   // β = 1, cut off
  std::uint64_t false_positive = 0;  // β = 1, connected
  std::uint64_t true_negative = 0;   // β = 0, connected
  std::uint64_t false_negative = 0;  // β = 0, cut off
  // Rising edges of β (0 -> 1): while the train is cut off (a detection) or connected (a false
  // alarm). β = 1 evaluations just after an attack ends (recovery lag) count as false_positive
  // above but are not false alarms.
  std::uint64_t detections = 0;
  std::uint64_t false_alarms = 0;
  std::uint64_t signals_received = 0;
  std::uint64_t increases = 0;
  std::uint64_t relays = 0;
};

class IdentificationDetector {
 public:
  // The first detection window counts from start + params.warmup.
  IdentificationDetector(NodeId train, IdentificationParams params,
                         core::Time start = core::Time::zero());

  // A value received at t. Returns true if it increased best(); the next evaluate() then
  // returns 0. (β itself changes only in evaluate(), so that every change carries its truth.)
  bool on_signal(core::Time t, double value);
  // β_i(t): 1 (true) if no increase during the last detection window. Records a BetaChange when
  // β changes and counts the (β, truth) pair.
  bool evaluate(core::Time t, bool truly_cut_off = false);
  // The first instant at which β becomes 1 unless an increase arrives first:
  // last_increase() + W + 1 ns.
  core::Time deadline() const {
    return last_increase_ + params_.detection_window() + core::nanoseconds(1);
  }

  // Relay decision at a relay opportunity t (see RelayPolicy). Does not change state.
  bool should_relay(core::Time t, bool triggering_now) const;
  // Records that best() was sent at t.
  void mark_relayed(core::Time t);
  // Whether a triggered state sample should carry best() (RelayPolicy::piggyback).
  bool piggyback() const { return params_.policy == RelayPolicy::piggyback; }

  NodeId train() const { return train_; }
  double best() const { return best_; }
  bool beta() const { return beta_; }
  core::Time last_increase() const { return last_increase_; }
  // Time of the last mark_relayed() (the start time before the first one), and whether any.
  core::Time last_relay() const { return last_relay_time_; }
  bool relayed() const { return relayed_once_; }
  const IdentificationParams& params() const { return params_; }
  const std::vector<BetaChange>& changes() const { return changes_; }
  const DetectorCounts& counts() const { return counts_; }

 private:
  NodeId train_;
  IdentificationParams params_;
  double best_ = 0.0;
  double last_relayed_ = 0.0;
  core::Time last_increase_;
  core::Time last_relay_time_;
  bool relayed_once_ = false;
  bool beta_ = false;
  std::vector<BetaChange> changes_;
  DetectorCounts counts_;
};

}  // namespace railcosim::net
