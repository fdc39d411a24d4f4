#include "trains/agent.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace railcosim::trains {

namespace {

// The parameters with model.n_neighbours set: the follower sources, one observer slot each.
AgentParams with_slots(AgentParams p) {
  p.model.n_neighbours = static_cast<int>(std::count_if(p.sources.begin(), p.sources.end(),
                                                        [](net::NodeId s) { return s != net::kLeader; }));
  return p;
}

}  // namespace

Agent::Agent(AgentParams params, FollowerModelCache* cache)
    : params_(with_slots(std::move(params))),
      model_(FollowerModel::Borrowed{}, params_.model, params_.sampling_period.seconds(),
             params_.max_substep, cache) {
  const double h = params_.sampling_period.seconds();
  int slots = 0;
  for (net::NodeId src : params_.sources) {
    slot_of_source_.push_back(src == net::kLeader ? -1 : slots++);
  }
  if (params_.identification && params_.open_loop_under_attack) {
    FollowerModelSpec cut = params_.model;
    cut.gains.l = {0.0, 0.0};
    model_cut_ = std::make_unique<FollowerModel>(cut, h, params_.max_substep, cache);
  }
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, 0.0;
  closed_loop_ = a;
  closed_loop_(1, 0) -= params_.model.gains.k[0];
  closed_loop_(1, 1) -= params_.model.gains.k[1];
  closed_loop_h_ = matrix_exponential(closed_loop_ * h);
  if (params_.predict_neighbour_correction && !params_.paper_information && slots > 0) {
    for (int j = 0; j < slots; ++j) {
      const double deg = params_.source_degrees.at(static_cast<std::size_t>(j));
      predictors_.push_back(cache != nullptr ? cache->predictor(params_.model.gains, deg, h)
                                             : std::make_shared<const NeighbourPredictor>(
                                                   NeighbourPredictor::of(params_.model.gains, deg, h)));
    }
  }

  state_.latest.resize(params_.sources.size());
  state_.slots.resize(static_cast<std::size_t>(slots));
  const FollowerLayout& ly = model_.layout();
  Eigen::VectorXd& z = state_.z;
  z = Eigen::VectorXd::Zero(ly.size());
  z(0) = params_.initial_position + params_.model.offset;
  z(1) = params_.initial_velocity;
  z(FollowerLayout::d) = params_.initial_disturbance[0];
  z(FollowerLayout::d + 1) = params_.initial_disturbance[1];
  if (params_.model.dob == DobMode::local) {
    // η(0) = -E x(0): the observer starts from d̂(0) = 0.
    const Mat2& e = params_.model.gains.e;
    z(FollowerLayout::eta) = -(e[0][0] * z(0) + e[0][1] * z(1));
    z(FollowerLayout::eta + 1) = -(e[1][0] * z(0) + e[1][1] * z(1));
  }
  state_.memory = TriggerMemory(params_.memory);
  if (params_.identification) {
    identification_.emplace(params_.id, *params_.identification, params_.detector_armed_from);
  }
  stats_.summary.train = params_.id;
}

// model_ reads params_.model where this agent keeps it: a move re-points it.
Agent::Agent(Agent&& o) noexcept
    : params_(std::move(o.params_)),
      model_(std::move(o.model_)),
      model_cut_(std::move(o.model_cut_)),
      slot_of_source_(std::move(o.slot_of_source_)),
      closed_loop_(o.closed_loop_),
      closed_loop_h_(o.closed_loop_h_),
      predictors_(std::move(o.predictors_)),
      state_(std::move(o.state_)),
      identification_(std::move(o.identification_)),
      stats_(std::move(o.stats_)) {
  model_.rebind(params_.model);
}

Agent& Agent::operator=(Agent&& o) noexcept {
  params_ = std::move(o.params_);
  model_ = std::move(o.model_);
  model_cut_ = std::move(o.model_cut_);
  slot_of_source_ = std::move(o.slot_of_source_);
  closed_loop_ = o.closed_loop_;
  closed_loop_h_ = o.closed_loop_h_;
  predictors_ = std::move(o.predictors_);
  state_ = std::move(o.state_);
  identification_ = std::move(o.identification_);
  stats_ = std::move(o.stats_);
  model_.rebind(params_.model);
  return *this;
}
Agent::~Agent() = default;


