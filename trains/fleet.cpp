#include "trains/fleet.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/periodic_process.h"
#include "net/identification_node.h"
#include "trains/all_finite.h"
#include "trains/outbox.h"

namespace railcosim::trains {

const char* to_string(LeaderAcceleration mode) {
  switch (mode) {
    case LeaderAcceleration::feedforward: return "feedforward";
    case LeaderAcceleration::unknown_input: return "unknown_input";
  }
  return "unknown";
}

const char* to_string(AttackObserver mode) {
  switch (mode) {
    case AttackObserver::memory: return "memory";
    case AttackObserver::open_loop: return "open_loop";
  }
  return "unknown";
}

const char* to_string(InformationModel mode) {
  switch (mode) {
    case InformationModel::network: return "network";
    case InformationModel::paper: return "paper";
  }
  return "unknown";
}

const char* to_string(EstimatePrediction mode) {
  switch (mode) {
    case EstimatePrediction::closed_loop: return "closed_loop";
    case EstimatePrediction::nominal: return "nominal";
  }
  return "unknown";
}

const char* to_string(ControlHold mode) {
  switch (mode) {
    case ControlHold::continuous: return "continuous";
    case ControlHold::sampled: return "sampled";
  }
  return "unknown";
}

net::IdentificationParams FleetConfig::default_identification() {
  net::IdentificationParams p;
  p.policy = net::RelayPolicy::always;
  p.guard = core::milliseconds(1);
  return p;
}

FleetConfig FleetConfig::paper_example() {
  FleetConfig c;
  c.topology = net::Topology::chain(3);
  c.leader.initial_position = 24000.0;
  c.leader.initial_velocity = 60.0;
  const double s0[3] = {16000.0, 8000.0, 0.0};
  const double v0[3] = {55.0, 65.0, 70.0};
  const double chi[3] = {1.2, 2.3, 3.1};
  const double d0[3][2] = {{1.0, 1.0}, {4.0, 2.5}, {3.0, 1.5}};
  for (int i = 0; i < 3; ++i) {
    FollowerConfig f;
    f.initial_position = s0[i];
    f.initial_velocity = v0[i];
    f.harmonic.chi = chi[i];
    f.harmonic.d0[0] = d0[i][0];
    f.harmonic.d0[1] = d0[i][1];
    c.followers.push_back(f);
  }
  return c;
}

namespace {

// The checks of FleetConfig::validate() that also apply to a change during the run.
void validate_amets(const AmetsParams& amets, core::Time hybrid_period, const FleetConfig& c,
                    const std::string& what) {
  try {
    amets.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
  if (hybrid_period < c.sampling_period) {
    throw std::invalid_argument(what + ": hybrid_period (ϑ) must be >= sampling_period (h)");
  }
  if (c.detector && hybrid_period >= c.identification.tau_i) {
    throw std::invalid_argument(what + ": eq. (14) needs hybrid_period (ϑ) < identification.tau_i");
  }
}

}  // namespace

void FleetConfig::validate() const {
  if (followers.size() != topology.followers()) {
    throw std::invalid_argument("fleet: " + std::to_string(followers.size()) +
                                " followers configured but the topology has " +
                                std::to_string(topology.followers()));
  }
  if (followers.empty()) throw std::invalid_argument("fleet: at least one follower is needed");
  if (sampling_period <= core::Time::zero()) {
    throw std::invalid_argument("fleet.sampling_period (h) must be > 0");
  }
  if (hybrid_period < sampling_period) {
    throw std::invalid_argument("fleet.hybrid_period (ϑ) must be >= sampling_period (h)");
  }
  for (std::size_t i = 0; i < amets_changes.size(); ++i) {
    const AmetsChange& ch = amets_changes[i];
    const std::string what = "fleet.amets_changes[" + std::to_string(i) + "]";
    if (ch.at < core::Time::zero() || (i > 0 && ch.at < amets_changes[i - 1].at)) {
      throw std::invalid_argument(what + ".at must be >= 0 and in time order");
    }
    if (ch.amets.c != amets.c) throw std::invalid_argument(what + ": C cannot change during a run");
    validate_amets(ch.amets, ch.hybrid_period, *this, what);
  }
  if (record_period < core::Time::zero() ||
      (record_period > core::Time::zero() && record_period % sampling_period != core::Time::zero())) {
    throw std::invalid_argument("fleet.record_period must be a multiple of sampling_period");
  }
  if (duration < core::Time::zero()) throw std::invalid_argument("fleet.duration must be >= 0");
  if (!(max_substep > 0.0)) throw std::invalid_argument("fleet.max_substep must be > 0 s");
  if (!(divergence_limit >= 0.0)) throw std::invalid_argument("fleet.divergence_limit must be >= 0 m (0 = spacing)");
  if (!(leader_position_tolerance > 0.0) || !(leader_velocity_tolerance > 0.0) ||
      leader_heartbeat <= core::Time::zero()) {
    throw std::invalid_argument("fleet: leader tolerances and heartbeat must be > 0");
  }
  if (max_sample_age < core::Time::zero() || follower_heartbeat < core::Time::zero()) {
    throw std::invalid_argument("fleet: max_sample_age and follower_heartbeat must be >= 0 (0 = off)");
  }
  amets.validate();
  leader.validate();
  line.validate();
  for (const FollowerConfig& f : followers) f.train.validate();
  if (detector) {
    identification.validate();
    if (identification.tau_i % sampling_period != core::Time::zero()) {
      throw std::invalid_argument(
          "fleet: identification.tau_i must be a multiple of sampling_period (relays happen at "
          "sampling instants)");
    }
    if (identification.guard < sampling_period) {
      throw std::invalid_argument(
          "fleet: identification.guard must be >= sampling_period: a value delivered at t is "
          "seen at the next sampling instant, so a zero guard raises a false alarm every τ_I");
    }
    if (hybrid_period >= identification.tau_i) {
      throw std::invalid_argument("fleet: eq. (14) needs hybrid_period (ϑ) < identification.tau_i");
    }
  }
}

AgentParams agent_params(const FleetConfig& cf, net::NodeId follower, core::Time start,
                         const std::vector<int>* hops) {
  const FollowerConfig& fc = cf.followers.at(follower - 1);
  AgentParams p;
  p.id = follower;
  p.sources = cf.topology.sources_of(follower);
  p.model.gains = cf.gains;
  p.model.gains.c = cf.amets.c;
  p.model.dob = cf.dob;
  p.model.chi = fc.harmonic.chi;
  // l̄_ii = Σ_j a_ij + a_i0: with 0/1 entries and no self-loop (Topology checks both), the
  // number of sources; not read off leader_laplacian(), which builds all N² entries per call.
  p.model.degree = static_cast<double>(p.sources.size());
  p.model.feedforward = cf.leader_acceleration == LeaderAcceleration::feedforward;
  p.model.mode = cf.mode;
  p.model.train = fc.train;
  p.model.line = &cf.line;
  p.model.offset = static_cast<double>(follower) * cf.spacing;
  p.model.cosine_gusts = fc.cosine_gusts;
  p.model.sampled_control = cf.hold == ControlHold::sampled;
  p.start = start;
  p.sampling_period = cf.sampling_period;
  p.max_substep = cf.max_substep;
  p.initial_position = fc.initial_position;
  p.initial_velocity = fc.initial_velocity;
  p.initial_disturbance = {fc.harmonic.d0[0], fc.harmonic.d0[1]};
  p.memory = cf.amets.memory();
  p.paper_information = cf.information == InformationModel::paper;
  p.predict_neighbour_correction = cf.estimate_prediction == EstimatePrediction::closed_loop;
  for (net::NodeId src : p.sources) {
    if (src != net::kLeader) p.source_degrees.push_back(cf.topology.leader_degree(src));
  }
  // Both are network-model remedies; the paper model is the paper's equations (a cut link holds
  // the source's last value, as eq. (15) holds the memory).
  p.max_sample_age = p.paper_information ? core::Time::zero() : cf.max_sample_age;
  p.heartbeat = p.paper_information ? core::Time::zero() : cf.follower_heartbeat;
  if (cf.detector) {
    p.identification = cf.identification;
    const int relays = hops != nullptr ? (*hops)[follower] : cf.topology.hops_from_leader()[follower];
    p.detector_armed_from = start + cf.identification.tau_i * std::max(0, relays - 1);
    p.open_loop_under_attack = cf.attack_observer == AttackObserver::open_loop;
  }
  return p;
}

struct Fleet::Impl {
  Impl(core::SimContext& c, net::DeliveryModel& n, const FleetConfig& cf)
      : ctx(c), network(n), cfg(cf) {}

