#pragma once
// The closed loop of section 3: one kinematic leader and N followers, each with AMETS (eqs.
// 10-14), the corrected state observer (15), a disturbance observer (16-17 or a local form) and
// the controller (19), talking only through a net::DeliveryModel. See docs/model.md §2.
//
// USE
//   core::SimContext ctx(seed);
//   net::IdealNetwork network(ctx.scheduler, config.topology);   // or the GSM-R model
//   trains::Fleet fleet(ctx, network, config);                   // validates, attaches, schedules
//   ctx.scheduler.run_until(config.duration);                    // or fleet.run()
//   trains::FleetSummary s = fleet.summary();
// A Fleet holds references to ctx and the network; it owns no global state, so independent
// (ctx, network, fleet) triples run in parallel threads. No I/O: results are the RecordTables in
// ctx.recorder (names below, prefixed with config.table_prefix), the packet log and summary().
//
// WHAT HAPPENS AT ONE SAMPLING INSTANT t = k h (one Phase::control event for the whole fleet):
//   1. every follower propagates its augmented state from t - h to t (follower_dynamics.h) and
//      applies the estimates received since the last instant (predicted to t); with
//      InformationModel::paper it then gets its sources' current states and estimates instead
//      (Agent::inform, over the links DeliveryModel::link_up says are up);
//   2. the leader broadcasts its state [S0, v0, a0] if its receivers' prediction would be off
//      by more than the tolerances or the heartbeat period has elapsed;
//   3. every follower measures x_i(t), forms θ_i(t) (eq. 10) from its latest neighbour samples
//      predicted to t, evaluates β_i(t) (detector), and decides by AMETS (12)-(14) (t_0: the
//      hello, whose θ_i(t_0) fills the memory); a trigger stores θ_i in the memory (only while
//      β_i = 0 and no sample is older than max_sample_age) and sends a net::StateSample
//      {x_i, â0 and its stamp, I_i if piggy-backed} and a net::Estimate {x̂_i, q_i};
//   4. the held inputs θ_mem, ψ, â0 of the next interval are set;
//   5. at a τ_I tick, the leader's I0 and the followers' relays (net/identification_node.h).
// Each follower is a trains::Agent (agent.h) that decides without touching the network; the
// fleet schedules the agents, broadcasts what they decided in the order leader, followers 1..N,
// identification (which fixes the message ids) and records the instant's packet-log rows.
// Messages sent at t are delivered by the network (at t for the ideal network) and used from the
// next instant on: one sampling period of processing latency, the same for every network.
// Tables: "<prefix>series" (every record_period: t, train, position, velocity, errors, demand,
// applied acceleration, force, threshold, β, estimates, disturbance and its estimate) and
// "<prefix>events" (triggers, periodic attempts under β = 1, β changes, hellos).
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/sim_context.h"
#include "net/delivery_model.h"
#include "net/identification_detector.h"
#include "net/packet_log.h"
#include "net/topology.h"
#include "trains/agent.h"
#include "trains/agent_params.h"
#include "trains/amets.h"
#include "trains/control_request.h"
#include "trains/fleet_shared.h"
#include "trains/follower_dynamics.h"
#include "trains/follower_summary.h"
#include "trains/leader_profile.h"
#include "trains/train_model.h"

