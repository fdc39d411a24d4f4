#include "trains/fleet.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/periodic_process.h"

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

namespace {

struct NeighbourSample {
  bool valid = false;
  core::Time at;
  double pos = 0.0, vel = 0.0, acc = 0.0;
};

struct PendingEstimate {
  bool pending = false;
  core::Time at;
  double x0 = 0.0, x1 = 0.0;
};

struct Agent {
  net::NodeId id = 0;
  std::unique_ptr<FollowerModel> model;
  std::unique_ptr<FollowerModel> model_cut;  // AttackObserver::open_loop, used while β_i = 1
  Eigen::VectorXd z;
  std::vector<net::NodeId> sources;  // N_i plus 0 if a_i0 = 1
  std::vector<NeighbourSample> latest;
  std::vector<int> slot_of_source;   // estimate slot of each source (-1 for the leader)
  std::vector<PendingEstimate> pending;
  std::vector<core::Time> applied_at;
  double degree = 0.0;
  double a0 = 0.0;
  double a0_stamp = -1.0;
  TriggerMemory memory;
  std::optional<net::IdentificationDetector> detector;
  bool beta = false;
  bool hello = false;
  bool started = false;
  bool any_sent = false;
  core::Time last_sent;
  double threshold = 0.0;
  // Statistics.
  FollowerSummary s;
  double iet_sum = 0.0;
  std::uint64_t iet_n = 0;
  bool truth_prev = false;
  std::vector<CutOffInterval> cut_off_intervals;
  bool awaiting_detection = false;
  core::Time cut_onset;
};

// Relays between the leader and `follower` (1 for a_i0 = 1); a large number when unreachable.
int hops_from_leader(const net::Topology& topology, net::NodeId follower) {
  const std::size_t n = topology.followers();
  std::vector<int> dist(n + 1, -1);
  dist[0] = 0;
  for (bool grew = true; grew;) {
    grew = false;
    for (net::NodeId i = 1; i <= n; ++i) {
      for (net::NodeId j : topology.sources_of(i)) {
        if (dist[j] >= 0 && (dist[i] < 0 || dist[j] + 1 < dist[i])) {
          dist[i] = dist[j] + 1;
          grew = true;
        }
      }
    }
  }
  return dist[follower] < 0 ? static_cast<int>(n) : dist[follower];
}

}  // namespace

struct Fleet::Impl {
  Impl(core::SimContext& c, net::DeliveryModel& n, const FleetConfig& cf)
      : ctx(c), network(n), cfg(cf), own_log(cf.followers.size()) {}

  ~Impl() {
    for (core::EventId id : change_events) ctx.scheduler.cancel(id);
  }

  core::SimContext& ctx;
  net::DeliveryModel& network;
  const FleetConfig& cfg;
  // AMETS parameters in force, and a change waiting for the next sampling instant.
  AmetsParams amets;
  core::Time hybrid_period;
  std::optional<AmetsChange> staged;
  std::vector<core::EventId> change_events;
  net::PacketLog own_log;
  FollowerModelCache model_cache;  // linear parts shared by followers with equal inputs
  net::PacketLog* log = nullptr;
  std::vector<Agent> agents;
  core::Time start;
  double h = 0.0;
  Eigen::Matrix2d closed_loop;     // A - B K
  Eigen::Matrix2d closed_loop_h;   // e^{(A - BK) h}
  bool ff = true;
  // Leader.
  bool leader_any = false;
  core::Time leader_at;
  double leader_pos = 0.0, leader_vel = 0.0, leader_acc = 0.0;
  std::uint64_t leader_sent = 0;
  std::uint64_t ident_sent = 0;
  bool diverged = false;
  double diverged_at = 0.0;
  core::Time last_tick;
  bool ticked = false;
  core::RecordTable* series_table = nullptr;  // owned by ctx.recorder; references are stable
  core::RecordTable* events_table = nullptr;
  std::unique_ptr<core::PeriodicProcess> sampler;
  std::unique_ptr<core::PeriodicProcess> recorder;

  core::RecordTable& series() { return *series_table; }
  core::RecordTable& events() { return *events_table; }

  void event(core::Time t, net::NodeId train, const char* kind, double a, double b) {
    core::RecordTable& ev = events();
    ev.append({core::Cell::of_time(t), core::Cell::of_int(train), ev.symbol(kind),
               core::Cell::of_real(a), core::Cell::of_real(b)});
  }

