#pragma once
// What a follower agent counts during a run (trains::Agent), kept apart from its state: nothing
// here influences a decision.
#include <cstdint>

#include "core/time.h"
#include "trains/follower_summary.h"

namespace railcosim::trains {

struct AgentStatistics {
  FollowerSummary summary;  // counters and peaks; the derived fields are filled by Agent::summary
  double iet_sum = 0.0;     // s, sum of inter-event times
  std::uint64_t iet_n = 0;
  // Ground-truth cut-off tracking (with a detector).
  bool truth_prev = false;
  bool awaiting_detection = false;
  core::Time cut_onset;
};

}  // namespace railcosim::trains