namespace railcosim::trains {

// How the forced leader's acceleration (which violates eq. 8) reaches the followers.
enum class LeaderAcceleration {
  feedforward,    // the leader broadcasts a0; followers relay it and add it to u (default)
  unknown_input,  // nobody knows a0: followers predict the leader at constant speed (eq. 8)
};
const char* to_string(LeaderAcceleration mode);

// What the state observer does while β_i = 1 (communication interrupted).
enum class AttackObserver {
  memory,     // the paper's eq. (15): correction with the memory frozen at the last success t_s
  open_loop,  // no correction: x̂ is predicted with its nominal closed loop (dead reckoning)
};
const char* to_string(AttackObserver mode);

// Where θ_i (eq. 10) and the neighbours' estimates in θ̂_i (below eq. 15) come from.
enum class InformationModel {
  network,  // only what messages deliver: samples at the neighbours' triggers, predicted (default)
  paper,    // the paper's analysis: the sources' current values at every sampling instant, over
            // every link that is up (DeliveryModel::link_up); a cut link cuts the information
};
const char* to_string(InformationModel mode);

// How the network model predicts a neighbour's estimate x̂_j between its messages.
enum class EstimatePrediction {
  closed_loop,  // A − BK − l̄_jj LC with the correction input q_j sent with x̂_j (default)
  nominal,      // A − BK: the neighbour's correction term dropped (before issue 14)
};
const char* to_string(EstimatePrediction mode);

// When the controller's output changes.
enum class ControlHold {
  continuous,  // u = -K x̂ - F d̂ (+ â_0) acts continuously, as in eq. (19) (default)
  sampled,     // u is evaluated at each sampling instant and held until the next (zero-order
               // hold: a digital controller; what an external controller in the loop can do)
};
const char* to_string(ControlHold mode);

struct FollowerConfig {
  TrainParams train;
  double initial_position = 0.0;  // S_i(0), m (the paper's "x_i(0)" first entry, see docs)
  double initial_velocity = 0.0;  // v_i(0), m/s
  HarmonicGust harmonic;          // eq. (6); the DOB of this train is built for harmonic.chi
  std::vector<CosineGust> cosine_gusts;  // eq. (5)
};

// A change of the AMETS parameters during a run (scenario timeline `set`): the whole new
// parameter set and ϑ, effective from the first sampling instant t >= at (see Fleet::set_amets).
struct AmetsChange {
  core::Time at;
  AmetsParams amets;
  core::Time hybrid_period;
};

struct FleetConfig {
  net::Topology topology = net::Topology::chain(3);  // must be the network's topology
  std::vector<FollowerConfig> followers;              // one per follower 1..N
  LeaderProfile leader;
  double spacing = 8000.0;  // s of eq. (4), m
  LineProfile line;
  TrainMode mode = TrainMode::ideal;
  ControlGains gains;
  DobMode dob = DobMode::local;
  LeaderAcceleration leader_acceleration = LeaderAcceleration::feedforward;
  AmetsParams amets;
  core::Time sampling_period = core::milliseconds(1);  // h: AMETS evaluation grid
  core::Time hybrid_period = core::milliseconds(40);   // ϑ of eq. (14), paper section 4
  AttackObserver attack_observer = AttackObserver::memory;
  InformationModel information = InformationModel::network;
  // network model: how a neighbour's estimate x̂_j moves between its messages.
  EstimatePrediction estimate_prediction = EstimatePrediction::closed_loop;
  // network model: a source's sample older than this counts as missing: θ_i is not evaluated on it (AMETS
  // falls back to the periodic attempts of eq. (14), the memory stays frozen) until a newer one
  // arrives. Default 2.5 s: the leader's 1 s heartbeat, plus one GSM-R transmission interference
  // period (< 1 s for 99 %, SUBSET-093) and a 0.5 s transfer delay (99 %; docs/sources.md §5). 0 = no limit.
  core::Time max_sample_age = core::milliseconds(2500);
  // network model: a follower that has sent nothing for this long sends its state (a
  // `heartbeat`, stored like a trigger). 0 = none (default: measured, it costs 48 % more packets
  // on the example and overloads a 4.8 kbit/s bearer; docs/model.md §2.2). Not used by the paper
  // model (its information does not depend on messages).
  core::Time follower_heartbeat = core::Time::zero();
  ControlHold hold = ControlHold::continuous;
  // AMETS parameter changes during the run, in time order, each scheduled as a Phase::control
  // engine event at start + at (before the sampling process, so a change at a sampling instant
  // t applies at t). Each must pass the same checks as amets / hybrid_period, with C unchanged.
  std::vector<AmetsChange> amets_changes;
  // The section 3.1 detector. Disabled: β_i = 0 always and no identification traffic.
  // Defaults differ from net::IdentificationParams in two places: the relay policy is `always`
  // (every follower relays its largest value at every τ_I tick), and guard = one sampling
  // period, the fleet's processing latency (a value delivered at t is seen at t + h). With the
  // paper's "relay only when not triggering" (when_not_triggering / piggyback) the increases at
  // a train two hops away arrive irregularly, gaps approach 2 τ_I > W and the detector raises
  // false alarms (measured: ~30 per train per 100 s on the example, docs/paper-reproduction.md).
  // The detector of follower i is armed (hops_i - 1) τ_I after the start, when the first value
  // can have reached it over hops_i relays.
  bool detector = true;
  net::IdentificationParams identification = default_identification();
  static net::IdentificationParams default_identification();
  // Leader broadcasts: when the receivers' prediction would be off by more than these, or
  // after heartbeat since the last broadcast.
  double leader_position_tolerance = 0.1;   // m
  double leader_velocity_tolerance = 0.01;  // m/s
  core::Time leader_heartbeat = core::whole_seconds(1);
  // Lawson-RK4 sub-step bound for the nonlinear residual (realistic mode, 1-cos gusts).
  double max_substep = 0.5e-3;  // s
  core::Time record_period = core::milliseconds(100);  // a multiple of sampling_period; 0 = off
  core::Time duration = core::whole_seconds(100);       // used by run() and summary()
  std::string table_prefix;
  // Added to every train id this fleet records (series, events, packet-log samples): a platoon
  // of several sharing one network and one set of tables (scenarios/platoons.h). 0 = one fleet.
  net::NodeId train_id_offset = 0;
  // A |position tracking error| |S_i + i s - S_0| above this (m), or a non-finite state, stops
  // the fleet and marks the run diverged. 0 = half the spacing, s/2: while every error stays
  // below s/2 the gap S_{i-1} - S_i = s + e_{i-1} - e_i stays positive, so a run that is not
  // marked diverged never had two trains pass each other. (The former default, 1e7 m, was only
  // a numerical blow-up guard: runs with errors of 1e6 m passed as "not diverged".)
  double divergence_limit = 0.0;
  double effective_divergence_limit() const { return divergence_limit > 0.0 ? divergence_limit : 0.5 * spacing; }