void Agent::take_a0(double a0, std::optional<core::Time> at) {
  // â0 with the newest leader stamp wins.
  if (params_.model.feedforward && at && (!state_.a0_at || *at > *state_.a0_at)) {
    state_.a0 = a0;
    state_.a0_at = at;
  }
}

void Agent::receive(core::Time now, const net::Message& m) {
  if (params_.paper_information) {
    // θ_i and the estimates come from inform(); only the detector listens to messages.
    if (identification_ && !std::holds_alternative<net::Estimate>(m.body) &&
        !std::holds_alternative<net::LeaderState>(m.body)) {
      identification_->receive(now, m);
    }
    return;
  }
  // The newest sample of a source; a reordered older one is dropped.
  auto take_sample = [&](double pos, double vel, double acc) {
    for (std::size_t k = 0; k < params_.sources.size(); ++k) {
      if (params_.sources[k] != m.source) continue;
      NeighbourSample& ns = state_.latest[k];
      if (ns.valid && m.sampled_at < ns.at) return;
      if (!ns.valid) ++state_.heard;
      ns = {true, m.sampled_at, pos, vel, acc};
      return;
    }
  };
  if (const auto* s = std::get_if<net::StateSample>(&m.body)) {
    take_sample(s->position, s->velocity, s->leader_acceleration);
    take_a0(s->leader_acceleration, s->leader_acceleration_at);
    if (identification_) identification_->receive(now, m);
  } else if (const auto* l = std::get_if<net::LeaderState>(&m.body)) {
    take_sample(l->position, l->velocity, l->acceleration);
    take_a0(l->acceleration, m.sampled_at);
  } else if (const auto* e = std::get_if<net::Estimate>(&m.body)) {
    for (std::size_t k = 0; k < params_.sources.size(); ++k) {
      if (params_.sources[k] != m.source || slot_of_source_[k] < 0) continue;
      const auto slot = static_cast<std::size_t>(slot_of_source_[k]);
      PendingEstimate& p = state_.slots[slot].pending;
      if (p.pending && m.sampled_at < p.at) break;
      if (m.sampled_at < state_.slots[slot].applied_at) break;
      p = {true, m.sampled_at, e->position, e->velocity, e->correction_input};
      break;
    }
  } else if (identification_) {
    identification_->receive(now, m);
  }
}

void Agent::inform(core::Time t, std::size_t k, const SourceValue& v) {
  NeighbourSample& ns = state_.latest.at(k);
  if (!ns.valid) ++state_.heard;
  ns = {true, t, v.position, v.velocity, v.acceleration};
  take_a0(v.acceleration, v.acceleration_at);
  const FollowerLayout& ly = model_.layout();
  if (params_.model.feedforward) state_.z(ly.a0()) = state_.a0;
  if (slot_of_source_[k] >= 0 && v.estimate) {
    const auto slot = static_cast<std::size_t>(slot_of_source_[k]);
    state_.z(ly.neighbour(slot_of_source_[k])) = (*v.estimate)[0];
    state_.z(ly.neighbour(slot_of_source_[k]) + 1) = (*v.estimate)[1];
    state_.slots[slot].applied_at = t;
  }
}

Vec2 Agent::theta(core::Time t, const Vec2& own) const {
  const double degree = params_.model.degree;
  Vec2 th{degree * own[0], degree * own[1]};
  for (const NeighbourSample& ns : state_.latest) {
    const double tau = (t - ns.at).seconds();
    th[0] -= ns.pos + ns.vel * tau + 0.5 * ns.acc * tau * tau;
    th[1] -= ns.vel + ns.acc * tau;
  }
  return th;
}

