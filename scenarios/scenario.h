#pragma once
// The typed form of a scenario file: plain values, no behaviour. scenarios/scenario_loader.h fills it
// from YAML (strictly: every key below is documented in docs/scenarios.md with unit, default and
// example); scenarios/simulation.h turns it into one run. Units are SI unless a name says otherwise
// (mass in tonnes, gradient in per mille, forces in N, power in kW).
//
// Every model parameter is declared once beside its model (trains/*_parameters.h,
// net/*_parameters.h: key, unit, range, help); scenarios/scenario_parameters.h maps the sections
// below onto those declarations, and the defaults below are read off the default-constructed
// models (one default per parameter; the test EveryScenarioDefaultIsTheModelDefault checks them).
// std::optional fields: unset = the model's value.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "net/identification_detector.h"
#include "trains/fleet.h"
#include "trains/amets.h"
#include "trains/train_model.h"

namespace railcosim::scenarios {

// The models' fixed-size defaults as the scenario's lists.
inline std::vector<double> as_vector(const trains::Vec2& v) { return {v[0], v[1]}; }
inline std::vector<std::vector<double>> as_rows(const trains::Mat2& m) {
  return {{m[0][0], m[0][1]}, {m[1][0], m[1][1]}};
}

struct SimulationSettings {
  double duration_s = 0.0;          // required
  double sampling_period_s = trains::FleetConfig{}.sampling_period.seconds();  // h
  std::uint64_t seed = 1;
  double divergence_limit_m = 0.0;  // 0 = trains.spacing / 2 (trains::FleetConfig::divergence_limit)
  std::optional<double> max_substep_s;  // trains::FleetConfig::max_substep
  bool operator==(const SimulationSettings&) const = default;
};

// Rolling-stock parameters (defaults: CRH380BL, docs/sources.md sections 1-2; trains/train_model.h).
struct VehicleParams {
  double mass_t = trains::TrainParams{}.mass / 1000.0;
  double davis_c0_n = trains::DavisCoefficients{}.c0;
  double davis_c1_n_per_mps = trains::DavisCoefficients{}.c1;
  double davis_c2_n_per_mps2 = trains::DavisCoefficients{}.c2;
  double max_traction_force_n = trains::ForceLimits{}.max_traction_force;
  double max_traction_power_kw = trains::ForceLimits{}.max_traction_power / 1000.0;
  double max_braking_decel_mps2 = trains::ForceLimits{}.max_braking_decel;
  double max_braking_power_kw = trains::ForceLimits{}.max_braking_power / 1000.0;  // 0 = no limit
  bool operator==(const VehicleParams&) const = default;
};

struct TrainSpec {
  std::string name;  // "leader", "train1", ...
  double position_m = 0.0;
  double velocity_mps = 0.0;
  VehicleParams vehicle;
  bool operator==(const TrainSpec&) const = default;
};

struct LineSection {
  double from_m = 0.0;
  double to_m = 0.0;
  double gradient_permille = 0.0;  // positive uphill
  double curve_radius_m = 0.0;     // 0 = straight
  double tunnel_length_m = 0.0;    // 0 = open air
  bool operator==(const LineSection&) const = default;
};

struct LeaderPhase {
  enum class Kind { cruise, traction, coast, braking };
  Kind kind = Kind::cruise;
  double duration_s = 0.0;
  double accel_mps2 = 0.0;  // signed: traction > 0, coast <= 0, braking < 0, cruise 0
  bool operator==(const LeaderPhase&) const = default;
};

struct LeaderProfile {
  // Empty: cruise at the initial speed (the paper's x0' = A x0). A speed table in the file is
  // turned into phases of constant acceleration between its rows.
  std::vector<LeaderPhase> phases;
  bool operator==(const LeaderProfile&) const = default;
};

struct Gust {
  enum class Model { harmonic, one_minus_cos };
  std::uint32_t train = 1;  // follower index 1..N
  Model model = Model::harmonic;
  // harmonic (eq. 6): d' = [[0, χ], [-χ, 0]] d, d(0) = initial_state
  double frequency_rad_s = 1.0;
  std::vector<double> initial_state{0.0, 0.0};
  // one_minus_cos (eq. 5): G(t) = ϖ/2 (1 - cos(2π (t - t0)/(tf - t0))) on [t0, tf], a force
  // resisting motion (head wind; negative = tail wind)
  double amplitude_n = 0.0;
  double start_s = 0.0;
  double end_s = 0.0;
  bool operator==(const Gust&) const = default;
};

struct TopologySpec {
  enum class Kind { chain, star, explicit_adjacency };
  Kind kind = Kind::chain;
  std::vector<std::vector<int>> adjacency;  // explicit: N rows of N+1 entries (column 0 = leader)
  bool operator==(const TopologySpec&) const = default;
};

struct ControllerParams {
  std::string disturbance_observer = "local";           // local | literal | none
  std::string leader_acceleration = "feedforward";      // feedforward | unknown_input
  std::string information = "network";                 // network | paper (trains::InformationModel)
  std::string estimate_prediction = "closed_loop";      // closed_loop | nominal
  std::optional<double> max_sample_age_s;               // unset: the model's (2.5 s)
  std::optional<double> follower_heartbeat_s;           // unset: the model's (0 = off)
  std::string hold = "continuous";                      // continuous | sampled (trains::ControlHold)
  std::vector<double> c = as_vector(trains::ControlGains{}.c);              // C (1x2)
  std::vector<std::vector<double>> d = as_rows(trains::ControlGains{}.d);  // D (2x2)
  std::vector<std::vector<double>> e = as_rows(trains::ControlGains{}.e);  // E (2x2)
  std::vector<double> f = as_vector(trains::ControlGains{}.f);              // F (1x2), D = B F
  // The leader's broadcast rule (trains::FleetConfig::leader_*); unset: the model's.
  std::optional<double> leader_position_tolerance_m;
  std::optional<double> leader_velocity_tolerance_mps;
  std::optional<double> leader_heartbeat_s;
  bool operator==(const ControllerParams&) const = default;
};

struct AmetsParams {
  std::vector<double> weights = trains::AmetsParams{}.weights;  // ω_1..ω_m, sum 1
  double rho_min = trains::AmetsParams{}.rho_min;                // ϱ_i
  double rho_max = trains::AmetsParams{}.rho_max;                // ϱ_M
  double gamma = trains::AmetsParams{}.gamma;                    // γ
  bool fixed_threshold = trains::AmetsParams{}.law == trains::ThresholdLaw::fixed;  // Table 2
  double attack_period_s = trains::FleetConfig{}.hybrid_period.seconds();  // ϑ, trigger period while β = 1
  bool operator==(const AmetsParams&) const = default;
};

struct LmiParams {  // Theorem 2 and condition (31)
  double x1 = 1.0, x2 = 21.0, h1 = 10.0, h2 = 1.65;
  double epsilon = 0.25, varphi = 0.001, lambda = 5.0, sigma = 0.005;
  double rho1 = 1.0, rho2 = 1.0;  // ρ1, ρ2 of (30), not given in the paper
  // Bounds of the design search (synthesis::SynthesisOptions, `gains: synthesize` and the design
  // `railcosim gains` reports): demanded acceleration (none: unbounded) and poles of A − BK.
  std::optional<double> accel_max_mps2;
  double pole_max_per_s = 5.0;  // = synthesis::SynthesisOptions{}.pole_max (static_assert in simulation.cpp)
  bool operator==(const LmiParams&) const = default;
};

struct GainsSpec {
  bool synthesize = false;
  // Defaults: trains::ControlGains. The paper's printed K = [-864.8314 -767.2462] does not make
  // A - BK Hurwitz under u = -K x̂ (see `railcosim gains`).
  std::vector<double> l = as_vector(trains::ControlGains{}.l);  // observer gain L (2x1)
  std::vector<double> k = as_vector(trains::ControlGains{}.k);  // controller gain K (1x2)
  bool operator==(const GainsSpec&) const = default;
};

struct DetectorParams {
  bool enabled = true;  // trains::FleetConfig::detector
  double alpha = net::IdentificationParams{}.alpha;
  double epsilon = net::IdentificationParams{}.epsilon;
  double period_s = net::IdentificationParams{}.tau_i.seconds();  // τ_I
  double guard_s = 0.0;  // the loader's default: simulation.sampling_period
  // Same default as trains::FleetConfig: relay on the fixed τ_I grid whether triggering or not.
  // The paper's policy ("when_not_triggering") raises false alarms in an event-triggered fleet
  // (docs/model.md §4, "Where the paper's 0 % false-positive claim holds").
  std::string relay = "always";
  bool operator==(const DetectorParams&) const = default;
};

// net::MessageSizes, field by field (unset: the model's).
struct MessageSizeSpec {
  std::optional<std::uint32_t> header_bits;
  std::optional<std::uint32_t> state_sample_bits;
  std::optional<std::uint32_t> estimate_bits;
  std::optional<std::uint32_t> identification_bits;
  std::optional<std::uint32_t> safety_bytes;
  bool operator==(const MessageSizeSpec&) const = default;
};

// Cells and RBC areas along the line by kilometre posts, with handover (net/line_layout.h,
// net/line_handover.h). enabled = the scenario has network.line; then it replaces cells/rbc_of.
struct LineLayoutSpec {
  bool enabled = false;
  double length_m = 0.0;            // regular cells from 0 to length (when `cells` is empty)
  double cell_spacing_m = 4000.0;   // docs/sources.md §6 (BTS spacing 3-5 km, Low)
  double cell_overlap_m = 0.0;      // > 0: neighbouring cells both cover this much (redundancy)
  std::vector<std::vector<double>> cells;  // explicit [from, to] per cell, m
  std::vector<double> rbc_borders_m;       // borders between RBC areas, ascending
  double rbc_announce_m = 2000.0;
  double session_setup_s = 8.5;
  double cell_handover_gap_s = 0.3;
  std::uint32_t radios = 2;
  double check_period_s = 0.1;
  bool operator==(const LineLayoutSpec&) const = default;
};

// The GSM-R / RBC layout and QoS (net/gsmr_network.h). model "ideal" is the paper's instant,
// lossless network (GsmrConfig::ideal()); attacks still deny elements.
struct NetworkSpec {
  std::string model = "ideal";     // ideal | gsmr
  std::string preset = "realistic";  // gsmr: realistic | ideal, the starting point of the keys below
  std::optional<double> radio_rate_bps;
  std::optional<double> radio_delay_s;
  std::optional<std::uint32_t> radio_queue_capacity;
  std::optional<double> core_latency_s;
  std::optional<double> rbc_processing_s;
  std::optional<std::uint32_t> rbc_queue_capacity;
  std::optional<double> loss_probability;  // Bernoulli, per radio hop (uplink and downlink)
  std::optional<std::uint32_t> framing_overhead_bytes;
  std::optional<double> rbc_service_s;
  std::optional<double> rbc_interconnect_latency_s;
  MessageSizeSpec sizes;
  // Cells: "single" (one cell covers every train), "interleaved" (N+2 cells, every train covered
  // by two) or explicit lists of covered trains (0 = leader).
  std::string cell_layout = "single";
  std::vector<std::vector<std::uint32_t>> cells;
  std::vector<std::uint32_t> core_links;  // RBC of each core link; empty: one per RBC
  std::vector<std::uint32_t> rbc_of;      // RBC of each train 0..N; empty: all RBC 0
  LineLayoutSpec line;
  bool operator==(const NetworkSpec&) const = default;
};

struct AttackSpec {
  std::string target;  // a network element: "radio:3", "cell:1", "core:0", "relay:2->3"
  double start_s = 0.0;
  double end_s = 0.0;
  double loss_probability = 1.0;  // 1 = denial; < 1 = jamming (messages lost with this probability)
  bool operator==(const AttackSpec&) const = default;
};

struct TimelineAction {
  enum class Kind { leader_brake, attack_start, attack_end, gust, link_fail, link_recover, set };
  Kind kind = Kind::leader_brake;
  double at_s = 0.0;
  double speed_mps = 0.0;      // leader_brake: target speed
  double decel_mps2 = 0.0;     // leader_brake
  std::string target;          // attack_*, link_*: element name
  std::uint32_t train = 0;     // gust
  double amplitude_n = 0.0;    // gust
  double duration_s = 0.0;     // gust
  std::string parameter;       // set: one of the settable parameters (docs/scenarios.md)
  double value = 0.0;          // set: a number (rho_min, rho_max, gamma, attack_period)
  std::string word;            // set amets.threshold: adaptive | fixed
  std::vector<double> values;  // set amets.weights
  std::string value_text;      // set: the value as written (events.csv)
  bool operator==(const TimelineAction&) const = default;
};

// The `live` section: what `railcosim live` adds to a run (docs/live.md). Ignored by `run`.
struct FloodSpec {
  std::string target;          // endpoint: leader, train:N, rbc:N
  std::string kind = "junk";   // junk | replay
  std::string captured_at;     // replay: the endpoint whose accepted datagrams are resent (empty: target)
  double rate = 1000.0;        // datagrams per second
  double start_s = 0.0;        // simulated s after the start
  double duration_s = 1.0;     // simulated s
  std::uint64_t max_datagrams = 0;  // 0: rate x duration
  std::uint64_t seed = 1;
  bool operator==(const FloodSpec&) const = default;
};
struct LiveSpec {
  std::vector<FloodSpec> floods;
  double late_tolerance_s = 1e-3;  // a datagram arriving later than this after its delivery time is late
  double max_wait_s = 0.1;         // how long a delivery waits for its datagram (wall)
  double control_deadline_s = 0.05;  // an external controller's answer per sampling instant (wall)
  double external_wait_s = 30.0;     // for the external controller to register before the start
  bool operator==(const LiveSpec&) const = default;
};

// One consensus group of a multi-platoon scenario (`platoons:`): its trains, topology, gains and
// AMETS settings; everything else (simulation, network, detector, lmi, outputs) is shared.
// Unset sections take the scenario's top-level ones. See scenarios/platoons.h.
struct PlatoonSpec {
  std::string name;
  std::string train_mode = "ideal";  // its trains.mode
  double spacing_m = 0.0;
  TrainSpec leader;
  std::vector<TrainSpec> followers;
  LeaderProfile leader_profile;
  std::vector<Gust> gusts;
  TopologySpec topology;
  ControllerParams controller;
  AmetsParams amets;
  GainsSpec gains;
  bool operator==(const PlatoonSpec&) const = default;
};

struct OutputSpec {
  double record_period_s = trains::FleetConfig{}.record_period.seconds();
  bool timeseries = true;
  bool packets = true;
  bool events = true;
  bool pcap = false;  // packets.pcap (outputs/pcap_writer.h)
  bool mat = false;   // results.mat (outputs/mat_writer.h)
  bool operator==(const OutputSpec&) const = default;
};

struct Scenario {
  std::string file;                  // path the scenario was read from
  std::vector<std::string> sources;  // every file read, base first (the `base:` chain)
  std::string sha256;                // SHA-256 of the bytes of `sources`, concatenated in order
  std::string resolved_yaml;  // the scenario after base: and --set, as YAML (the run folder's scenario.yaml)
  std::string name;
  std::string description;
  SimulationSettings simulation;
  double spacing_m = trains::FleetConfig{}.spacing;  // s in eq. (4)
  std::string train_mode = "ideal";  // ideal (eq. 3) | realistic (force limits, resistances)
  TrainSpec leader;
  std::vector<TrainSpec> followers;
  std::vector<LineSection> line;
  LeaderProfile leader_profile;
  std::vector<Gust> gusts;
  TopologySpec topology;
  ControllerParams controller;
  AmetsParams amets;
  LmiParams lmi;
  GainsSpec gains;
  DetectorParams detector;
  NetworkSpec network;
  std::vector<AttackSpec> attacks;   // from `attacks` and timeline attack_start/attack_end
  std::vector<AttackSpec> failures;  // from timeline link_fail/link_recover
  std::vector<TimelineAction> timeline;
  OutputSpec outputs;
  LiveSpec live;
  // Several platoons on one network (empty: the one platoon above). When set, the fields above
  // (leader, followers, topology, ...) are platoon 0's.
  std::vector<PlatoonSpec> platoons;
  bool operator==(const Scenario&) const = default;
};

}  // namespace railcosim::scenarios
