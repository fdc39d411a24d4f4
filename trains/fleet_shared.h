#pragma once
// What the fleets (platoons) of one simulation share: the linear parts of their followers'
// models, built once per distinct set of inputs, and the outbox of the sampling instant being
// ticked (each fleet empties it before its tick returns). Not thread-safe: one per simulation,
// which runs its fleets on one thread; it must outlive them.
#include <span>
#include <vector>

#include "trains/follower_dynamics.h"
#include "trains/outbox.h"

namespace railcosim::trains {

class Agent;

struct FleetShared {
  FollowerModelCache models;
  Outbox outbox;
  // Each fleet's agents in the order the fleets were built, which is the order of their ticks at
  // an instant: during its tick a fleet asks the cache for the next fleet's agents, a part per
  // agent of its own (Fleet::Impl::tick). prefetch_state reads the next agents' block pointers,
  // so a span must stay valid while listed: a fleet's agents are never resized after the span is
  // taken, and a destroyed fleet leaves an empty span.
  std::vector<std::span<const Agent>> agents_by_fleet;
  std::size_t agent_bytes = 0;  // the agents' own bytes, all fleets
  // The fleets ask for their agents ahead of use (Agent::prefetch_object/prefetch_state) only
  // when agent_bytes exceeds this: beyond a core's L2 an instant no longer finds the agents in
  // cache (10^4 trains: 14 MB, more with their heap blocks), below it the hints are pure
  // overhead (the paper case's 3 agents: +6.5 % of its event loop's instructions; the per-agent
  // check that remains costs ~1 %). A hint: results never depend on it.
  std::size_t prefetch_above_bytes = std::size_t{1} << 20;
};

}  // namespace railcosim::trains
