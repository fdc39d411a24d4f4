#include "scenarios/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "net/line_handover.h"
#include "net/platoon_view.h"
#include "scenarios/network_elements.h"
#include "scenarios/platoons.h"

namespace railcosim::scenarios {
namespace {

core::Time seconds(double s) { return core::Time::from_seconds(s); }

trains::Vec2 vec2(const std::vector<double>& v) { return {v.at(0), v.at(1)}; }
trains::Mat2 mat2(const std::vector<std::vector<double>>& m) {
  return {{{m.at(0).at(0), m.at(0).at(1)}, {m.at(1).at(0), m.at(1).at(1)}}};
}

trains::TrainParams train_params(const VehicleParams& v) {
  trains::TrainParams p;
  p.mass = v.mass_t * 1000.0;
  p.davis = {v.davis_c0_n, v.davis_c1_n_per_mps, v.davis_c2_n_per_mps2};
  p.davis_model = p.davis;
  p.limits.max_traction_force = v.max_traction_force_n;
  p.limits.max_traction_power = v.max_traction_power_kw * 1000.0;
  p.limits.max_braking_decel = v.max_braking_decel_mps2;
  p.limits.max_braking_power = v.max_braking_power_kw * 1000.0;
  return p;
}

trains::LeaderPhaseKind phase_kind(LeaderPhase::Kind k) {
  switch (k) {
    case LeaderPhase::Kind::cruise: return trains::LeaderPhaseKind::cruise;
    case LeaderPhase::Kind::traction: return trains::LeaderPhaseKind::traction;
    case LeaderPhase::Kind::coast: return trains::LeaderPhaseKind::coast;
    case LeaderPhase::Kind::braking: return trains::LeaderPhaseKind::braking;
  }
  return trains::LeaderPhaseKind::cruise;
}

// The leader starts braking at `at` with `decel` until `speed`, then cruises: the profile is cut
// at `at` and the rest replaced.
void apply_leader_brake(trains::LeaderProfile& profile, double at, double speed, double decel) {
  const double v = profile.at(at).velocity;
  std::vector<trains::LeaderPhase> kept;
  double start = 0.0;
  for (const auto& ph : profile.phases) {
    if (start >= at) break;
    trains::LeaderPhase p = ph;
    p.duration = std::min(ph.duration, at - start);
    kept.push_back(p);
    start += ph.duration;
  }
  if (start < at) kept.push_back({trains::LeaderPhaseKind::cruise, at - start, 0.0});
  if (v > speed) kept.push_back({trains::LeaderPhaseKind::braking, (v - speed) / decel, -decel});
  profile.phases = kept;
}

trains::AmetsParams amets_params(const AmetsParams& a, const ControllerParams& controller) {
  trains::AmetsParams c;
  c.weights = a.weights;
  c.rho_min = a.rho_min;
  c.rho_max = a.rho_max;
  c.gamma = a.gamma;
  c.law = a.fixed_threshold ? trains::ThresholdLaw::fixed : trains::ThresholdLaw::adaptive;
  c.fixed_threshold = 0.5 * (a.rho_min + a.rho_max);
  c.c = vec2(controller.c);
  return c;
}

// Applies one timeline `set` to the scenario-level AMETS parameters.
void apply_set(AmetsParams& a, const TimelineAction& action) {
  const std::string& p = action.parameter;
  if (p == "amets.rho_min") a.rho_min = action.value;
  if (p == "amets.rho_max") a.rho_max = action.value;
  if (p == "amets.gamma") a.gamma = action.value;
  if (p == "amets.attack_period") a.attack_period_s = action.value;
  if (p == "amets.weights") a.weights = action.values;
  if (p == "amets.threshold") a.fixed_threshold = action.word == "fixed";
}

net::RelayPolicy relay_policy(const std::string& s) {
  if (s == "always") return net::RelayPolicy::always;
  if (s == "on_change") return net::RelayPolicy::on_change;
  if (s == "piggyback") return net::RelayPolicy::piggyback;
  return net::RelayPolicy::when_not_triggering;
}

std::uint32_t parse_index(const std::string& text, const std::string& name) {
  std::size_t used = 0;
  unsigned long v = 0;
  try {
    v = std::stoul(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw std::invalid_argument("unknown network element '" + name + "'");
  return static_cast<std::uint32_t>(v);
}

}  // namespace

synthesis::GainProblem make_gain_problem(const Scenario& s) {
  synthesis::GainProblem p = synthesis::paper_example();
  const std::size_t n = s.followers.size();
  p.A = Eigen::MatrixXd{{0.0, 1.0}, {0.0, 0.0}};
  p.B = Eigen::MatrixXd{{0.0}, {1.0}};
  p.C = Eigen::MatrixXd{{s.controller.c[0], s.controller.c[1]}};
  const auto& d = s.controller.d;
  const auto& e = s.controller.e;
  p.D = Eigen::MatrixXd{{d[0][0], d[0][1]}, {d[1][0], d[1][1]}};
  p.E = Eigen::MatrixXd{{e[0][0], e[0][1]}, {e[1][0], e[1][1]}};
  p.F = Eigen::MatrixXd{{s.controller.f[0], s.controller.f[1]}};
  const std::vector<double> lbar = scenario_topology(s).leader_laplacian();
  p.laplacian = Eigen::MatrixXd(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      p.laplacian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = lbar[i * n + j];
    }
  }
  p.gust_frequencies = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (const Gust& g : s.gusts) {
    if (g.model == Gust::Model::harmonic) p.gust_frequencies(g.train - 1) = g.frequency_rad_s;
  }
  p.X1 = s.lmi.x1;
  p.X2 = s.lmi.x2;
  p.H1 = s.lmi.h1;
  p.H2 = s.lmi.h2;
  p.epsilon = s.lmi.epsilon;
  p.phi = s.lmi.varphi;
  p.rho_M = s.amets.rho_max;
  p.Lambda = s.lmi.lambda;
  p.sigma = s.lmi.sigma;
  p.rho1 = s.lmi.rho1;
  p.rho2 = s.lmi.rho2;
  p.vartheta = s.amets.attack_period_s;
  return p;
}

static_assert(LmiParams{}.pole_max_per_s == synthesis::SynthesisOptions{}.pole_max);

synthesis::SynthesisOptions make_synthesis_options(const Scenario& s) {
  synthesis::SynthesisOptions o;
  o.accel_max = s.lmi.accel_max_mps2;
  o.pole_max = s.lmi.pole_max_per_s;
  return o;
}

trains::FleetConfig make_fleet_config(const Scenario& s) {
  trains::FleetConfig c;
  c.topology = scenario_topology(s);
  // Exact: the fleet keeps this configuration for the whole run (grown by doubling, 9 followers
  // held room for 16).
  c.followers.reserve(s.followers.size());
  for (const TrainSpec& t : s.followers) {
    trains::FollowerConfig f;
    f.train = train_params(t.vehicle);
    f.initial_position = t.position_m;
    f.initial_velocity = t.velocity_mps;
    c.followers.push_back(f);
  }
  for (const Gust& g : s.gusts) {
    trains::FollowerConfig& f = c.followers.at(g.train - 1);
    if (g.model == Gust::Model::harmonic) {
      f.harmonic.chi = g.frequency_rad_s;
      f.harmonic.d0[0] = g.initial_state[0];
      f.harmonic.d0[1] = g.initial_state[1];
    } else {
      f.cosine_gusts.push_back(trains::CosineGust{g.amplitude_n, g.start_s, g.end_s});
    }
  }
  c.leader.initial_position = s.leader.position_m;
  c.leader.initial_velocity = s.leader.velocity_mps;
  for (const LeaderPhase& p : s.leader_profile.phases) {
    c.leader.phases.push_back({phase_kind(p.kind), p.duration_s, p.accel_mps2});
  }
  AmetsParams amets = s.amets;  // in force after each timeline `set`
  for (const TimelineAction& a : s.timeline) {
    if (a.kind == TimelineAction::Kind::leader_brake) apply_leader_brake(c.leader, a.at_s, a.speed_mps, a.decel_mps2);
    if (a.kind == TimelineAction::Kind::set) {
      apply_set(amets, a);
      c.amets_changes.push_back(
          {seconds(a.at_s), amets_params(amets, s.controller), seconds(amets.attack_period_s)});
    }
  }
  c.spacing = s.spacing_m;
  c.divergence_limit = s.simulation.divergence_limit_m;  // 0: half the spacing
  for (const LineSection& l : s.line) {
    c.line.segments.push_back({l.from_m, l.to_m, l.gradient_permille, l.curve_radius_m, l.tunnel_length_m});
  }
  c.mode = s.train_mode == "realistic" ? trains::TrainMode::realistic : trains::TrainMode::ideal;
  c.gains.k = vec2(s.gains.k);
  c.gains.l = vec2(s.gains.l);
  c.gains.f = vec2(s.controller.f);
  c.gains.d = mat2(s.controller.d);
  c.gains.e = mat2(s.controller.e);
  c.gains.c = vec2(s.controller.c);
  c.dob = s.controller.disturbance_observer == "none"      ? trains::DobMode::none
          : s.controller.disturbance_observer == "literal" ? trains::DobMode::literal
                                                           : trains::DobMode::local;
  c.leader_acceleration = s.controller.leader_acceleration == "unknown_input"
                              ? trains::LeaderAcceleration::unknown_input
                              : trains::LeaderAcceleration::feedforward;
  c.information = s.controller.information == "paper" ? trains::InformationModel::paper
                                                      : trains::InformationModel::network;
  c.estimate_prediction = s.controller.estimate_prediction == "nominal" ? trains::EstimatePrediction::nominal
                                                                        : trains::EstimatePrediction::closed_loop;
  c.amets = amets_params(s.amets, s.controller);
  c.sampling_period = seconds(s.simulation.sampling_period_s);
  c.hybrid_period = seconds(s.amets.attack_period_s);
  c.detector = s.detector.enabled;
  c.identification.alpha = s.detector.alpha;
  c.identification.epsilon = s.detector.epsilon;
  c.identification.tau_i = seconds(s.detector.period_s);
  c.identification.guard = seconds(s.detector.guard_s);
  c.identification.policy = relay_policy(s.detector.relay);
  c.record_period = seconds(s.outputs.record_period_s);
  c.duration = seconds(s.simulation.duration_s);
  if (s.simulation.max_substep_s) c.max_substep = *s.simulation.max_substep_s;
  if (s.controller.leader_position_tolerance_m) c.leader_position_tolerance = *s.controller.leader_position_tolerance_m;
  if (s.controller.leader_velocity_tolerance_mps) c.leader_velocity_tolerance = *s.controller.leader_velocity_tolerance_mps;
  if (s.controller.leader_heartbeat_s) c.leader_heartbeat = seconds(*s.controller.leader_heartbeat_s);
  if (s.controller.max_sample_age_s) c.max_sample_age = seconds(*s.controller.max_sample_age_s);
  if (s.controller.follower_heartbeat_s) c.follower_heartbeat = seconds(*s.controller.follower_heartbeat_s);
  c.hold = s.controller.hold == "sampled" ? trains::ControlHold::sampled : trains::ControlHold::continuous;
  return c;
}

net::LineLayout make_line_layout(const Scenario& s) {
  const LineLayoutSpec& l = s.network.line;
  net::LineLayout out;
  if (l.cells.empty()) {
    out.cells = net::LineLayout::regular_cells(l.length_m, l.cell_spacing_m, l.cell_overlap_m);
  } else {
    for (const auto& c : l.cells) out.cells.push_back({c.at(0), c.at(1)});
  }
  out.rbc_borders_m = l.rbc_borders_m;
  out.rbc_announce_m = l.rbc_announce_m;
  out.session_setup = seconds(l.session_setup_s);
  out.cell_gap = seconds(l.cell_handover_gap_s);
  out.radios = static_cast<int>(l.radios);
  out.check_period = seconds(l.check_period_s);
  return out;
}

namespace {

// Every platoon's leader, the cells and RBCs of the line at the start positions.
void apply_layout(const Scenario& s, net::GsmrConfig& c) {
  for (net::NodeId o : platoon_offsets(s)) c.leaders.push_back(o);
  if (!s.network.line.enabled) return;
  const net::LineLayout layout = make_line_layout(s);
  std::vector<std::vector<net::NodeId>> covers;
  net::LineHandover::initial(layout, start_positions(s), covers, c.rbc_of);
  c.cells.clear();
  for (auto& cv : covers) c.cells.push_back(net::CellConfig{std::move(cv)});
  c.rbc_count = layout.rbc_count();
}

}  // namespace

net::GsmrConfig make_network_config(const Scenario& s) {
  const NetworkSpec& n = s.network;
  if (n.model == "ideal") {
    net::GsmrConfig c = net::GsmrConfig::ideal();
    if (!s.platoons.empty() || n.line.enabled) apply_layout(s, c);
    return c;
  }
  net::GsmrConfig c = n.preset == "ideal" ? net::GsmrConfig::ideal() : net::GsmrConfig::realistic();
  if (n.radio_rate_bps) c.radio_rate_bps = static_cast<std::uint64_t>(std::llround(*n.radio_rate_bps));
  if (n.radio_delay_s) c.radio_delay = seconds(*n.radio_delay_s);
  if (n.radio_queue_capacity) c.radio_queue_capacity = *n.radio_queue_capacity;
  if (n.core_latency_s) c.core_latency = seconds(*n.core_latency_s);
  if (n.rbc_processing_s) c.rbc_processing = seconds(*n.rbc_processing_s);
  if (n.rbc_queue_capacity) c.rbc_queue_capacity = *n.rbc_queue_capacity;
  if (n.framing_overhead_bytes) c.framing_overhead_bytes = *n.framing_overhead_bytes;
  if (n.rbc_service_s) c.rbc_service = seconds(*n.rbc_service_s);
  if (n.rbc_interconnect_latency_s) c.rbc_interconnect_latency = seconds(*n.rbc_interconnect_latency_s);
  if (n.sizes.header_bits) c.sizes.header_bits = *n.sizes.header_bits;
  if (n.sizes.state_sample_bits) c.sizes.state_sample_bits = *n.sizes.state_sample_bits;
  if (n.sizes.estimate_bits) c.sizes.estimate_bits = *n.sizes.estimate_bits;
  if (n.sizes.identification_bits) c.sizes.identification_bits = *n.sizes.identification_bits;
  if (n.sizes.safety_bytes) c.sizes.safety_bytes = *n.sizes.safety_bytes;
  if (n.loss_probability) {
    c.uplink.bernoulli_loss = *n.loss_probability;
    c.downlink.bernoulli_loss = *n.loss_probability;
  }
  const std::size_t nodes = total_trains(s);
  if (n.cell_layout == "interleaved") c.cells = net::GsmrConfig::interleaved_cells(nodes);
  if (n.cell_layout == "single") c.cells = net::GsmrConfig::single_cell(nodes);
  if (n.cell_layout == "explicit") {
    c.cells.clear();
    for (const auto& covers : n.cells) c.cells.push_back(net::CellConfig{std::vector<net::NodeId>(covers.begin(), covers.end())});
  }
  for (std::uint32_t rbc : n.core_links) c.core_links.push_back(net::CoreLinkConfig{rbc});
  c.rbc_of = n.rbc_of;
  if (!s.platoons.empty() || n.line.enabled) apply_layout(s, c);
  return c;
}

net::AttackTarget parse_target(const std::string& name) {
  const auto colon = name.find(':');
  if (colon == std::string::npos) throw std::invalid_argument("unknown network element '" + name + "'");
  const std::string kind = name.substr(0, colon);
  const std::string rest = name.substr(colon + 1);
  if (kind == "radio") return net::AttackTarget::radio(parse_index(rest, name));
  if (kind == "cell") return net::AttackTarget::cell(parse_index(rest, name));
  if (kind == "core") return net::AttackTarget::core_link(parse_index(rest, name));
  if (kind == "rbc") return net::AttackTarget::rbc(parse_index(rest, name));
  if (kind == "relay") {
    const auto arrow = rest.find("->");
    if (arrow == std::string::npos) throw std::invalid_argument("unknown network element '" + name + "'");
    return net::AttackTarget::relay(parse_index(rest.substr(0, arrow), name), parse_index(rest.substr(arrow + 2), name));
  }
  throw std::invalid_argument("unknown network element '" + name + "'");
}

namespace {

// expand_target() with the line's cell index built at most once into `index`, however many
// section targets are expanded (built per target, S section targets on C cells cost O(S * C)).
std::vector<net::AttackTarget> expand_target(const Scenario& s, const std::string& name,
                                             std::optional<net::CellIndex>& index) {
  if (name.rfind("platoon:", 0) == 0) {
    const std::string platoon = name.substr(8);
    const std::vector<net::NodeId> offsets = platoon_offsets(s);
    for (std::size_t p = 0; p < s.platoons.size(); ++p) {
      if (s.platoons[p].name != platoon) continue;
      std::vector<net::AttackTarget> out;
      for (std::size_t i = 0; i <= s.platoons[p].followers.size(); ++i) {
        out.push_back(net::AttackTarget::radio(offsets[p] + static_cast<net::NodeId>(i)));
      }
      return out;
    }
    throw std::invalid_argument("unknown platoon in '" + name + "'");
  }
  if (name.rfind("section:", 0) == 0) {
    const std::string rest = name.substr(8);
    const auto dash = rest.find('-', 1);
    if (!s.network.line.enabled || dash == std::string::npos) {
      throw std::invalid_argument("'" + name + "' needs network.line and section:<from>-<to>");
    }
    const double from = std::stod(rest.substr(0, dash));
    const double to = std::stod(rest.substr(dash + 1));
    if (!index) index.emplace(make_line_layout(s).cells);
    std::vector<net::AttackTarget> out;
    for (std::uint32_t c : index->cells_in(from, to)) {
      out.push_back(net::AttackTarget::cell(c));
    }
    if (out.empty()) throw std::invalid_argument("'" + name + "' covers no cell of network.line");
    return out;
  }
  return {parse_target(name)};
}

}  // namespace

std::vector<net::AttackTarget> expand_target(const Scenario& s, const std::string& name) {
  std::optional<net::CellIndex> index;
  return expand_target(s, name, index);
}

std::vector<Interval> make_intervals(const Scenario& s) {
  std::vector<Interval> out;
  std::optional<net::CellIndex> index;  // the line's, once for every section target
  for (const AttackSpec& a : s.attacks) {
    // A platoon or a line section is several elements: one interval (and attack row) each.
    for (const net::AttackTarget& t : expand_target(s, a.target, index)) {
      out.push_back({net::AttackWindow{t, seconds(a.start_s), seconds(a.end_s), a.loss_probability}, a.target, false});
    }
  }
  for (const AttackSpec& a : s.failures) {
    if (!(a.end_s > a.start_s)) continue;
    // A link failure is not an attack: it belongs to the baseline against which the network
    // classifies every attack interval (net/gsmr_network.h, CLASSIFICATION).
    for (const net::AttackTarget& t : expand_target(s, a.target, index)) {
      net::AttackWindow window{t, seconds(a.start_s), seconds(a.end_s), 1.0};
      window.failure = true;
      out.push_back({window, a.target, true});
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Interval& x, const Interval& y) { return x.window.start < y.window.start; });
  return out;
}

struct Simulation::Impl {
  // `platoon_configs`: one fleet configuration per platoon (empty: the scenario's one fleet).
  // Takes `s` over (resolved_yaml already dropped): one copy of the scenario per run.
  Impl(Scenario&& taken, std::uint64_t seed_value, std::vector<trains::FleetConfig> platoon_configs,
       const SimulationHooks& hooks)
      : scenario(std::move(taken)),
        seed(seed_value),
        ctx(seed_value),
        intervals(make_intervals(scenario)),
        fleet_config(platoon_configs.empty() ? make_fleet_config(scenario) : platoon_configs.front()),
        network(ctx.scheduler, ctx.random, platoon_configs.empty() ? fleet_config.topology : line_topology(scenario),
                make_network_config(scenario)),
        log(total_trains(scenario) - 1) {
    network.set_packet_log(&log);
    std::vector<net::AttackWindow> windows;
    for (const Interval& i : intervals) windows.push_back(i.window);
    if (!windows.empty()) network.schedule_attacks(windows);
    if (platoon_configs.empty()) {
      if (hooks.wrap_network) {
        wrapper = hooks.wrap_network(ctx, network, fleet_config.topology);
        wrapper->set_packet_log(&log);
      }
      fleets.push_back(std::make_unique<trains::Fleet>(
          ctx, wrapper ? *wrapper : static_cast<net::DeliveryModel&>(network), fleet_config));
      offsets.push_back(0);
      if (hooks.on_fleet) hooks.on_fleet(*fleets.front());
    } else {
      if (hooks.wrap_network || hooks.on_fleet) {
        throw std::invalid_argument("a scenario with platoons cannot be run with simulation hooks (railcosim live takes one platoon)");
      }
      offsets = platoon_offsets(scenario);
      for (std::size_t p = 0; p < platoon_configs.size(); ++p) {
        platoon_configs[p].train_id_offset = offsets[p];
        views.push_back(std::make_unique<net::PlatoonView>(network, offsets[p]));
        fleets.push_back(
            std::make_unique<trains::Fleet>(ctx, *views.back(), std::move(platoon_configs[p]), &fleet_shared));
      }
      fleet_config = fleets.front()->config();
    }
    if (scenario.network.line.enabled) {
      handover = std::make_unique<net::LineHandover>(
          ctx.scheduler, network, make_line_layout(scenario), [this](net::NodeId n) { return position(n); },
          ctx.recorder.find(fleet_config.table_prefix + "events"));
    }
  }