void Agent::propagate_predicted(core::Time t, bool step) {
  Eigen::VectorXd& z = state_.z;
  const FollowerLayout& ly = model_.layout();
  for (std::size_t j = 0; j < state_.slots.size(); ++j) {
    NeighbourSlot& slot = state_.slots[j];
    PendingEstimate& p = slot.pending;
    PredictedEstimate& pe = slot.predicted;
    const NeighbourPredictor& predictor = *predictors_[j];
    if (p.pending) {
      const core::Time tau = t - p.at;
      const Eigen::Matrix3d phi = tau == params_.sampling_period
                                      ? predictor.step
                                      : Eigen::Matrix3d(matrix_exponential(Eigen::MatrixXd(predictor.generator * tau.seconds())));
      pe.x = phi * Eigen::Vector3d(p.x0, p.x1, p.q);
      pe.active = true;
      slot.applied_at = p.at;
      p.pending = false;
    } else if (pe.active && step) {
      pe.x = predictor.step * pe.x;
    }
    if (!pe.active) continue;
    // The model moved the slot with A − BK over the period; the prediction replaces it.
    z(ly.neighbour(static_cast<int>(j))) = pe.x(0);
    z(ly.neighbour(static_cast<int>(j)) + 1) = pe.x(1);
  }
}

bool Agent::heard_every_source() const { return state_.heard == state_.latest.size(); }

bool Agent::sample_missing(core::Time t) const {
  if (params_.max_sample_age <= core::Time::zero()) return false;
  for (const NeighbourSample& ns : state_.latest) {
    if (t - ns.at > params_.max_sample_age) return true;
  }
  return false;
}

bool Agent::evaluates_detector() const {
  return identification_ && state_.hello && heard_every_source();
}

net::StateSample Agent::sample_now(core::Time t) {
  net::StateSample s;
  s.position = state_.z(0);
  s.velocity = state_.z(1);
  const bool ff = params_.model.feedforward;
  s.leader_acceleration = ff ? state_.a0 : 0.0;
  s.leader_acceleration_at = state_.a0_at;
  if (identification_) s.identification = identification_->piggyback(t);
  return s;
}

net::Estimate Agent::estimate_now() const {
  const Eigen::VectorXd& z = state_.z;
  const FollowerLayout& ly = model_.layout();
  const Vec2& c = params_.model.gains.c;
  double q = c[0] * z(ly.theta_mem()) + c[1] * z(ly.theta_mem() + 1);
  for (int j = 0; j < ly.n_neighbours; ++j) q += c[0] * z(ly.neighbour(j)) + c[1] * z(ly.neighbour(j) + 1);
  return net::Estimate{z(FollowerLayout::xhat), z(FollowerLayout::xhat + 1), q};
}

void Agent::count_sent(core::Time t) {
  FollowerSummary& s = stats_.summary;
  ++s.estimates_sent;
  if (state_.any_sent) {
    const double iet = (t - state_.last_sent).seconds();
    s.min_inter_event = stats_.iet_n == 0 ? iet : std::min(s.min_inter_event, iet);
    stats_.iet_sum += iet;
    ++stats_.iet_n;
  }
  state_.any_sent = true;
  state_.last_sent = t;
  ++s.sent;
}

std::optional<Decision::BetaChange> Agent::evaluate_detector(core::Time t, bool truth) {
  FollowerSummary& s = stats_.summary;
  const bool was = state_.beta;
  state_.beta = identification_->evaluate(t, truth);
  if (truth != stats_.truth_prev) {
    if (truth) {
      s.cut_off_intervals.push_back({t - params_.start, core::Time::zero(), true});
    } else {
      s.cut_off_intervals.back().end = t - params_.start;
      s.cut_off_intervals.back().open = false;
    }
  }
  if (truth && !stats_.truth_prev) {
    ++s.cut_offs;
    stats_.cut_onset = t;
    stats_.awaiting_detection = true;
  }
  if (stats_.awaiting_detection && state_.beta) {
    s.max_detection_delay = std::max(s.max_detection_delay, (t - stats_.cut_onset).seconds());
    stats_.awaiting_detection = false;
  }
  if (!truth && stats_.truth_prev && stats_.awaiting_detection) {
    ++s.missed_detections;
    stats_.awaiting_detection = false;
  }
  stats_.truth_prev = truth;
  if (state_.beta == was) return std::nullopt;
  ++s.beta_changes;
  if (state_.beta && !truth) ++s.false_alarms;
  return Decision::BetaChange{state_.beta, truth, identification_->best()};
}

