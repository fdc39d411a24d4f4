#pragma once
// What a follower agent decides at one sampling instant (trains::Agent::decide): what to send
// and what to record. The caller broadcasts and records; the agent has already updated itself
// (memory, statistics) as if the messages were sent.
#include <cstdint>
#include <optional>

#include "net/messages.h"

namespace railcosim::trains {

struct Decision {
  enum class Action : std::uint8_t {
    none,        // no AMETS evaluation: not every source heard yet
    suppressed,  // evaluated, no trigger (a discarded packet)
    hello,       // the first instant: the state is announced unconditionally
    trigger,     // eq. (12) fired (or the first sample)
    attempt,     // periodic attempt while β_i = 1 (eq. 14)
  };
  Action action = Action::none;
  // Set iff sends(): the state sample, then the estimate, both sampled at the instant.
  // (Optional also keeps the per-instant Decision cheap: nothing to fill when nothing is sent.)
  std::optional<net::StateSample> sample;
  std::optional<net::Estimate> estimate;
  double h = 0.0;          // h_i of eq. (12) (trigger; 0 for the first sample and attempts)
  double threshold = 0.0;  // ϱ_i
  // A change of β_i at this instant, for the event record.
  struct BetaChange {
    bool beta = false;
    bool truly_cut_off = false;
    double best = 0.0;  // I_i
  };
  std::optional<BetaChange> beta_change;

  bool sends() const {
    return action == Action::hello || action == Action::trigger || action == Action::attempt;
  }
};

}  // namespace railcosim::trains