  ~Impl() {
    for (core::EventId id : change_events) ctx.scheduler.cancel(id);
    if (shared != nullptr) {
      shared->agents_by_fleet[order] = {};
      shared->agent_bytes -= agents.size() * sizeof(Agent);
    }
  }

  core::SimContext& ctx;
  net::DeliveryModel& network;
  const FleetConfig& cfg;
  // AMETS parameters in force, and a change waiting for the next sampling instant.
  AmetsParams amets;
  core::Time hybrid_period;
  std::optional<AmetsChange> staged;
  std::vector<core::EventId> change_events;
  // Only without the network's log: 1000 platoons on one network would otherwise hold 1000
  // empty logs (per-train counters and histograms, ~0.5 KiB per train).
  std::unique_ptr<net::PacketLog> own_log;
  FleetShared own_shared;  // without a simulation's: this fleet's followers share its cache
  net::PacketLog* log = nullptr;
  std::vector<Agent> agents;
  std::vector<std::pair<double, std::optional<core::Time>>> a0_snapshot;  // paper model: â0 per agent
  Outbox* outbox_ = nullptr;  // the shared one (empty between ticks)
  FleetShared* shared = nullptr;  // the simulation's (or own_shared)
  std::size_t order = 0;          // this fleet's index in shared->agents_by_fleet
  core::Time start;
  bool ff = true;
  // Leader.
  bool leader_any = false;
  core::Time leader_at;
  double leader_pos = 0.0, leader_vel = 0.0, leader_acc = 0.0;
  std::uint64_t leader_sent = 0;
  std::uint64_t ident_sent = 0;
  bool diverged = false;
  double diverged_at = 0.0;
  std::optional<net::NodeId> non_finite_train;  // FleetSummary's
  core::Time last_tick;
  bool ticked = false;
  core::RecordTable* series_table = nullptr;  // owned by ctx.recorder; references are stable
  core::RecordTable* events_table = nullptr;
  std::unique_ptr<core::PeriodicProcess> sampler;
  std::unique_ptr<core::PeriodicProcess> recorder;

