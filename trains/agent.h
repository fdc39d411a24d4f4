#pragma once
// One follower of section 3 as a steppable agent: AMETS (eqs. 10-14), the corrected state
// observer (15), the disturbance observer and the controller (19), and its side of the
// identification protocol (section 3.1). It never touches a network or a scheduler: a driver
// (trains::Fleet, a test, a live endpoint) calls, at every sampling instant t = start + k h,
//   agent.propagate(t, k > 0);                   // z from t - h to t, received estimates applied
//   agent.inform(t, k, value);                   // paper information model only: each source
//   agent.observe(leader, ahead, limit);         // statistics, divergence check (optional)
//   Decision d = agent.decide(t, amets, ϑ, cut_off);   // what to send, what to record
//   if (relay opportunity) relay = agent.identification_relay(t);  // τ_I ticks (on_change: all)
// and agent.receive(now, message) for every message delivered to it in between. Messages the
// agent decides to send at t are taken as sent at t (the driver broadcasts them); what it
// receives is used from the next instant on.
//
// Parts, kept apart: params() (AgentParams, immutable), state() (AgentState plus the detector
// node and the models), statistics() (AgentStatistics, write-only for the decisions).
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include <Eigen/Dense>

#include "net/identification_node.h"
#include "net/message.h"
#include "trains/agent_decision.h"
#include "trains/agent_params.h"
#include "trains/agent_state.h"
#include "trains/agent_statistics.h"
#include "trains/all_finite.h"
#include "trains/amets.h"
#include "trains/follower_dynamics.h"
#include "trains/leader_profile.h"

namespace railcosim::trains {

class Agent {
 public:
  // With a cache, followers with equal linear inputs share their model's matrices.
  explicit Agent(AgentParams params, FollowerModelCache* cache = nullptr);
  Agent(Agent&&) noexcept;
  Agent& operator=(Agent&&) noexcept;
  ~Agent();

  // Advances z from t - h to t (unless step is false: the first instant), then applies the
  // estimates received since the last instant (predicted to t) and the newest â0.
  void propagate(core::Time t, bool step);
  // A message delivered at `now` (from any source; those the agent does not use are ignored).
  // With params().paper_information only identification content is used.
  void receive(core::Time now, const net::Message& message);
  // The `paper` information model: source `index` (into params().sources) as it is at instant t,
  // taken as if delivered instantly; called after propagate(t) and before decide(t) for every
  // source whose link is up. A follower source also gives its estimate x̂_j(t).
  struct SourceValue {
    double position = 0.0, velocity = 0.0;  // x_j(t) (the leader: S_0, v_0)
    double acceleration = 0.0;              // â0 as the source knows it (0 without feed-forward)
    std::optional<core::Time> acceleration_at;  // the leader instant â0 comes from
    std::optional<Vec2> estimate;           // x̂_j(t), followers only
  };
  void inform(core::Time t, std::size_t index, const SourceValue& value);
  // Tracking statistics against the leader's true kinematics at this instant; `ahead` is the
  // position S_{i-1} of the train ahead and becomes this train's S_i. Returns false if the state
  // is not finite or |S_i + i s - S_0| > divergence_limit (then nothing is recorded; the fleet
  // tells the two apart for FleetSummary::non_finite_train).
  bool observe(const LeaderKinematics& leader, double& ahead, double divergence_limit);
  // Whether decide() at this instant evaluates the detector (and so needs the ground truth).
  bool evaluates_detector() const;
  // AMETS at sampling instant t with the parameters in force; truly_cut_off is the ground truth
  // (used only for statistics and the record). Updates the memory and the held inputs. `amets`
  // must be the parameters of the last apply_amets (or, before any, of every call so far): the
  // agent keeps θ_mem under their weights (AgentState::theta_mem).
  Decision decide(core::Time t, const AmetsParams& amets, core::Time hybrid_period,
                  bool truly_cut_off);
  // At a relay opportunity t (a τ_I tick; every instant under on_change), after decide(t): the
  // identification relay to broadcast, if the policy relays (a train that sent a state sample
  // at t counts as triggering).
  std::optional<net::Identification> identification_relay(core::Time t);
  // New AMETS parameters from this instant on: the memory keeps its newest samples and θ_mem is
  // re-weighted at once.
  void apply_amets(const AmetsParams& amets);
  // Sampled control only (AgentParams::model.sampled_control): the value the controller holds
  // over [t, t + h), set after decide(t): FollowerModel::control_law(state().z) or an external
  // controller's answer.
  void hold_control(double u);
  // Hints, no effect on results: ask the cache for what the next instant reads, so that a driver
  // can overlap the misses of many agents (at 10^4 trains the agents do not fit in the cache).
  // prefetch_object: this object's own bytes (no load); prefetch_state: its state's heap blocks
  // (loads their addresses from this object, so best after prefetch_object had time).
  void prefetch_object() const;
  void prefetch_state() const;
  // prefetch_object in kPrefetchParts parts (part 0 .. kPrefetchParts - 1), so that a driver can
  // spread the requests over its work instead of issuing ~23 at once per agent.
  static constexpr int kPrefetchParts = 3;
  void prefetch_object_part(int part) const;

  net::NodeId id() const { return params_.id; }
  const AgentParams& params() const { return params_; }
  const AgentState& state() const { return state_; }
  const AgentStatistics& statistics() const { return stats_; }
  const FollowerModel& model() const { return model_; }
  const net::IdentificationNode* identification() const {
    return identification_ ? &*identification_ : nullptr;
  }
  // The follower's summary for a run started at params().start that ended at run_end (time
  // since the start).
  FollowerSummary summary(core::Time run_end) const;

