#pragma once
// `railcosim gains SCENARIO --json`: Theorem 2 (LMIs (51)-(52) as printed), the synthesis when the
// scenario asks for it, the gains the run uses, and every check of Theorem 1 (synthesis::verify)
// as one JSON document, for scripts (the text form is for people). Keys: docs/model.md §3.4.
#include <nlohmann/json.hpp>

#include "scenarios/scenario.h"

namespace railcosim::outputs {

// Solves what `railcosim gains` solves. `feasible` (out): false when the scenario asks for a
// synthesis that finds no gains (the command then exits 1, as the text form does).
nlohmann::ordered_json gains_json(const scenarios::Scenario& scenario, bool& feasible);

}  // namespace railcosim::outputs