  std::uint64_t send_state(Agent& ag, core::Time t) {
    net::Message m;
    m.kind = net::MessageKind::state_sample;
    m.source = ag.id;
    m.sampled_at = t;
    m.payload_size = 5;
    m.payload[0] = ag.z(0);
    m.payload[1] = ag.z(1);
    m.payload[2] = ff ? ag.a0 : 0.0;
    m.payload[3] = ag.a0_stamp;
    m.payload[4] = (ag.detector && ag.detector->piggyback()) ? ag.detector->best() : 0.0;
    const std::uint64_t id = network.broadcast(m);
    net::Message e;
    e.kind = net::MessageKind::estimate;
    e.source = ag.id;
    e.sampled_at = t;
    e.payload_size = 2;
    e.payload[0] = ag.z(FollowerLayout::xhat);
    e.payload[1] = ag.z(FollowerLayout::xhat + 1);
    const std::uint64_t eid = network.broadcast(e);
    log->record_sample(t, ag.id, net::MessageKind::estimate, true, eid);
    ++ag.s.estimates_sent;
    if (ag.any_sent) {
      const double iet = (t - ag.last_sent).seconds();
      ag.s.min_inter_event = ag.iet_n == 0 ? iet : std::min(ag.s.min_inter_event, iet);
      ag.iet_sum += iet;
      ++ag.iet_n;
    }
    ag.any_sent = true;
    ag.last_sent = t;
    ++ag.s.sent;
    return id;
  }

  void receive(Agent& ag, const net::Message& m) {
    const core::Time now = ctx.now();
    switch (m.kind) {
      case net::MessageKind::state_sample: {
        for (std::size_t k = 0; k < ag.sources.size(); ++k) {
          if (ag.sources[k] != m.source) continue;
          NeighbourSample& ns = ag.latest[k];
          if (ns.valid && m.sampled_at < ns.at) break;  // reordered: keep the newer one
          ns = {true, m.sampled_at, m.payload[0], m.payload[1], m.payload[2]};
          break;
        }
        if (ff && m.payload[3] > ag.a0_stamp) {
          ag.a0 = m.payload[2];
          ag.a0_stamp = m.payload[3];
        }
        if (ag.detector && ag.detector->piggyback() && m.payload[4] > 0.0) {
          ag.detector->on_signal(now, m.payload[4]);
        }
        break;
      }
      case net::MessageKind::estimate: {
        for (std::size_t k = 0; k < ag.sources.size(); ++k) {
          if (ag.sources[k] != m.source || ag.slot_of_source[k] < 0) continue;
          PendingEstimate& p = ag.pending[ag.slot_of_source[k]];
          if (p.pending && m.sampled_at < p.at) break;
          if (m.sampled_at < ag.applied_at[ag.slot_of_source[k]]) break;
          p = {true, m.sampled_at, m.payload[0], m.payload[1]};
          break;
        }
        break;
      }
      case net::MessageKind::identification:
        if (ag.detector) ag.detector->on_signal(now, m.payload[0]);
        break;
    }
  }

  void leader_step(core::Time t) {
    const LeaderKinematics k = cfg.leader.at((t - start).seconds());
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
    net::Message m;
    m.kind = net::MessageKind::state_sample;
    m.source = net::kLeader;
    m.sampled_at = t;
    m.payload_size = 5;
    m.payload[0] = k.position;
    m.payload[1] = k.velocity;
    m.payload[2] = acc;
    m.payload[3] = (t - start).seconds();
    m.payload[4] = 0.0;
    const std::uint64_t id = network.broadcast(m);
    log->record_sample(t, net::kLeader, net::MessageKind::state_sample, true, id);
    leader_any = true;
    leader_at = t;
    leader_pos = k.position;
    leader_vel = k.velocity;
    leader_acc = acc;
    ++leader_sent;
  }

  Vec2 theta_of(const Agent& ag, core::Time t) const {
    Vec2 th{ag.degree * ag.z(0), ag.degree * ag.z(1)};
    for (const NeighbourSample& ns : ag.latest) {
      const double tau = (t - ns.at).seconds();
      th[0] -= ns.pos + ns.vel * tau + 0.5 * ns.acc * tau * tau;
      th[1] -= ns.vel + ns.acc * tau;
    }
    return th;
  }

