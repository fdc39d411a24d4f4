#pragma once
// What a follower agent remembers between sampling instants (trains::Agent): its augmented
// state z (follower_dynamics.h layout) and what it has heard and sent.
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "core/time.h"
#include "trains/amets.h"
#include "trains/lazy_threshold.h"

namespace railcosim::trains {

// The newest state sample of one source, predicted to later instants at constant acceleration.
struct NeighbourSample {
  bool valid = false;
  core::Time at;
  double pos = 0.0, vel = 0.0, acc = 0.0;
};

// An estimate x̂_j received since the last sampling instant, applied (predicted) at the next.
struct PendingEstimate {
  bool pending = false;
  core::Time at;
  double x0 = 0.0, x1 = 0.0;
  double q = 0.0;  // net::Estimate::correction_input
};

// A neighbour's estimate as predicted with its closed loop including the correction
// (AgentParams::predict_neighbour_correction), from its last message on.
struct PredictedEstimate {
  bool active = false;
  Eigen::Vector3d x{0.0, 0.0, 0.0};  // x̂_j and the held correction input q_j
};

// What the agent knows of one follower source's estimate (one observer slot), kept together:
// the three are read at every instant, from one vector (80 B per slot) instead of three.
struct NeighbourSlot {
  PendingEstimate pending;
  core::Time applied_at;      // sample instant of the estimate in the slot
  PredictedEstimate predicted;  // closed-loop prediction only
};

struct AgentState {
  Eigen::VectorXd z;
  std::vector<NeighbourSample> latest;   // one per AgentParams::sources
  std::size_t heard = 0;                 // how many of them are valid (θ needs all)
  std::vector<NeighbourSlot> slots;      // one per follower source (observer slot)
  double a0 = 0.0;                          // â0, the newest leader acceleration known
  std::optional<core::Time> a0_at;          // the leader sample it comes from
  TriggerMemory memory;
  // θ_mem = memory.weighted(ω) under the weights in force, kept where the memory or the weights
  // change (Agent::store, Agent::apply_amets) instead of summed at every instant.
  Vec2 theta_mem{0.0, 0.0};
  bool beta = false;     // β_i at the last evaluation
  bool hello = false;    // the first state sample (at the first instant t_0) was sent
  bool started = false;  // the memory holds θ_i(t_0) (eq. 13: filled at t_0)
  core::Time hello_at;     // t_0
  Vec2 x_start{0.0, 0.0};  // x_i(t_0), for θ_i(t_0) once the sources' t_0 samples arrived
  bool any_sent = false;
  core::Time last_sent;  // instant of the last state sample broadcast
  LazyThreshold threshold;  // ϱ_i at the last evaluation
};

}  // namespace railcosim::trains
