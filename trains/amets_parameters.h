#pragma once
// The parameters of AMETS (trains/amets.h), declared once (core/parameter.h). Scenario files set
// them in the `amets` section; the defaults are those of trains::AmetsParams (paper section 4).
#include <array>
#include <string_view>

#include "core/parameter.h"
#include "trains/amets.h"

namespace railcosim::trains {
namespace amets_param {

inline constexpr std::string_view kThresholdWords[] = {"adaptive", "fixed"};
inline constexpr std::array<core::Word<ThresholdLaw>, 2> kThresholdLaws{
    {{"adaptive", ThresholdLaw::adaptive}, {"fixed", ThresholdLaw::fixed}}};

inline constexpr core::ParamInfo weights{
    .key = "weights", .unit = "", .range = core::ParamRange::positive(),
    .help = "ω_1..ω_m of eq. (12): positive, sum 1, at most 16 (the memory length m)"};
inline constexpr core::ParamInfo rho_min{
    .key = "rho_min", .unit = "", .range = core::ParamRange::open_closed(0.0, 1.0),
    .help = "ϱ_i of eq. (13), the threshold for large errors; <= rho_max"};
inline constexpr core::ParamInfo rho_max{
    .key = "rho_max", .unit = "", .range = core::ParamRange::open_closed(0.0, 1.0),
    .help = "ϱ_M of eq. (13), the threshold for small errors"};
inline constexpr core::ParamInfo gamma{
    .key = "gamma", .unit = "", .range = core::ParamRange::positive(),
    .help = "γ of eq. (13): how fast the threshold moves from ϱ_M to ϱ_i as ‖θ‖ grows"};
inline constexpr core::ParamInfo threshold{
    .key = "threshold", .unit = "", .range = {},
    .help = "adaptive: eq. (13); fixed: (rho_min + rho_max)/2 as in Table 2", .choices = kThresholdWords};

}  // namespace amets_param

template <class Archive>
void describe(Archive& a, AmetsParams& p) {
  a(amets_param::weights, p.weights);
  a(amets_param::rho_min, p.rho_min);
  a(amets_param::rho_max, p.rho_max);
  a(amets_param::gamma, p.gamma);
  a(amets_param::threshold, p.law, amets_param::kThresholdLaws);
}

}  // namespace railcosim::trains