  Outbox& outbox() { return *outbox_; }

  void event(core::Time t, net::NodeId train, const char* kind, double a, double b) {
    core::RecordTable& ev = *events_table;
    ev.append({core::Cell::of_time(t), core::Cell::of_int(cfg.train_id_offset + train), symbol(kind),
               core::Cell::of_real(a), core::Cell::of_real(b)});
  }
  // The events table's code of `kind` (a string literal), remembered by its address: the
  // table's lookup hashes the text, at every triggered sample (2 % of the scale benchmark's
  // instructions). Codes are still assigned by the table at first use, in the same order.
  core::Cell symbol(const char* kind) {
    for (const auto& [text, code] : symbol_cache) {
      if (text == kind) return code;
    }
    const core::Cell code = events_table->symbol(kind);
    if (symbol_cache.size() < 8) symbol_cache.emplace_back(kind, code);
    return code;
  }
  std::vector<std::pair<const char*, core::Cell>> symbol_cache;

  // The leader's state [S0, v0, a0], if its receivers' prediction would be off by more than
  // the tolerances or the heartbeat has elapsed.
  void leader_step(core::Time t, const LeaderKinematics& k) {
    const double acc = ff ? k.acceleration : 0.0;
    bool send = !leader_any;
    if (!send) {
      const double tau = (t - leader_at).seconds();
      const double pp = leader_pos + leader_vel * tau + 0.5 * leader_acc * tau * tau;
      const double pv = leader_vel + leader_acc * tau;
      send = std::abs(pp - k.position) > cfg.leader_position_tolerance ||
             std::abs(pv - k.velocity) > cfg.leader_velocity_tolerance ||
             t - leader_at >= cfg.leader_heartbeat || acc != leader_acc;
    }
    if (!send) return;
    outbox().send(net::Message::make(net::kLeader, t, net::LeaderState{k.position, k.velocity, acc}));
    outbox().log_sent(net::kLeader, net::MessageKind::state_sample, outbox().last());
    leader_any = true;
    leader_at = t;
    leader_pos = k.position;
    leader_vel = k.velocity;
    leader_acc = acc;
    ++leader_sent;
  }