Decision Agent::decide(core::Time t, const AmetsParams& amets, core::Time hybrid_period,
                       bool truly_cut_off) {
  Decision d;
  FollowerSummary& s = stats_.summary;
  const Vec2 own{state_.z(0), state_.z(1)};
  if (!state_.hello) {
    // t_0: the first sample of (12)-(14) is always taken and sent. Its θ_i(t_0) fills the
    // memory (eq. 13) now if the sources' values of t_0 are known (paper model), otherwise once
    // their t_0 samples have arrived (below).
    d.action = Decision::Action::hello;
    d.sample = sample_now(t);
    count_sent(t);
    ++s.samples;
    state_.hello = true;
    state_.hello_at = t;
    state_.x_start = own;
    if (heard_every_source()) {
      const Vec2 th = theta(t, own);
      fill_memory(th, amets);
      d.threshold = trigger_threshold(amets, th);
      state_.threshold.set(d.threshold);
    }
    d.estimate = estimate_now();  // after the fill: its correction input holds θ_mem
    return d;
  }
  if (!heard_every_source()) {
    // Nothing to compare with yet. A source still unheard max_sample_age after t_0 (its hello was
    // lost) counts as missing: periodic attempts announce this train, so that neighbours waiting
    // for it can start (otherwise two trains whose hellos were lost wait for each other forever).
    if (params_.max_sample_age <= core::Time::zero() || t - state_.hello_at <= params_.max_sample_age) return d;
    ++s.samples;
    if (t - state_.last_sent < hybrid_period) {
      ++s.suppressed;
      d.action = Decision::Action::suppressed;
      return d;
    }
    d.action = Decision::Action::attempt;
    d.sample = sample_now(t);
    d.estimate = estimate_now();
    count_sent(t);
    ++s.missing_attempts;
    return d;
  }
  bool filled_now = false;
  if (!state_.started) {
    // θ_i(t_0) from the sources' t_0 samples if those are what arrived (and not too late);
    // otherwise this instant is the first sample.
    bool from_t0 = params_.max_sample_age <= core::Time::zero() || t - state_.hello_at <= params_.max_sample_age;
    for (const NeighbourSample& ns : state_.latest) from_t0 = from_t0 && ns.at == state_.hello_at;
    fill_memory(from_t0 ? theta(state_.hello_at, state_.x_start) : theta(t, own), amets);
    filled_now = true;
  }
  const Vec2 th = theta(t, own);
  if (identification_) d.beta_change = evaluate_detector(t, truly_cut_off);
  ++s.samples;
  // β_i = 1, or a source's sample too old to compare with: the periodic attempts of (14), the
  // memory frozen at the last success.
  const bool missing = !state_.beta && sample_missing(t);
  const bool interrupted = state_.beta || missing;
  bool fire = false;
  bool attempt = false;
  bool heartbeat = false;
  if (interrupted) {
    fire = t - state_.last_sent >= hybrid_period;
    attempt = fire;
    state_.threshold.defer(amets, th);
  } else {
    TriggerEvaluation ev = evaluate_trigger_quiet_first(amets, state_.theta_mem, th);
    fire = ev.fire;
    if (!fire && params_.heartbeat > core::Time::zero() && t - state_.last_sent >= params_.heartbeat) {
      fire = heartbeat = true;
    }
    // The memory was just filled (after the hello, network model): the neighbours' predictions
    // of x̂_i need the new θ_mem in the correction input, so this instant sends (a trigger whose
    // sample is the fill itself: nothing more is stored).
    if (filled_now && params_.predict_neighbour_correction) fire = true;
    // A sample sent although (12) is quiet still prints h_i and ϱ_i in its event.
    if (fire && ev.deferred) ev = evaluate_trigger(amets, state_.theta_mem, th);
    d.h = ev.h;
    if (ev.deferred) {
      state_.threshold.defer(amets, th);
    } else {
      state_.threshold.set(ev.threshold);
    }
  }
  if (!fire) {
    ++s.suppressed;
    d.action = Decision::Action::suppressed;
    return d;
  }
  d.threshold = state_.threshold.value();
  d.action = attempt     ? Decision::Action::attempt
             : heartbeat ? Decision::Action::heartbeat
                         : Decision::Action::trigger;
  d.sample = sample_now(t);
  count_sent(t);
  if (attempt) ++(missing ? s.missing_attempts : s.attempts);
  if (heartbeat) ++s.heartbeats;
  if (!interrupted && !filled_now) store(th, amets);
  d.estimate = estimate_now();  // after the store: its correction input holds the new θ_mem
  return d;
}