  // The paper's section 4 example (chain(3), S = 24000/16000/8000/0 m with s = 8000 m,
  // v = 60/55/65/70 m/s, gusts χ = 1.2/2.3/3.1 with d(0) = [1 1], [4 2.5], [3 1.5]).
  static FleetConfig paper_example();
  // Throws std::invalid_argument with the offending key.
  void validate() const;
};

struct FleetSummary {
  std::vector<FollowerSummary> followers;
  std::uint64_t leader_sent = 0;
  std::uint64_t identification_sent = 0;  // leader emissions and follower relays
  bool diverged = false;
  double diverged_at = 0.0;  // s
  // Set when the fleet diverged because this follower's state became non-finite (NaN or ±inf: a
  // numerical blow-up, e.g. a gain or gust beyond double range); unset when it diverged by a
  // |position error| above the limit. Numbered as FollowerSummary::train (within this fleet;
  // scenarios::Simulation's summary of several platoons makes both global).
  std::optional<net::NodeId> non_finite_train;
  double end_time = 0.0;     // s, the last sampling instant processed
};

// The parameters of follower `follower`'s agent in a fleet built from `config` that starts at
// `start` (what the Fleet constructor gives each agent; config must outlive the agent: the
// model keeps a pointer to config.line).
// `hops`: Topology::hops_from_leader() if the caller has it (else it is computed, O(N + E)).
AgentParams agent_params(const FleetConfig& config, net::NodeId follower, core::Time start,
                         const std::vector<int>* hops = nullptr);

class Fleet {
 public:
  // Validates the config, attaches a receiver for every node and schedules the sampling,
  // identification and recording processes from ctx.now(). Uses network.packet_log() if set,
  // otherwise an own log (then only the sampling decisions are in it).
  // `shared`: what this fleet shares with the other fleets of the same run (the platoons of a
  // scenario): the followers' models' linear parts (1000 platoons of equal trains then build one
  // set of matrix exponentials, not 1000, and step with one set of matrices that stays in the
  // CPU cache) and the outbox of the instant. It must outlive the fleet, and its fleets must run
  // on one thread. Null: the fleet's own.
  Fleet(core::SimContext& ctx, net::DeliveryModel& network, FleetConfig config,
        FleetShared* shared = nullptr);
  ~Fleet();
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  // ctx.scheduler.run_until(start + config.duration), then summary().
  FleetSummary run();
  FleetSummary summary() const;
  const FleetConfig& config() const { return config_; }

  // Replaces the AMETS parameters (ϱ_i, ϱ_M, γ, ω, threshold law) and ϑ from the next sampling
  // instant on (the first one >= now, if it has not been processed yet). A new memory length
  // keeps the newest samples (TriggerMemory::resized); θ_mem is re-weighted at once, so the
  // observer input of eq. (15) jumps with the weights. Throws std::invalid_argument if the new
  // values fail FleetConfig::validate()'s checks or change C (the observer is built for it).
  void set_amets(const AmetsParams& amets, core::Time hybrid_period);
  // With ControlHold::sampled: `source` gives follower's held control value at every sampling
  // instant (after its decision), instead of the internal law. Throws std::invalid_argument
  // without sampled control or for a node that is not a follower.
  void set_control_source(net::NodeId follower, ControlSource source);
  // The parameters in force (after every change applied so far).
  const AmetsParams& amets() const;
  core::Time hybrid_period() const;
  const net::PacketLog& packet_log() const;

  // Inspection for tests: follower i's augmented state (follower_dynamics.h layout) and model.
  const Eigen::VectorXd& state(net::NodeId follower) const;
  const FollowerModel& model(net::NodeId follower) const;
  // Follower i's agent (parameters, state, statistics).
  const Agent& agent(net::NodeId follower) const;
  // Train `node`'s position (0 = the leader, at now; a follower at its last sampling instant), m.
  double position(net::NodeId node) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  FleetConfig config_;
};

}  // namespace railcosim::trains