  // Routes one follower's decision: its messages to the outbox, its events to the record.
  void route(const Agent& ag, const Decision& d, core::Time t) {
    if (d.beta_change) {
      event(t, ag.id(), d.beta_change->beta ? "beta_set" : "beta_clear",
            d.beta_change->truly_cut_off ? 1.0 : 0.0, d.beta_change->best);
    }
    if (d.action == Decision::Action::none) return;
    if (d.action == Decision::Action::suppressed) {
      outbox().log_suppressed(ag.id(), net::MessageKind::state_sample);
      return;
    }
    outbox().send(net::Message::make(ag.id(), t, *d.sample));
    const std::size_t sample = outbox().last();
    outbox().send(net::Message::make(ag.id(), t, *d.estimate));
    outbox().log_sent(ag.id(), net::MessageKind::estimate, outbox().last());
    outbox().log_sent(ag.id(), net::MessageKind::state_sample, sample);
    if (d.action == Decision::Action::hello) {
      event(t, ag.id(), "hello", 0.0, d.threshold);
    } else if (d.action == Decision::Action::heartbeat) {
      event(t, ag.id(), "heartbeat", d.h, d.threshold);
    } else {
      event(t, ag.id(), d.action == Decision::Action::attempt ? "attempt" : "trigger", d.h,
            d.threshold);
    }
  }

  // The leader's I0 (on the τ_I grid) and every follower's relay opportunity (section 3.1),
  // after the instant's samples.
  void identification_step(core::Time t, bool leader_emits) {
    const std::uint32_t size = cfg.identification.size_bytes;
    if (leader_emits) {
      outbox().send(net::Message::make(net::kLeader, t,
                                     net::leader_emission(cfg.identification, start, t), size));
      outbox().log_sent(net::kLeader, net::MessageKind::identification, outbox().last());
      ++ident_sent;
    }
    for (Agent& ag : agents) {
      if (const std::optional<net::Identification> r = ag.identification_relay(t)) {
        outbox().send(net::Message::make(ag.id(), t, *r, size));
        outbox().log_sent(ag.id(), net::MessageKind::identification, outbox().last());
        ++ident_sent;
      } else {
        outbox().log_suppressed(ag.id(), net::MessageKind::identification);
      }
    }
  }

  // The paper information model: every follower gets its sources' current values over the links
  // that are up, at t_0 over every link (the initial states are known before departure). All
  // agents have been propagated to t; â0 is taken from a copy made before any agent is informed,
  // so the snapshot does not depend on the train numbering.
  void inform(core::Time t, const LeaderKinematics& lk) {
    a0_snapshot.resize(agents.size());
    for (std::size_t j = 0; j < agents.size(); ++j) a0_snapshot[j] = {agents[j].state().a0, agents[j].state().a0_at};
    for (Agent& ag : agents) {
      const std::vector<net::NodeId>& sources = ag.params().sources;
      for (std::size_t k = 0; k < sources.size(); ++k) {
        const net::NodeId j = sources[k];
        if (t != start && !network.link_up(j, ag.id())) continue;
        Agent::SourceValue v;
        if (j == net::kLeader) {
          v.position = lk.position;
          v.velocity = lk.velocity;
          v.acceleration = ff ? lk.acceleration : 0.0;
          v.acceleration_at = t;
        } else {
          const AgentState& sj = agents[j - 1].state();
          v.position = sj.z(0);
          v.velocity = sj.z(1);
          v.acceleration = ff ? a0_snapshot[j - 1].first : 0.0;
          v.acceleration_at = a0_snapshot[j - 1].second;
          v.estimate = Vec2{sj.z(FollowerLayout::xhat), sj.z(FollowerLayout::xhat + 1)};
        }
        ag.inform(t, k, v);
      }
    }
  }

  void apply_staged() {
    amets = staged->amets;
    hybrid_period = staged->hybrid_period;
    staged.reset();
    for (Agent& ag : agents) ag.apply_amets(amets);
  }

  // `non_finite`: the follower whose state is not finite (else a position error was too large).
  void stop(core::Time t, std::optional<net::NodeId> non_finite) {
    diverged = true;
    diverged_at = (t - start).seconds();
    non_finite_train = non_finite;
    sampler->cancel();
    if (recorder) recorder->cancel();
  }