  void follower_decide(Agent& ag, core::Time t) {
    const FollowerLayout& ly = ag.model->layout();
    if (!ag.hello) {
      const std::uint64_t id = send_state(ag, t);
      log->record_sample(t, ag.id, net::MessageKind::state_sample, true, id);
      event(t, ag.id, "hello", 0.0, 0.0);
      ag.hello = true;
      return;
    }
    for (const NeighbourSample& ns : ag.latest) {
      if (!ns.valid) return;  // not yet heard every source: nothing to compare with
    }
    const Vec2 theta = theta_of(ag, t);
    if (ag.detector) {
      const bool truth = !network.reaches_leader(ag.id);
      const bool was = ag.beta;
      ag.beta = ag.detector->evaluate(t, truth);
      if (truth != ag.truth_prev) {
        if (truth) {
          ag.cut_off_intervals.push_back({t - start, core::Time::zero(), true});
        } else {
          ag.cut_off_intervals.back().end = t - start;
          ag.cut_off_intervals.back().open = false;
        }
      }
      if (truth && !ag.truth_prev) {
        ++ag.s.cut_offs;
        ag.cut_onset = t;
        ag.awaiting_detection = true;
      }
      if (ag.awaiting_detection && ag.beta) {
        ag.s.max_detection_delay = std::max(ag.s.max_detection_delay, (t - ag.cut_onset).seconds());
        ag.awaiting_detection = false;
      }
      if (!truth && ag.truth_prev && ag.awaiting_detection) {
        ++ag.s.missed_detections;
        ag.awaiting_detection = false;
      }
      ag.truth_prev = truth;
      if (ag.beta != was) {
        ++ag.s.beta_changes;
        if (ag.beta && !truth) ++ag.s.false_alarms;
        event(t, ag.id, ag.beta ? "beta_set" : "beta_clear", truth ? 1.0 : 0.0,
              ag.detector->best());
      }
    }
    ++ag.s.samples;
    bool fire = false;
    bool attempt = false;
    double hval = 0.0;
    if (!ag.started) {
      fire = true;
      ag.threshold = trigger_threshold(amets, theta);
    } else if (ag.beta) {
      fire = t - ag.last_sent >= hybrid_period;
      attempt = fire;
      ag.threshold = trigger_threshold(amets, theta);
    } else {
      const TriggerEvaluation ev = evaluate_trigger(amets, ag.memory, theta);
      fire = ev.fire;
      hval = ev.h;
      ag.threshold = ev.threshold;
    }
    if (!fire) {
      ++ag.s.suppressed;
      log->record_sample(t, ag.id, net::MessageKind::state_sample, false);
      return;
    }
    const std::uint64_t id = send_state(ag, t);
    log->record_sample(t, ag.id, net::MessageKind::state_sample, true, id);
    if (attempt) ++ag.s.attempts;
    event(t, ag.id, attempt ? "attempt" : "trigger", hval, ag.threshold);
    ag.started = true;
    if (!ag.beta) {
      ag.memory.store(theta);
      const Vec2 mem = ag.memory.weighted(amets.weights);
      ag.z(ly.theta_mem()) = mem[0];
      ag.z(ly.theta_mem() + 1) = mem[1];
      const Vec2& psi = ag.memory.newest();
      ag.z(ly.psi()) = psi[0];
      ag.z(ly.psi() + 1) = psi[1];
      if (ag.memory.stored() == 1 && cfg.dob == DobMode::literal) {
        // Start the literal observer from d̂ = 0, as the local one.
        const Mat2& e = cfg.gains.e;
        ag.z(ly.eta) = -(e[0][0] * psi[0] + e[0][1] * psi[1]);
        ag.z(ly.eta + 1) = -(e[1][0] * psi[0] + e[1][1] * psi[1]);
      }
    }
  }

  void identification_step(core::Time t) {
    const double value = net::identification_signal(cfg.identification, t - start);
    net::Message m;
    m.kind = net::MessageKind::identification;
    m.source = net::kLeader;
    m.sampled_at = t;
    m.payload_size = 1;
    m.payload[0] = value;
    m.size_bytes = cfg.identification.size_bytes;
    const std::uint64_t id = network.broadcast(m);
    log->record_sample(t, net::kLeader, net::MessageKind::identification, true, id);
    ++ident_sent;
    for (Agent& ag : agents) {
      const bool triggering = ag.any_sent && ag.last_sent == t;
      if (ag.detector->should_relay(t, triggering)) {
        net::Message r;
        r.kind = net::MessageKind::identification;
        r.source = ag.id;
        r.sampled_at = t;
        r.payload_size = 1;
        r.payload[0] = ag.detector->best();
        r.size_bytes = cfg.identification.size_bytes;
        const std::uint64_t rid = network.broadcast(r);
        ag.detector->mark_relayed(t);
        log->record_sample(t, ag.id, net::MessageKind::identification, true, rid);
        ++ident_sent;
      } else {
        log->record_sample(t, ag.id, net::MessageKind::identification, false);
      }
    }
  }