  // Global node -> its platoon's fleet and local id.
  double position(net::NodeId n) const {
    const std::size_t p = static_cast<std::size_t>(std::upper_bound(offsets.begin(), offsets.end(), n) - offsets.begin()) - 1;
    return fleets[p]->position(n - offsets[p]);
  }

  trains::FleetSummary merged_summary() const {
    if (fleets.size() == 1) return fleets.front()->summary();
    trains::FleetSummary out;
    // Reserved: growing by doubling held up to twice the followers' summaries at the end of a run
    // (its memory peak with a short slice; issue 12, scale).
    std::size_t followers = 0;
    for (const auto& f : fleets) followers += f->config().followers.size();
    out.followers.reserve(followers);
    for (std::size_t p = 0; p < fleets.size(); ++p) {
      trains::FleetSummary one = fleets[p]->summary();
      for (trains::FollowerSummary& f : one.followers) {
        f.train += offsets[p];
        out.followers.push_back(std::move(f));
      }
      out.leader_sent += one.leader_sent;
      out.identification_sent += one.identification_sent;
      if (one.diverged && (!out.diverged || one.diverged_at < out.diverged_at)) {  // the first platoon to stop
        out.diverged_at = one.diverged_at;
        out.non_finite_train = one.non_finite_train ? std::optional(*one.non_finite_train + offsets[p]) : std::nullopt;
      }
      out.diverged = out.diverged || one.diverged;
      out.end_time = std::max(out.end_time, one.end_time);
    }
    return out;
  }

