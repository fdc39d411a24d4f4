#pragma once
// What the fleets (platoons) of one simulation share: the linear parts of their followers'
// models, built once per distinct set of inputs, and the outbox of the sampling instant being
// ticked (each fleet empties it before its tick returns). Not thread-safe: one per simulation,
// which runs its fleets on one thread; it must outlive them.
#include "trains/follower_dynamics.h"
#include "trains/outbox.h"

namespace railcosim::trains {

struct FleetShared {
  FollowerModelCache models;
  Outbox outbox;
};

}  // namespace railcosim::trains
