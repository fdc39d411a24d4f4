#pragma once
// The parameters of the section 3.1 attack detector (net/identification_detector.h), declared
// once (core/parameter.h). Scenario files set them in the `detector` section.
#include <array>
#include <string_view>

#include "core/parameter.h"
#include "net/identification_detector.h"

namespace railcosim::net {
namespace identification_param {

inline constexpr std::string_view kRelayWords[] = {"when_not_triggering", "always", "on_change", "piggyback"};
inline constexpr std::array<core::Word<RelayPolicy>, 4> kRelayPolicies{{{"when_not_triggering", RelayPolicy::when_not_triggering},
                                                                         {"always", RelayPolicy::always},
                                                                         {"on_change", RelayPolicy::on_change},
                                                                         {"piggyback", RelayPolicy::piggyback}}};

inline constexpr core::ParamInfo alpha{
    .key = "alpha", .unit = "", .range = core::ParamRange::above(1.0),
    .help = "α of the identification signal I0(t) = ln(α (t + 1)) + ε"};
inline constexpr core::ParamInfo epsilon{
    .key = "epsilon", .unit = "", .range = core::ParamRange::positive(), .help = "ε of I0(t)"};
inline constexpr core::ParamInfo period{
    .key = "period", .unit = "s", .range = core::ParamRange::positive(),
    .help = "τ_I: the leader's emission and the followers' relay period; > amets.attack_period"};
inline constexpr core::ParamInfo guard{
    .key = "guard", .unit = "s", .range = core::ParamRange::non_negative(),
    .help = "tolerance added to τ_I for delivery jitter; >= simulation.sampling_period",
    .default_note = "simulation.sampling_period"};
inline constexpr core::ParamInfo relay{
    .key = "relay", .unit = "", .range = {},
    .help = "when a follower relays its largest value (docs/model.md §4)", .choices = kRelayWords};

}  // namespace identification_param

template <class Archive>
void describe(Archive& a, IdentificationParams& p) {
  a(identification_param::alpha, p.alpha);
  a(identification_param::epsilon, p.epsilon);
  a(identification_param::period, p.tau_i);
  a(identification_param::guard, p.guard);
  a(identification_param::relay, p.policy, identification_param::kRelayPolicies);
}

}  // namespace railcosim::net
