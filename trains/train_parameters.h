#pragma once
// The rolling-stock parameters of one train (trains/train_model.h), declared once
// (core/parameter.h). Scenario files set them under `vehicle` (trains.vehicle for every train,
// or per train); defaults: CRH380BL (docs/sources.md sections 1-2). Files use tonnes and kW.
#include "core/parameter.h"
#include "trains/train_model.h"

namespace railcosim::trains {
namespace train_param {

inline constexpr core::ParamInfo mass{
    .key = "mass", .unit = "t", .range = core::ParamRange::positive(),
    .help = "train mass at rated load", .scale = 1000.0};
inline constexpr core::ParamInfo c0{
    .key = "c0", .unit = "N", .range = core::ParamRange::non_negative(), .help = "Davis resistance, constant term"};
inline constexpr core::ParamInfo c1{
    .key = "c1", .unit = "N/(m/s)", .range = core::ParamRange::non_negative(), .help = "Davis resistance, linear term"};
inline constexpr core::ParamInfo c2{
    .key = "c2", .unit = "N/(m/s)^2", .range = core::ParamRange::non_negative(),
    .help = "Davis resistance, quadratic (aerodynamic) term"};
inline constexpr core::ParamInfo max_traction_force{
    .key = "max_traction_force", .unit = "N", .range = core::ParamRange::positive(),
    .help = "largest traction force (realistic mode)"};
inline constexpr core::ParamInfo max_traction_power{
    .key = "max_traction_power", .unit = "kW", .range = core::ParamRange::positive(),
    .help = "traction power: force <= P / v (realistic mode)", .scale = 1000.0};
inline constexpr core::ParamInfo max_braking_decel{
    .key = "max_braking_decel", .unit = "m/s^2", .range = core::ParamRange::open_closed(0.0, 5.0),
    .help = "service brake: braking force <= m * this (realistic mode)"};
inline constexpr core::ParamInfo max_braking_power{
    .key = "max_braking_power", .unit = "kW", .range = core::ParamRange::non_negative(),
    .help = "braking power limit; 0 = unlimited", .scale = 1000.0};

}  // namespace train_param

template <class Archive>
void describe(Archive& a, DavisCoefficients& p) {
  a(train_param::c0, p.c0);
  a(train_param::c1, p.c1);
  a(train_param::c2, p.c2);
}

template <class Archive>
void describe(Archive& a, TrainParams& p) {
  a(train_param::mass, p.mass);
  a.group("davis", [&](auto& sub) { describe(sub, p.davis); });
  a(train_param::max_traction_force, p.limits.max_traction_force);
  a(train_param::max_traction_power, p.limits.max_traction_power);
  a(train_param::max_braking_decel, p.limits.max_braking_decel);
  a(train_param::max_braking_power, p.limits.max_braking_power);
}

}  // namespace railcosim::trains