  void tick(std::int64_t k, core::Time t) {
    if (diverged) return;
    // Shared: a tick (of any fleet) that threw before its flush left its messages behind.
    if (!outbox().empty()) outbox().discard();
    if (staged) apply_staged();
    const bool prefetch = shared->agent_bytes > shared->prefetch_above_bytes;
    if (prefetch) {
      // Mostly hits (the previous fleet asked for them), yet leaving it out costs more at 10^4.
      for (const Agent& ag : agents) ag.prefetch_object();
      for (const Agent& ag : agents) ag.prefetch_state();
    }
    // The next fleet's agents, a part per agent of ours in each of the three loops below (all
    // of them at once, ~200 requests, stalled on the cache's few outstanding misses).
    const std::span<const Agent> next =
        prefetch && order + 1 < shared->agents_by_fleet.size() ? shared->agents_by_fleet[order + 1]
                                                                : std::span<const Agent>{};
    const std::size_t n = agents.size();  // once: sizeof(Agent) is no power of two
    const auto ask_ahead = [&next](std::size_t j, int part) {
      if (j >= next.size()) return;
      next[j].prefetch_object_part(part);
      if (part == Agent::kPrefetchParts - 1) next[j].prefetch_state();  // its pointers arrived
    };
    for (std::size_t j = 0; j < n; ++j) {
      ask_ahead(j, 0);
      agents[j].propagate(t, k > 0);
    }
    const LeaderKinematics lk = cfg.leader.at((t - start).seconds());
    if (cfg.information == InformationModel::paper) inform(t, lk);
    leader_step(t, lk);
    double ahead = lk.position;
    const double limit = cfg.effective_divergence_limit();
    for (std::size_t j = 0; j < n; ++j) {
      Agent& ag = agents[j];
      ask_ahead(j, 1);
      if (!ag.observe(lk, ahead, limit)) {
        const Eigen::VectorXd& z = ag.state().z;
        stop(t, all_finite(z.data(), static_cast<std::size_t>(z.size())) ? std::nullopt : std::optional(ag.id()));
        outbox().flush(t, network, *log, cfg.train_id_offset);  // the leader's broadcast of this instant
        return;
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      Agent& ag = agents[j];
      ask_ahead(j, 2);
      const bool cut_off = ag.evaluates_detector() && !network.reaches_leader(ag.id());
      route(ag, ag.decide(t, amets, hybrid_period, cut_off), t);
    }
    if (cfg.hold == ControlHold::sampled) hold_controls(k, t);
    if (cfg.detector) {
      // on_change relays whenever I_i grew, at any sampling instant (as net::IdentificationProcess
      // does); the other policies relay on the τ_I grid.
      const bool grid = net::is_identification_tick(cfg.identification, start, t);
      if (grid || cfg.identification.policy == net::RelayPolicy::on_change) identification_step(t, grid);
    }
    outbox().flush(t, network, *log, cfg.train_id_offset);
    last_tick = t;
    ticked = true;
    for (std::size_t j = n; j < next.size(); ++j) next[j].prefetch_object();
  }

  // Sampled control: every follower's output for [t, t + h), from its control source if it has one.
  std::vector<ControlSource> control_sources;  // per follower (index id - 1); empty: internal
  void hold_controls(std::int64_t k, core::Time t) {
    for (Agent& ag : agents) {
      const FollowerModel& model = ag.model();
      const Eigen::VectorXd& z = ag.state().z;
      const double internal = model.control_law(z);
      const ControlSource* source = control_sources.empty() ? nullptr : &control_sources[ag.id() - 1];
      if (source == nullptr || !*source) {
        ag.hold_control(internal);
        continue;
      }
      const FollowerLayout& ly = model.layout();
      const Eigen::Vector2d dhat = model.disturbance_estimate(z);
      ControlRequest request;
      request.train = ag.id();
      request.instant = k;
      request.time = t;
      request.measurement = {z(FollowerLayout::x), z(FollowerLayout::x + 1)};
      request.theta_mem = {z(ly.theta_mem()), z(ly.theta_mem() + 1)};
      request.estimate = {z(FollowerLayout::xhat), z(FollowerLayout::xhat + 1)};
      request.disturbance_estimate = {dhat(0), dhat(1)};
      request.feedforward = ag.params().model.feedforward;
      request.leader_acceleration = request.feedforward ? z(ly.a0()) : 0.0;
      request.k = ag.params().model.gains.k;
      request.f = ag.params().model.gains.f;
      request.internal = internal;
      ag.hold_control((*source)(request));
    }
  }

  void record(core::Time t) {
    if (diverged) return;
    core::RecordTable& tab = *series_table;
    const LeaderKinematics lk = cfg.leader.at((t - start).seconds());
    tab.append({core::Cell::of_time(t), core::Cell::of_int(cfg.train_id_offset), core::Cell::of_real(lk.position),
                core::Cell::of_real(lk.velocity), core::Cell::of_real(0.0), core::Cell::of_real(0.0),
                core::Cell::of_real(lk.acceleration), core::Cell::of_real(lk.acceleration),
                core::Cell::of_real(0.0), core::Cell::of_real(0.0), core::Cell::of_int(0),
                core::Cell::of_real(0.0), core::Cell::of_real(0.0), core::Cell::of_real(0.0),
                core::Cell::of_real(0.0)});
    const Vec2& f = cfg.gains.f;
    for (const Agent& ag : agents) {
      const Eigen::VectorXd& z = ag.state().z;
      const FollowerModel& model = ag.model();
      double force = 0.0;
      const double applied = model.applied(z, &force);
      const Eigen::Vector2d dhat = model.disturbance_estimate(z);
      const double dist = f[0] * z(FollowerLayout::d) + f[1] * z(FollowerLayout::d + 1);
      const double dist_hat = f[0] * dhat(0) + f[1] * dhat(1);
      tab.append({core::Cell::of_time(t), core::Cell::of_int(cfg.train_id_offset + ag.id()),
                  core::Cell::of_real(z(0) - ag.params().model.offset),
                  core::Cell::of_real(z(1)), core::Cell::of_real(z(0) - lk.position),
                  core::Cell::of_real(z(1) - lk.velocity),
                  core::Cell::of_real(model.demand(z)), core::Cell::of_real(applied),
                  core::Cell::of_real(force), core::Cell::of_real(ag.state().threshold.value()),
                  core::Cell::of_int(ag.state().beta ? 1 : 0),
                  core::Cell::of_real(z(FollowerLayout::xhat)),
                  core::Cell::of_real(z(FollowerLayout::xhat + 1)), core::Cell::of_real(dist),
                  core::Cell::of_real(dist_hat)});
    }
  }
};

Fleet::Fleet(core::SimContext& ctx, net::DeliveryModel& network, FleetConfig config,
             FleetShared* shared)
    : config_(std::move(config)) {
  config_.validate();
  impl_ = std::make_unique<Impl>(ctx, network, config_);
  Impl& im = *impl_;
  const FleetConfig& cf = config_;
  if (network.packet_log() != nullptr) {
    im.log = network.packet_log();
  } else {
    im.own_log = std::make_unique<net::PacketLog>(cf.followers.size());
    im.log = im.own_log.get();
  }
  im.start = ctx.now();
  im.ff = cf.leader_acceleration == LeaderAcceleration::feedforward;
  im.amets = cf.amets;
  im.hybrid_period = cf.hybrid_period;
  const std::size_t n = cf.followers.size();
  im.agents.reserve(n);
  const std::vector<int> hops = cf.topology.hops_from_leader();  // one search for all followers
  FleetShared& sh = shared != nullptr ? *shared : im.own_shared;
  im.outbox_ = &sh.outbox;
  FollowerModelCache* cache = &sh.models;
  for (std::size_t i = 0; i < n; ++i) {
    im.agents.emplace_back(agent_params(cf, static_cast<net::NodeId>(i + 1), im.start, &hops), cache);
  }
  im.order = sh.agents_by_fleet.size();
  sh.agents_by_fleet.emplace_back(im.agents);
  sh.agent_bytes += n * sizeof(Agent);
  im.shared = &sh;  // last: ~Impl undoes the two lines above only if they were done
  network.attach(net::kLeader, [](const net::Message&) {});
  for (Agent& agent : im.agents) {
    Agent* ag = &agent;
    core::Scheduler* scheduler = &ctx.scheduler;
    network.attach(ag->id(), [scheduler, ag](const net::Message& m) { ag->receive(scheduler->now(), m); });
  }
  using core::ColumnKind;
  im.series_table = &ctx.recorder.table(cf.table_prefix + "series",
                     {{"t", ColumnKind::time},          {"train", ColumnKind::integer},
                      {"position", ColumnKind::real},   {"velocity", ColumnKind::real},
                      {"position_error", ColumnKind::real}, {"velocity_error", ColumnKind::real},
                      {"accel_demand", ColumnKind::real}, {"accel_applied", ColumnKind::real},
                      {"force", ColumnKind::real},      {"threshold", ColumnKind::real},
                      {"beta", ColumnKind::integer},    {"xhat_position", ColumnKind::real},
                      {"xhat_velocity", ColumnKind::real}, {"disturbance", ColumnKind::real},
                      {"disturbance_estimate", ColumnKind::real}});
  im.events_table = &ctx.recorder.table(cf.table_prefix + "events", {{"t", ColumnKind::time},
                                      {"train", ColumnKind::integer},
                                      {"kind", ColumnKind::symbol},
                                      {"h", ColumnKind::real},
                                      {"threshold", ColumnKind::real}});
  // Scheduled before the sampling process: a change at a sampling instant applies at it.
  for (const AmetsChange& ch : cf.amets_changes) {
    im.change_events.push_back(ctx.scheduler.schedule_at(
        im.start + ch.at, [self = &im, ch] { self->staged = ch; }, "fleet amets change",
        core::Phase::control));
  }
  im.sampler = std::make_unique<core::PeriodicProcess>(
      ctx.scheduler, im.start, cf.sampling_period,
      [self = &im](std::int64_t k, core::Time t) { self->tick(k, t); }, "fleet sampling",
      core::Phase::control);
  if (cf.record_period > core::Time::zero()) {
    im.recorder = std::make_unique<core::PeriodicProcess>(
        ctx.scheduler, im.start, cf.record_period,
        [self = &im](std::int64_t, core::Time t) { self->record(t); }, "fleet record",
        core::Phase::record);
  }
}

Fleet::~Fleet() = default;

FleetSummary Fleet::run() {
  impl_->ctx.scheduler.run_until(impl_->start + config_.duration);
  return summary();
}

FleetSummary Fleet::summary() const {
  const Impl& im = *impl_;
  FleetSummary out;
  // The run's end: the instant the fleet stopped (divergence) or now.
  const core::Time run_end = im.diverged ? im.last_tick - im.start : im.ctx.now() - im.start;
  for (const Agent& ag : im.agents) out.followers.push_back(ag.summary(run_end));
  out.leader_sent = im.leader_sent;
  out.identification_sent = im.ident_sent;
  out.diverged = im.diverged;
  out.diverged_at = im.diverged_at;
  out.non_finite_train = im.non_finite_train;
  out.end_time = im.ticked ? (im.last_tick - im.start).seconds() : 0.0;
  return out;
}

const net::PacketLog& Fleet::packet_log() const { return *impl_->log; }

void Fleet::set_amets(const AmetsParams& amets, core::Time hybrid_period) {
  if (amets.c != config_.amets.c) throw std::invalid_argument("fleet.set_amets: C cannot change during a run");
  validate_amets(amets, hybrid_period, config_, "fleet.set_amets");
  impl_->staged = AmetsChange{impl_->ctx.now(), amets, hybrid_period};
}

void Fleet::set_control_source(net::NodeId follower, ControlSource source) {
  if (config_.hold != ControlHold::sampled) {
    throw std::invalid_argument("fleet: an external control source needs controller.hold: sampled");
  }
  if (follower < 1 || follower > config_.followers.size()) {
    throw std::invalid_argument("fleet: no follower " + std::to_string(follower) + " for a control source");
  }
  impl_->control_sources.resize(config_.followers.size());
  impl_->control_sources[follower - 1] = std::move(source);
}

const AmetsParams& Fleet::amets() const { return impl_->amets; }
core::Time Fleet::hybrid_period() const { return impl_->hybrid_period; }

const Eigen::VectorXd& Fleet::state(net::NodeId follower) const {
  return impl_->agents.at(follower - 1).state().z;
}

const FollowerModel& Fleet::model(net::NodeId follower) const {
  return impl_->agents.at(follower - 1).model();
}

const Agent& Fleet::agent(net::NodeId follower) const { return impl_->agents.at(follower - 1); }

double Fleet::position(net::NodeId node) const {
  const Impl& im = *impl_;
  if (node == net::kLeader) return config_.leader.at((im.ctx.now() - im.start).seconds()).position;
  const Agent& ag = im.agents.at(node - 1);
  return ag.state().z(0) - ag.params().model.offset;
}

}  // namespace railcosim::trains
