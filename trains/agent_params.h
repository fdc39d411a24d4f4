#pragma once
// What a follower agent is built from and never changes during a run (trains::Agent). The fleet
// derives it from its FleetConfig (trains::agent_params in fleet.h); another driver (a live
// endpoint, a test) may fill it by hand.
#include <cstddef>
#include <optional>
#include <vector>

#include "core/time.h"
#include "net/identification_detector.h"
#include "net/message.h"
#include "trains/follower_dynamics.h"

namespace railcosim::trains {

struct AgentParams {
  net::NodeId id = 1;
  // Whose state samples θ_i uses (eq. 10): N_i, plus 0 (the leader) if a_i0 = 1, in the
  // topology's order. Followers among them also send estimates (one observer slot each, in order).
  std::vector<net::NodeId> sources;
  // Dynamics, observers and controller (follower_dynamics.h). model.degree is l̄_ii,
  // model.n_neighbours the follower sources, model.feedforward whether a0 is relayed and used,
  // model.gains.c = AMETS's C, model.offset = i s.
  FollowerModelSpec model;
  core::Time start;                                     // the run's start: the models' t = 0
  core::Time sampling_period = core::milliseconds(1);  // h
  double max_substep = 0.5e-3;                          // s, see FleetConfig::max_substep
  double initial_position = 0.0;  // S_i(0), m (without the offset)
  double initial_velocity = 0.0;  // v_i(0), m/s
  Vec2 initial_disturbance = {0.0, 0.0};  // d_i(0), the harmonic gust's state
  std::size_t memory = 1;                 // AMETS memory length m at the start
  // The section 3.1 detector (none: β_i = 0 always) and the instant its first window counts from.
  std::optional<net::IdentificationParams> identification;
  core::Time detector_armed_from;
  // AttackObserver::open_loop: while β_i = 1 the state observer runs without correction.
  bool open_loop_under_attack = false;
  // InformationModel::paper: the driver calls Agent::inform() at every instant; delivered
  // samples, leader states and estimates are then ignored (identification is still used).
  bool paper_information = false;
  // network information: neighbour estimates are predicted with the neighbour's closed loop
  // including its correction (A − BK − l̄_jj LC, input L q_j) instead of e^{(A−BK)τ} alone;
  // source_degrees[slot] = l̄_jj of that follower source.
  bool predict_neighbour_correction = false;
  std::vector<double> source_degrees;
  core::Time max_sample_age;  // 0: no limit (FleetConfig::max_sample_age)
  core::Time heartbeat;       // 0: none (FleetConfig::follower_heartbeat)
};

}  // namespace railcosim::trains