void Agent::fill_memory(const Vec2& th, const AmetsParams& amets) {
  store(th, amets);  // the first store fills every slot
  state_.started = true;
}

void Agent::store(const Vec2& th, const AmetsParams& amets) {
  const FollowerLayout& ly = model_.layout();
  Eigen::VectorXd& z = state_.z;
  state_.memory.store(th);
  const Vec2 mem = state_.theta_mem = state_.memory.weighted(amets.weights);
  z(ly.theta_mem()) = mem[0];
  z(ly.theta_mem() + 1) = mem[1];
  const Vec2& psi = state_.memory.newest();
  z(ly.psi()) = psi[0];
  z(ly.psi() + 1) = psi[1];
  if (state_.memory.stored() == 1 && params_.model.dob == DobMode::literal) {
    // Start the literal observer from d̂ = 0, as the local one.
    const Mat2& e = params_.model.gains.e;
    z(ly.eta) = -(e[0][0] * psi[0] + e[0][1] * psi[1]);
    z(ly.eta + 1) = -(e[1][0] * psi[0] + e[1][1] * psi[1]);
  }
}

std::optional<net::Identification> Agent::identification_relay(core::Time t) {
  if (!identification_) return std::nullopt;
  const bool triggering = state_.any_sent && state_.last_sent == t;
  return identification_->relay(t, triggering);
}

void Agent::hold_control(double u) { state_.z(model_.layout().u_hold()) = u; }

void Agent::apply_amets(const AmetsParams& amets) {
  if (state_.memory.size() != amets.memory()) state_.memory = state_.memory.resized(amets.memory());
  if (state_.memory.empty()) return;
  const FollowerLayout& ly = model_.layout();
  const Vec2 mem = state_.theta_mem = state_.memory.weighted(amets.weights);
  state_.z(ly.theta_mem()) = mem[0];
  state_.z(ly.theta_mem() + 1) = mem[1];
}

FollowerSummary Agent::summary(core::Time run_end) const {
  FollowerSummary s = stats_.summary;
  if (identification_) {
    s.beta_log = identification_->detector().changes();
    for (CutOffInterval& c : s.cut_off_intervals) {
      if (c.open) c.end = run_end;
    }
    s.true_alarms = 0;
    s.flagged_time = 0.0;
    bool is_set = false;
    core::Time set_at = core::Time::zero();
    core::Time flagged = core::Time::zero();
    for (const net::BetaChange& b : s.beta_log) {
      const core::Time t = b.time - params_.start;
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
        const core::Time t = b.time - params_.start;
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
      } else if (!(c.open && c.start >= run_end)) {
        // A cut-off that begins at the run's last instant has no time in the run to be detected:
        // neither detected nor missed (it made campaigns call such a run severe).
        ++s.missed_detections;
      }
    }
  }
  s.discarded_share =
      s.samples == 0 ? 0.0 : static_cast<double>(s.suppressed) / static_cast<double>(s.samples);
  s.mean_inter_event = stats_.iet_n == 0 ? 0.0 : stats_.iet_sum / static_cast<double>(stats_.iet_n);
  return s;
}

}  // namespace railcosim::trains
