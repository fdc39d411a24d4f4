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
    hello,       // t_0: the first sample, always sent (its θ_i(t_0) fills the memory)
    trigger,     // eq. (12) fired, or the network model's memory fill after the hello is announced
    attempt,     // periodic attempt while β_i = 1 or a source's sample is missing (eq. 14)
    heartbeat,   // nothing sent for FleetConfig::follower_heartbeat (network model); stored
  };
  Action action = Action::none;
  // Set iff sends(): the state sample, then the estimate, both sampled at the instant.
  // (Optional also keeps the per-instant Decision cheap: nothing to fill when nothing is sent.)
  std::optional<net::StateSample> sample;
  std::optional<net::Estimate> estimate;
  double h = 0.0;          // h_i of eq. (12) (trigger; 0 for the first sample and attempts)
  double threshold = 0.0;  // ϱ_i when sends() (otherwise 0: state().threshold has it)
  // A change of β_i at this instant, for the event record.
  struct BetaChange {
    bool beta = false;
    bool truly_cut_off = false;
    double best = 0.0;  // I_i
  };
  std::optional<BetaChange> beta_change;

  bool sends() const {
    return action == Action::hello || action == Action::trigger || action == Action::attempt ||
           action == Action::heartbeat;
  }
};

}  // namespace railcosim::trains
