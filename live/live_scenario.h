#pragma once
// The scenario of a live run (docs/live.md). What the live options change in the scenario is
// applied like `--set` assignments, after the file's own overrides and before validation, so that
// it is checked like the file (the same refusals, file:line:col messages) and the run folder's
// scenario.yaml is the scenario that ran:
//   --duration D   simulation.duration=D
//   --external N   controller.hold=sampled (an external process answers at sampling instants)
// A message about one of these assignments names the option: "--duration 1e+12: error: ...".
// A scenario a live run cannot run is refused the same way, at its key: `platoons` or
// `network.line` (one platoon on a fixed RBC map, live_run.h).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace railcosim::live {

struct LiveScenario {
  scenarios::Scenario scenario;
  std::vector<std::string> notes;  // what the options changed and why, for live.json `notes`
};

// Throws ValidationError, as scenarios::load_scenario (and for platoons or network.line).
LiveScenario load_live_scenario(const std::string& path, const std::vector<std::string>& overrides,
                                std::optional<double> duration_s, std::optional<std::uint32_t> external);

}  // namespace railcosim::live