  void apply_staged() {
    amets = staged->amets;
    hybrid_period = staged->hybrid_period;
    staged.reset();
    for (Agent& ag : agents) {
      if (ag.memory.size() != amets.memory()) ag.memory = ag.memory.resized(amets.memory());
      if (ag.memory.empty()) continue;
      const FollowerLayout& ly = ag.model->layout();
      const Vec2 mem = ag.memory.weighted(amets.weights);
      ag.z(ly.theta_mem()) = mem[0];
      ag.z(ly.theta_mem() + 1) = mem[1];
    }
  }

  void tick(std::int64_t k, core::Time t) {
    if (diverged) return;
    if (staged) apply_staged();
    const double t_prev = (t - start).seconds() - h;
    for (Agent& ag : agents) {
      if (k > 0) (ag.beta && ag.model_cut ? *ag.model_cut : *ag.model).step(ag.z, t_prev);
      const FollowerLayout& ly = ag.model->layout();
      for (std::size_t j = 0; j < ag.pending.size(); ++j) {
        PendingEstimate& p = ag.pending[j];
        if (!p.pending) continue;
        const core::Time tau = t - p.at;
        const Eigen::Matrix2d phi =
            tau == cfg.sampling_period
                ? closed_loop_h
                : Eigen::Matrix2d(matrix_exponential(closed_loop * tau.seconds()));
        const Eigen::Vector2d est = phi * Eigen::Vector2d(p.x0, p.x1);
        ag.z(ly.neighbour(static_cast<int>(j))) = est(0);
        ag.z(ly.neighbour(static_cast<int>(j)) + 1) = est(1);
        ag.applied_at[j] = p.at;
        p.pending = false;
      }
      if (ff) ag.z(ly.a0()) = ag.a0;
    }
    leader_step(t);
    const LeaderKinematics lk = cfg.leader.at((t - start).seconds());
    double ahead = lk.position;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      Agent& ag = agents[i];
      const double pe = ag.z(0) - lk.position;
      const double ve = ag.z(1) - lk.velocity;
      if (!ag.z.allFinite() || std::abs(pe) > cfg.effective_divergence_limit()) {
        diverged = true;
        diverged_at = (t - start).seconds();
        sampler->cancel();
        if (recorder) recorder->cancel();
        return;
      }
      ag.s.peak_abs_position_error = std::max(ag.s.peak_abs_position_error, std::abs(pe));
      ag.s.peak_abs_velocity_error = std::max(ag.s.peak_abs_velocity_error, std::abs(ve));
      ag.s.final_abs_position_error = std::abs(pe);
      ag.s.final_abs_velocity_error = std::abs(ve);
      ag.s.peak_abs_demand = std::max(ag.s.peak_abs_demand, std::abs(ag.model->demand(ag.z)));
      ag.s.peak_abs_applied = std::max(ag.s.peak_abs_applied, std::abs(ag.model->applied(ag.z)));
      const double pos = ag.z(0) - static_cast<double>(ag.id) * cfg.spacing;
      ag.s.min_spacing = std::min(ag.s.min_spacing, ahead - pos);
      ahead = pos;
      const Eigen::Vector2d dhat = ag.model->disturbance_estimate(ag.z);
      const Vec2& f = cfg.gains.f;
      ag.s.final_abs_disturbance_error =
          std::abs(f[0] * (ag.z(FollowerLayout::d) - dhat(0)) +
                   f[1] * (ag.z(FollowerLayout::d + 1) - dhat(1)));
    }
    for (Agent& ag : agents) follower_decide(ag, t);
    if (cfg.detector && (t - start) % cfg.identification.tau_i == core::Time::zero()) {
      identification_step(t);
    }
    last_tick = t;
    ticked = true;
  }

  void record(core::Time t) {
    if (diverged) return;
    core::RecordTable& tab = series();
    const LeaderKinematics lk = cfg.leader.at((t - start).seconds());
    tab.append({core::Cell::of_time(t), core::Cell::of_int(0), core::Cell::of_real(lk.position),
                core::Cell::of_real(lk.velocity), core::Cell::of_real(0.0), core::Cell::of_real(0.0),
                core::Cell::of_real(lk.acceleration), core::Cell::of_real(lk.acceleration),
                core::Cell::of_real(0.0), core::Cell::of_real(0.0), core::Cell::of_int(0),
                core::Cell::of_real(0.0), core::Cell::of_real(0.0), core::Cell::of_real(0.0),
                core::Cell::of_real(0.0)});
    for (const Agent& ag : agents) {
      double force = 0.0;
      const double applied = ag.model->applied(ag.z, &force);
      const Eigen::Vector2d dhat = ag.model->disturbance_estimate(ag.z);
      const Vec2& f = cfg.gains.f;
      const double dist = f[0] * ag.z(FollowerLayout::d) + f[1] * ag.z(FollowerLayout::d + 1);
      const double dist_hat = f[0] * dhat(0) + f[1] * dhat(1);
      tab.append({core::Cell::of_time(t), core::Cell::of_int(ag.id),
                  core::Cell::of_real(ag.z(0) - static_cast<double>(ag.id) * cfg.spacing),
                  core::Cell::of_real(ag.z(1)), core::Cell::of_real(ag.z(0) - lk.position),
                  core::Cell::of_real(ag.z(1) - lk.velocity),
                  core::Cell::of_real(ag.model->demand(ag.z)), core::Cell::of_real(applied),
                  core::Cell::of_real(force), core::Cell::of_real(ag.threshold),
                  core::Cell::of_int(ag.beta ? 1 : 0),
                  core::Cell::of_real(ag.z(FollowerLayout::xhat)),
                  core::Cell::of_real(ag.z(FollowerLayout::xhat + 1)), core::Cell::of_real(dist),
                  core::Cell::of_real(dist_hat)});
    }
  }
};