 private:
  bool heard_every_source() const;
  // propagate()'s neighbour-estimate part with predict_neighbour_correction.
  void propagate_predicted(core::Time t, bool step);
  // Some source's sample is older than params().max_sample_age: θ_i counts as missing.
  bool sample_missing(core::Time t) const;
  // θ_i (eq. 10) at t with the train's own x_i = own and every source's sample predicted to t.
  Vec2 theta(core::Time t, const Vec2& own) const;
  void take_a0(double a0, std::optional<core::Time> at);
  void fill_memory(const Vec2& theta, const AmetsParams& amets);
  net::StateSample sample_now(core::Time t);
  net::Estimate estimate_now() const;
  void count_sent(core::Time t);
  std::optional<Decision::BetaChange> evaluate_detector(core::Time t, bool truly_cut_off);
  void store(const Vec2& theta, const AmetsParams& amets);

  AgentParams params_;
  // Inline: read at every instant, next to the rest of the agent; reads params_.model (no copy).
  // A new member must be added to the move constructor and assignment too.
  FollowerModel model_;
  std::unique_ptr<FollowerModel> model_cut_;  // open_loop_under_attack, used while β_i = 1
  std::vector<int> slot_of_source_;           // observer slot of each source (-1: the leader)
  Eigen::Matrix2d closed_loop_;               // A - B K
  Eigen::Matrix2d closed_loop_h_;             // e^{(A - BK) h}
  // Per slot, with predict_neighbour_correction: G_j and e^{G_j h} (shared through the cache).
  std::vector<std::shared_ptr<const NeighbourPredictor>> predictors_;
  AgentState state_;
  std::optional<net::IdentificationNode> identification_;
  AgentStatistics stats_;
};


// Inline: called for every agent at every sampling instant (the fleet's hot loop).
inline void Agent::propagate(core::Time t, bool step) {
  Eigen::VectorXd& z = state_.z;
  if (step) {
    const double t_prev = (t - params_.start).seconds() - params_.sampling_period.seconds();
    (state_.beta && model_cut_ ? *model_cut_ : model_).step(z, t_prev);
  }
  const FollowerLayout& ly = model_.layout();
  if (!predictors_.empty()) {
    propagate_predicted(t, step);
    if (params_.model.feedforward) z(ly.a0()) = state_.a0;
    return;
  }
  for (std::size_t j = 0; j < state_.slots.size(); ++j) {
    PendingEstimate& p = state_.slots[j].pending;
    if (!p.pending) continue;
    const core::Time tau = t - p.at;
    const Eigen::Matrix2d phi = tau == params_.sampling_period
                                    ? closed_loop_h_
                                    : Eigen::Matrix2d(matrix_exponential(closed_loop_ * tau.seconds()));
    const Eigen::Vector2d est = phi * Eigen::Vector2d(p.x0, p.x1);
    z(ly.neighbour(static_cast<int>(j))) = est(0);
    z(ly.neighbour(static_cast<int>(j)) + 1) = est(1);
    state_.slots[j].applied_at = p.at;
    p.pending = false;
  }
  if (params_.model.feedforward) z(ly.a0()) = state_.a0;
}

inline void Agent::prefetch_object() const {
  const auto* self = reinterpret_cast<const char*>(this);
  for (std::size_t b = 0; b < sizeof(Agent); b += 64) __builtin_prefetch(self + b);
}

inline void Agent::prefetch_object_part(int part) const {
  constexpr std::size_t kLines = (sizeof(Agent) + 63) / 64;
  const auto* self = reinterpret_cast<const char*>(this);
  const std::size_t first = kLines * static_cast<std::size_t>(part) / kPrefetchParts;
  const std::size_t last = kLines * static_cast<std::size_t>(part + 1) / kPrefetchParts;
  for (std::size_t l = first; l < last; ++l) __builtin_prefetch(self + 64 * l);
}

inline void Agent::prefetch_state() const {
  const auto* z = reinterpret_cast<const char*>(state_.z.data());
  for (std::size_t b = 0; b < static_cast<std::size_t>(state_.z.size()) * sizeof(double); b += 64) {
    __builtin_prefetch(z + b);
  }
  __builtin_prefetch(state_.latest.data());
  __builtin_prefetch(state_.slots.data());
}

inline bool Agent::observe(const LeaderKinematics& lk, double& ahead, double divergence_limit) {
  const Eigen::VectorXd& z = state_.z;
  const double pe = z(0) - lk.position;
  const double ve = z(1) - lk.velocity;
  if (!all_finite(z.data(), static_cast<std::size_t>(z.size())) || std::abs(pe) > divergence_limit) return false;
  FollowerSummary& s = stats_.summary;
  s.peak_abs_position_error = std::max(s.peak_abs_position_error, std::abs(pe));
  s.peak_abs_velocity_error = std::max(s.peak_abs_velocity_error, std::abs(ve));
  s.final_abs_position_error = std::abs(pe);
  s.final_abs_velocity_error = std::abs(ve);
  const double u = model_.demand(z);
  s.peak_abs_demand = std::max(s.peak_abs_demand, std::abs(u));
  s.peak_abs_applied = std::max(s.peak_abs_applied, std::abs(model_.applied(z, u)));
  const double pos = z(0) - params_.model.offset;
  s.min_spacing = std::min(s.min_spacing, ahead - pos);
  ahead = pos;
  const Eigen::Vector2d dhat = model_.disturbance_estimate(z);
  const Vec2& f = params_.model.gains.f;
  s.final_abs_disturbance_error = std::abs(f[0] * (z(FollowerLayout::d) - dhat(0)) +
                                           f[1] * (z(FollowerLayout::d + 1) - dhat(1)));
  return true;
}

}  // namespace railcosim::trains
