#pragma once
// The scenario in words, for the run record (and so the report): the network it runs on and what
// each timeline action does, with units. Numbers are the shortest decimals that read back as the
// scenario's values (0.9, not 0.90000000000000002), times the exact decimals of the integer time.
#include <string>

#include "scenarios/scenario.h"

namespace railcosim::outputs {

// One line: the model and its main parameters as the run uses them (the gsmr preset with the
// scenario's keys applied: scenarios::make_network_config), e.g.
//   "ideal: every copy delivered at once, no loss (attacks still deny elements)"
//   "gsmr (preset realistic): 1 cell (single), 1 RBC, 1 core link; radio 4.8 kbit/s + 6 B framing,
//    queue 16 messages; latencies radio 0.25 s, core 0.01 s, RBC 0.5 s + 0.001 s service, ...".
std::string network_summary(const scenarios::Scenario& scenario);

// The action's name as written in the scenario: leader_brake, attack_start, ..., set.
const char* to_string(scenarios::TimelineAction::Kind kind);
// What it does: "to 30 m/s at 0.9 m/s^2", "radio:3", "train 3, 30000 N for 4 s",
// "amets.rho_max = 0.9".
std::string timeline_detail(const scenarios::TimelineAction& action);

}  // namespace railcosim::outputs