Fleet::Fleet(core::SimContext& ctx, net::DeliveryModel& network, FleetConfig config)
    : config_(std::move(config)) {
  config_.validate();
  impl_ = std::make_unique<Impl>(ctx, network, config_);
  Impl& im = *impl_;
  const FleetConfig& cf = config_;
  im.log = network.packet_log() != nullptr ? network.packet_log() : &im.own_log;
  im.start = ctx.now();
  im.h = cf.sampling_period.seconds();
  im.ff = cf.leader_acceleration == LeaderAcceleration::feedforward;
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, 0.0;
  im.closed_loop = a;
  im.closed_loop(1, 0) -= cf.gains.k[0];
  im.closed_loop(1, 1) -= cf.gains.k[1];
  im.closed_loop_h = matrix_exponential(im.closed_loop * im.h);
  im.amets = cf.amets;
  im.hybrid_period = cf.hybrid_period;

  const std::size_t n = cf.followers.size();
  const std::vector<double> lbar = cf.topology.leader_laplacian();
  im.agents.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Agent& ag = im.agents[i];
    const FollowerConfig& fc = cf.followers[i];
    ag.id = static_cast<net::NodeId>(i + 1);
    ag.sources = cf.topology.sources_of(ag.id);
    ag.latest.resize(ag.sources.size());
    int slots = 0;
    for (net::NodeId src : ag.sources) ag.slot_of_source.push_back(src == net::kLeader ? -1 : slots++);
    ag.pending.resize(static_cast<std::size_t>(slots));
    ag.applied_at.assign(static_cast<std::size_t>(slots), core::Time::zero());
    ag.degree = lbar[i * n + i];
    FollowerModelSpec spec;
    spec.gains = cf.gains;
    spec.gains.c = cf.amets.c;
    spec.dob = cf.dob;
    spec.chi = fc.harmonic.chi;
    spec.degree = ag.degree;
    spec.n_neighbours = slots;
    spec.feedforward = im.ff;
    spec.mode = cf.mode;
    spec.train = fc.train;
    spec.line = &config_.line;
    spec.offset = static_cast<double>(ag.id) * cf.spacing;
    spec.cosine_gusts = fc.cosine_gusts;
    ag.model = std::make_unique<FollowerModel>(spec, im.h, cf.max_substep, &im.model_cache);
    if (cf.detector && cf.attack_observer == AttackObserver::open_loop) {
      FollowerModelSpec cut = spec;
      cut.gains.l = {0.0, 0.0};
      ag.model_cut = std::make_unique<FollowerModel>(cut, im.h, cf.max_substep, &im.model_cache);
    }
    const FollowerLayout& ly = ag.model->layout();
    ag.z = Eigen::VectorXd::Zero(ly.size());
    ag.z(0) = fc.initial_position + spec.offset;
    ag.z(1) = fc.initial_velocity;
    ag.z(FollowerLayout::d) = fc.harmonic.d0[0];
    ag.z(FollowerLayout::d + 1) = fc.harmonic.d0[1];
    if (cf.dob == DobMode::local) {
      // η(0) = -E x(0): the observer starts from d̂(0) = 0.
      const Mat2& e = cf.gains.e;
      ag.z(FollowerLayout::eta) = -(e[0][0] * ag.z(0) + e[0][1] * ag.z(1));
      ag.z(FollowerLayout::eta + 1) = -(e[1][0] * ag.z(0) + e[1][1] * ag.z(1));
    }
    ag.memory = TriggerMemory(im.amets.memory());
    if (cf.detector) {
      const int hops = hops_from_leader(cf.topology, ag.id);
      ag.detector.emplace(ag.id, cf.identification,
                          im.start + cf.identification.tau_i * std::max(0, hops - 1));
    }
    ag.s.train = ag.id;
  }
  network.attach(net::kLeader, [](const net::Message&) {});
  for (std::size_t i = 0; i < n; ++i) {
    Agent* ag = &im.agents[i];
    Impl* self = &im;
    network.attach(ag->id, [self, ag](const net::Message& m) { self->receive(*ag, m); });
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
  for (const Agent& ag : im.agents) {
    FollowerSummary s = ag.s;
    if (ag.detector) {
      s.beta_log = ag.detector->changes();
      s.cut_off_intervals = ag.cut_off_intervals;
      for (CutOffInterval& c : s.cut_off_intervals) {
        if (c.open) c.end = run_end;
      }
      s.true_alarms = 0;
      s.flagged_time = 0.0;
      bool is_set = false;
      core::Time set_at = core::Time::zero();
      core::Time flagged = core::Time::zero();
      for (const net::BetaChange& b : s.beta_log) {
        const core::Time t = b.time - im.start;
        if (b.beta) {
          if (b.truly_cut_off) ++s.true_alarms;
          is_set = true;
          set_at = t;
        } else if (is_set) {
          flagged = flagged + (t - set_at);
          is_set = false;
        }
      }
      if (is_set) flagged = flagged + (run_end - set_at);
      s.flagged_time = flagged.seconds();
      s.missed_detections = 0;
      for (const CutOffInterval& c : s.cut_off_intervals) {
        bool beta_at_start = false;
        bool found = false;
        core::Time first_set = core::Time::zero();
        for (const net::BetaChange& b : s.beta_log) {
          const core::Time t = b.time - im.start;
          if (t <= c.start) {
            beta_at_start = b.beta;
          } else if (b.beta && (t < c.end || (c.open && t <= c.end))) {
            found = true;
            first_set = t;
            break;
          } else if (t >= c.end) {
            break;
          }
        }
        if (beta_at_start) {
          s.detection_delays.push_back(0.0);
        } else if (found) {
          s.detection_delays.push_back((first_set - c.start).seconds());
        } else {
          ++s.missed_detections;
        }
      }
    }
    s.discarded_share =
        s.samples == 0 ? 0.0 : static_cast<double>(s.suppressed) / static_cast<double>(s.samples);
    s.mean_inter_event = ag.iet_n == 0 ? 0.0 : ag.iet_sum / static_cast<double>(ag.iet_n);
    out.followers.push_back(s);
  }
  out.leader_sent = im.leader_sent;
  out.identification_sent = im.ident_sent;
  out.diverged = im.diverged;
  out.diverged_at = im.diverged_at;
  out.end_time = im.ticked ? (im.last_tick - im.start).seconds() : 0.0;
  return out;
}

const net::PacketLog& Fleet::packet_log() const { return *impl_->log; }

void Fleet::set_amets(const AmetsParams& amets, core::Time hybrid_period) {
  if (amets.c != config_.amets.c) throw std::invalid_argument("fleet.set_amets: C cannot change during a run");
  validate_amets(amets, hybrid_period, config_, "fleet.set_amets");
  impl_->staged = AmetsChange{impl_->ctx.now(), amets, hybrid_period};
}

const AmetsParams& Fleet::amets() const { return impl_->amets; }
core::Time Fleet::hybrid_period() const { return impl_->hybrid_period; }

const Eigen::VectorXd& Fleet::state(net::NodeId follower) const {
  return impl_->agents.at(follower - 1).z;
}

const FollowerModel& Fleet::model(net::NodeId follower) const {
  return *impl_->agents.at(follower - 1).model;
}

}  // namespace railcosim::trains
