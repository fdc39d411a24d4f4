#pragma once
// The sections of a scenario file, mapped onto the parameter declarations of the models
// (core/parameter.h). Each section's `describe` lists its declared keys in file order; the
// reader (scenarios/parameter_archives.h), the documentation (`railcosim params --markdown`,
// docs/scenarios.md) and `--set` paths all come from these lists. Keys whose value is structure
// rather than one parameter (trains.leader, trains.followers, line, gusts, topology, the
// controller matrices, network.cells, attacks, timeline) are read by
// scenarios/scenario_loader.cpp and documented in prose. outputs.files, a list of words, is read
// there too but declared here (output_files), so that `railcosim params` lists it.
#include <string_view>
#include <utility>
#include <vector>

#include "core/parameter.h"
#include "net/gsmr_parameters.h"
#include "net/identification_parameters.h"
#include "scenarios/scenario.h"
#include "trains/amets_parameters.h"
#include "trains/fleet_parameters.h"
#include "trains/train_parameters.h"

namespace railcosim::scenarios {
namespace scenario_param {

// Parameters of the scenario language itself (no model struct owns them).
inline constexpr core::ParamInfo seed{
    .key = "seed", .unit = "", .range = core::ParamRange::non_negative(),
    .help = "root of every random stream (`railcosim run --seed` overrides)"};
inline constexpr std::string_view kNetworkModels[] = {"ideal", "gsmr"};
inline constexpr core::ParamInfo network_model{
    .key = "model", .unit = "", .range = {},
    .help = "ideal: instant and lossless (no other key); gsmr: net/gsmr_network.h", .choices = kNetworkModels};
inline constexpr std::string_view kPresets[] = {"realistic", "ideal"};
inline constexpr core::ParamInfo network_preset{
    .key = "preset", .unit = "", .range = {},
    .help = "the starting values of the keys below: realistic (shown) or ideal (all 0, unlimited)",
    .choices = kPresets};

// Theorem 2 and condition (31) (synthesis/gain_synthesis.h, GainProblem).
inline constexpr core::ParamInfo lmi_x1{.key = "X1", .unit = "", .range = core::ParamRange::positive(), .help = "X1 of Theorem 2"};
inline constexpr core::ParamInfo lmi_x2{.key = "X2", .unit = "", .range = core::ParamRange::positive(), .help = "X2 of Theorem 2"};
inline constexpr core::ParamInfo lmi_h1{.key = "H1", .unit = "", .range = core::ParamRange::positive(), .help = "H1 of Theorem 2"};
inline constexpr core::ParamInfo lmi_h2{.key = "H2", .unit = "", .range = core::ParamRange::positive(), .help = "H2 of Theorem 2"};
inline constexpr core::ParamInfo lmi_epsilon{
    .key = "epsilon", .unit = "", .range = core::ParamRange::positive(), .help = "ε of condition (31); > sigma"};
inline constexpr core::ParamInfo lmi_varphi{.key = "varphi", .unit = "", .range = core::ParamRange::positive(), .help = "φ of Theorem 2"};
inline constexpr core::ParamInfo lmi_lambda{.key = "Lambda", .unit = "", .range = core::ParamRange::positive(), .help = "Λ of Theorem 2"};
inline constexpr core::ParamInfo lmi_sigma{
    .key = "sigma", .unit = "", .range = core::ParamRange::positive(), .help = "σ of condition (31); < epsilon"};
inline constexpr core::ParamInfo lmi_rho1{
    .key = "rho1", .unit = "", .range = core::ParamRange::positive(), .help = "ρ1 of (30), not given in the paper"};
inline constexpr core::ParamInfo lmi_rho2{
    .key = "rho2", .unit = "", .range = core::ParamRange::positive(), .help = "ρ2 of (30), not given in the paper"};
inline constexpr core::ParamInfo lmi_accel_max{
    .key = "accel_max", .unit = "m/s^2", .range = core::ParamRange::positive(),
    .help = "design search: bound on |k1|*20 m + |k2|*5 m/s (the demanded acceleration); absent: none",
    .default_note = "none"};
inline constexpr core::ParamInfo lmi_pole_max{
    .key = "pole_max", .unit = "1/s", .range = core::ParamRange::positive(),
    .help = "design search: both poles of A - BK within |s| <= pole_max (always applied)"};

}  // namespace scenario_param

template <class Archive>
void describe(Archive& a, SimulationSettings& s) {
  a(trains::fleet_param::duration, s.duration_s);
  a(trains::fleet_param::sampling_period, s.sampling_period_s);
  a(scenario_param::seed, s.seed);
  a(trains::fleet_param::divergence_limit, s.divergence_limit_m);
  a(trains::fleet_param::max_substep, s.max_substep_s);
}

// The scalar keys of `trains` (leader, followers and vehicle are structure).
template <class Archive>
void describe_trains(Archive& a, Scenario& s) {
  a(trains::fleet_param::mode, s.train_mode);
  a(trains::fleet_param::spacing, s.spacing_m);
}

template <class Archive>
void describe(Archive& a, VehicleParams& v) {
  a(trains::train_param::mass, v.mass_t);
  a.group("davis", [&](auto& sub) {
    sub(trains::train_param::c0, v.davis_c0_n);
    sub(trains::train_param::c1, v.davis_c1_n_per_mps);
    sub(trains::train_param::c2, v.davis_c2_n_per_mps2);
  });
  a(trains::train_param::max_traction_force, v.max_traction_force_n);
  a(trains::train_param::max_traction_power, v.max_traction_power_kw);
  a(trains::train_param::max_braking_decel, v.max_braking_decel_mps2);
  a(trains::train_param::max_braking_power, v.max_braking_power_kw);
}

// The scalar keys of `controller` (C, D, E, F are matrices, read by the loader).
template <class Archive>
void describe(Archive& a, ControllerParams& c) {
  a(trains::fleet_param::disturbance_observer, c.disturbance_observer);
  a(trains::fleet_param::leader_acceleration, c.leader_acceleration);
  a(trains::fleet_param::leader_position_tolerance, c.leader_position_tolerance_m);
  a(trains::fleet_param::leader_velocity_tolerance, c.leader_velocity_tolerance_mps);
  a(trains::fleet_param::leader_heartbeat, c.leader_heartbeat_s);
  a(trains::fleet_param::information, c.information);
  a(trains::fleet_param::estimate_prediction, c.estimate_prediction);
  a(trains::fleet_param::max_sample_age, c.max_sample_age_s);
  a(trains::fleet_param::follower_heartbeat, c.follower_heartbeat_s);
  a(trains::fleet_param::hold, c.hold);
}

template <class Archive>
void describe(Archive& a, AmetsParams& p) {
  a(trains::amets_param::weights, p.weights);
  a(trains::amets_param::rho_min, p.rho_min);
  a(trains::amets_param::rho_max, p.rho_max);
  a(trains::amets_param::gamma, p.gamma);
  a(trains::amets_param::threshold, p.fixed_threshold);
  a(trains::fleet_param::attack_period, p.attack_period_s);
}

template <class Archive>
void describe(Archive& a, LmiParams& l) {
  a(scenario_param::lmi_x1, l.x1);
  a(scenario_param::lmi_x2, l.x2);
  a(scenario_param::lmi_h1, l.h1);
  a(scenario_param::lmi_h2, l.h2);
  a(scenario_param::lmi_epsilon, l.epsilon);
  a(scenario_param::lmi_varphi, l.varphi);
  a(scenario_param::lmi_lambda, l.lambda);
  a(scenario_param::lmi_sigma, l.sigma);
  a(scenario_param::lmi_rho1, l.rho1);
  a(scenario_param::lmi_rho2, l.rho2);
  a(scenario_param::lmi_accel_max, l.accel_max_mps2);
  a(scenario_param::lmi_pole_max, l.pole_max_per_s);
}

template <class Archive>
void describe(Archive& a, DetectorParams& d) {
  a(trains::fleet_param::detector, d.enabled);
  a(net::identification_param::alpha, d.alpha);
  a(net::identification_param::epsilon, d.epsilon);
  a(net::identification_param::period, d.period_s);
  a(net::identification_param::guard, d.guard_s);
  a(net::identification_param::relay, d.relay);
}

// `network` with model: gsmr (cells, core_links, rbc_of are the layout, read by the loader).
template <class Archive>
void describe(Archive& a, NetworkSpec& n) {
  a(scenario_param::network_model, n.model);
  a(scenario_param::network_preset, n.preset);
  a(net::gsmr_param::radio_rate, n.radio_rate_bps);
  a(net::gsmr_param::framing_overhead, n.framing_overhead_bytes);
  a(net::gsmr_param::radio_delay, n.radio_delay_s);
  a(net::gsmr_param::radio_queue_capacity, n.radio_queue_capacity);
  a(net::gsmr_param::core_latency, n.core_latency_s);
  a(net::gsmr_param::rbc_service, n.rbc_service_s);
  a(net::gsmr_param::rbc_processing, n.rbc_processing_s);
  a(net::gsmr_param::rbc_queue_capacity, n.rbc_queue_capacity);
  a(net::gsmr_param::rbc_interconnect_latency, n.rbc_interconnect_latency_s);
  a(net::gsmr_param::loss, n.loss_probability);
  a.group("sizes", [&](auto& sub) {
    sub(net::gsmr_param::header_bits, n.sizes.header_bits);
    sub(net::gsmr_param::state_sample_bits, n.sizes.state_sample_bits);
    sub(net::gsmr_param::estimate_bits, n.sizes.estimate_bits);
    sub(net::gsmr_param::identification_bits, n.sizes.identification_bits);
    sub(net::gsmr_param::safety_bytes, n.sizes.safety_bytes);
  });
}

namespace scenario_param {
inline constexpr core::ParamInfo output_pcap{
    .key = "pcap", .unit = "", .range = {},
    .help = "also write packets.pcap: one record per delivered or dropped copy (docs/outputs.md)"};
inline constexpr core::ParamInfo output_mat{
    .key = "mat", .unit = "", .range = {},
    .help = "also write results.mat (MAT v5): the CSV files' columns and the summary (docs/outputs.md)"};
// A list of these words (any order, [] = none); not in describe(OutputSpec): no archive reads lists of words.
inline constexpr std::string_view kOutputFiles[] = {"timeseries", "packets", "events"};
inline constexpr core::ParamInfo output_files{
    .key = "files", .unit = "", .range = {},
    .help = "which of timeseries.csv, packets.csv, events.csv to write ([] = none); summary.json and scenario.yaml "
            "are always written",
    .choices = kOutputFiles};
}  // namespace scenario_param

// The outputs.files words `o` selects, in kOutputFiles order.
inline std::vector<std::string_view> output_files_of(const OutputSpec& o) {
  std::vector<std::string_view> out;
  for (const auto& [word, on] : {std::pair{scenario_param::kOutputFiles[0], o.timeseries},
                                 std::pair{scenario_param::kOutputFiles[1], o.packets},
                                 std::pair{scenario_param::kOutputFiles[2], o.events}}) {
    if (on) out.push_back(word);
  }
  return out;
}

// The scalar keys of `outputs` (files is a list: output_files above).
template <class Archive>
void describe(Archive& a, OutputSpec& o) {
  a(trains::fleet_param::record_period, o.record_period_s);
  a(scenario_param::output_pcap, o.pcap);
  a(scenario_param::output_mat, o.mat);
}

}  // namespace railcosim::scenarios