  Scenario scenario;
  std::uint64_t seed;
  core::SimContext ctx;
  std::vector<Interval> intervals;
  trains::FleetConfig fleet_config;  // platoon 0's
  net::GsmrNetwork network;
  net::PacketLog log;
  std::unique_ptr<net::DeliveryModel> wrapper;  // SimulationHooks::wrap_network (one platoon only)
  std::vector<net::NodeId> offsets;  // first global node id of each platoon
  std::vector<std::unique_ptr<net::PlatoonView>> views;
  // The platoons' fleets share the linear parts of their followers' models (built once per
  // distinct set of inputs) and one outbox; declared before the fleets, which hold pointers
  // into it.
  trains::FleetShared fleet_shared;
  std::vector<std::unique_ptr<trains::Fleet>> fleets;
  std::unique_ptr<net::LineHandover> handover;
  trains::FleetSummary summary;
  std::optional<synthesis::SynthesisResult> synthesis;
  core::Time slice_end;
  double wall_time_s = 0.0;
};

Simulation::Simulation(const Scenario& scenario, std::uint64_t seed, GainCache* gains,
                       const SimulationHooks& hooks)
    : Simulation(Scenario(scenario), seed, gains, hooks) {}

Simulation::Simulation(Scenario&& taken, std::uint64_t seed, GainCache* gains, const SimulationHooks& hooks) {
  std::string().swap(taken.resolved_yaml);  // see Simulation::scenario()
  const Scenario& scenario = taken;
  if (!scenario.platoons.empty()) {
    // One fleet per platoon; platoons posing the same gain problem share one synthesis.
    GainCache local;
    GainCache& cache = gains ? *gains : local;
    std::vector<trains::FleetConfig> configs;
    configs.reserve(scenario.platoons.size());
    std::optional<synthesis::SynthesisResult> first;
    for (std::size_t p = 0; p < scenario.platoons.size(); ++p) {
      Scenario q = platoon_scenario(scenario, p);
      if (q.gains.synthesize) {
        const auto r = cache.synthesize(make_gain_problem(q), make_synthesis_options(q));
        if (!r->feasible) throw std::runtime_error("gain synthesis failed for platoon " + scenario.platoons[p].name + ": " + r->message);
        q.gains.k = {r->K(0, 0), r->K(0, 1)};
        q.gains.l = {r->L(0, 0), r->L(1, 0)};
        if (p == 0) first = *r;
      }
      configs.push_back(make_fleet_config(q));
    }
    impl_ = std::make_unique<Impl>(std::move(taken), seed, std::move(configs), hooks);
    impl_->synthesis = std::move(first);
    impl_->slice_end = impl_->ctx.scheduler.now();
    return;
  }
  Scenario& s = taken;
  std::optional<synthesis::SynthesisResult> synthesized;
  if (s.gains.synthesize) {
    const synthesis::GainProblem problem = make_gain_problem(s);
    const synthesis::SynthesisOptions options = make_synthesis_options(s);
    synthesized = gains ? *gains->synthesize(problem, options) : synthesis::synthesize(problem, options);
    const synthesis::SynthesisResult& r = *synthesized;
    if (!r.feasible) throw std::runtime_error("gain synthesis failed: " + r.message);
    s.gains.k = {r.K(0, 0), r.K(0, 1)};
    s.gains.l = {r.L(0, 0), r.L(1, 0)};
  }
  impl_ = std::make_unique<Impl>(std::move(taken), seed, std::vector<trains::FleetConfig>{}, hooks);
  impl_->synthesis = std::move(synthesized);
  impl_->slice_end = impl_->ctx.scheduler.now();
}

Simulation::~Simulation() = default;

void Simulation::run(const RunOptions& options, const std::function<void()>& after_slice) {
  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  clock::duration outside{};  // spent in after_slice
  core::Scheduler& scheduler = impl_->ctx.scheduler;
  const core::Time start = scheduler.now();
  const core::Time end = start + impl_->fleet_config.duration;
  if (options.fail_at_s) {
    scheduler.schedule_at(start + seconds(*options.fail_at_s),
                          [] { throw std::runtime_error("fault injected by RunOptions::fail_at_s"); },
                          "injected fault");
  }
  const bool progress = options.progress && options.progress_interval_s > 0;
  const core::Time progress_step = progress ? seconds(options.progress_interval_s) : end - start;
  // Without a sink nothing needs draining: one slice per progress step, as before slicing.
  const bool draining = after_slice && options.slice_s > 0;
  const core::Time longest = draining ? seconds(options.slice_s) : end - start;
  // A step that rounds to 0 ns would never advance the loop below.
  if (progress_step <= core::Time::zero() || longest <= core::Time::zero()) {
    throw std::invalid_argument("Simulation::run: progress_interval_s and slice_s must be 0 (off) or >= 1 ns");
  }
  // The row budget (RunOptions::slice_rows): at sampling instants (those make most rows) the
  // rows produced since the last drain are counted, and past the budget the slice ends there.
  // The next count is as many sampling periods later as the rest of the budget lasts at the
  // highest rate per period seen so far (at least one): a run far below the budget (the paper
  // case at h = 1 ms: ~10 rows per period) counts about once per slice, not 1000 times.
  // Counted, not timed: the drains are the same on every machine (and the files do not depend
  // on them anyway).
  const core::Time check_step = impl_->fleet_config.sampling_period;
  const bool checking = draining && options.slice_rows > 0 && check_step > core::Time::zero() && check_step < longest;
  std::uint64_t rows_at_drain = rows_produced();
  std::uint64_t rows_at_check = rows_at_drain;
  core::Time last_check = start;
  std::uint64_t peak_per_period = 1;
  core::Time next_progress = std::min(end, start + progress_step);
  core::Time next_drain = std::min(end, start + longest);
  core::Time next_check = checking ? std::min(end, start + check_step) : end;
  for (core::Time t = start; t < end;) {
    t = std::min({next_progress, next_drain, next_check});
    if (options.pace) {
      for (core::Time next = scheduler.next_time(); next <= t; next = scheduler.next_time()) {
        options.pace(next.ns());
        if (scheduler.next_time() <= t) scheduler.step();
      }
    }
    scheduler.run_until(t);
    impl_->slice_end = t;
    if (checking && t == next_check) {
      const std::uint64_t rows = rows_produced();
      const auto periods = static_cast<std::uint64_t>(std::max<std::int64_t>(1, (t - last_check).ns() / check_step.ns()));
      peak_per_period = std::max(peak_per_period, (rows - rows_at_check + periods - 1) / periods);
      rows_at_check = rows;
      last_check = t;
      const std::uint64_t since_drain = rows - rows_at_drain;
      if (since_drain > options.slice_rows) next_drain = t;
      const std::uint64_t left = next_drain == t ? options.slice_rows : options.slice_rows - since_drain;
      // At most to the end of the run (so that a huge budget cannot overflow the time).
      const auto to_end = static_cast<std::uint64_t>((end - t).ns() / check_step.ns()) + 1;
      const auto steps = static_cast<std::int64_t>(std::clamp<std::uint64_t>(left / peak_per_period, 1, to_end));
      next_check = std::min(end, t + check_step * steps);
    }
    if (t == next_drain) {
      next_drain = std::min(end, t + longest);
      if (checking) rows_at_drain = rows_produced();
      if (after_slice) {
        const auto before = clock::now();
        after_slice();
        outside += clock::now() - before;
      }
    }
    if (t == next_progress) {
      next_progress = std::min(end, t + progress_step);
      if (progress) options.progress((t - start).seconds(), impl_->fleet_config.duration.seconds());
    }
  }
  impl_->summary = impl_->merged_summary();
  impl_->wall_time_s = std::chrono::duration<double>(clock::now() - started - outside).count();
}

core::Time Simulation::slice_end() const { return impl_->slice_end; }

std::uint64_t Simulation::rows_produced() const {
  std::uint64_t n = impl_->log.copies_opened();
  for (const core::RecordTable& t : impl_->ctx.recorder.tables()) n += t.appended();
  return n;
}

const Scenario& Simulation::scenario() const { return impl_->scenario; }
std::uint64_t Simulation::seed() const { return impl_->seed; }
const core::Recorder& Simulation::recorder() const { return impl_->ctx.recorder; }
core::Recorder& Simulation::recorder() { return impl_->ctx.recorder; }
const trains::FleetConfig& Simulation::fleet_config() const { return impl_->fleet_config; }
const trains::FleetSummary& Simulation::summary() const { return impl_->summary; }
const net::PacketLog& Simulation::packet_log() const { return impl_->log; }
net::PacketLog& Simulation::packet_log() { return impl_->log; }
const std::optional<synthesis::SynthesisResult>& Simulation::synthesis() const { return impl_->synthesis; }
const std::vector<Interval>& Simulation::intervals() const { return impl_->intervals; }
const std::vector<net::AttackRow>& Simulation::attack_rows() const { return impl_->network.attacks(); }
double Simulation::wall_time_s() const { return impl_->wall_time_s; }
std::size_t Simulation::platoons() const { return impl_->fleets.size(); }
const trains::Fleet& Simulation::fleet(std::size_t platoon) const { return *impl_->fleets.at(platoon); }
const net::HandoverCounts* Simulation::handovers() const {
  return impl_->handover ? &impl_->handover->counts() : nullptr;
}
const net::GsmrNetwork& Simulation::network() const { return impl_->network; }

}  // namespace railcosim::scenarios
