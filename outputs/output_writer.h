#pragma once
// The files of a finished run (every column and key in docs/outputs.md):
//   summary.json    run identity and per-follower numbers, attack intervals
//   timeseries.csv  one row per recorded instant and train (leader = train 0)
//   packets.csv     one row per packet copy (message, listener) with its outcome
//   events.csv      triggers, β changes, attack and failure starts/ends, timeline actions
// Writers only: they read a Simulation after run() and never touch the simulation state.
#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

#include "scenarios/simulation.h"

namespace railcosim::outputs {

// The version string written as railcosim_version.
const char* railcosim_version();

nlohmann::ordered_json make_summary(const scenarios::Simulation& simulation);
void write_timeseries_csv(const scenarios::Simulation& simulation, std::ostream& out);
void write_packets_csv(const scenarios::Simulation& simulation, std::ostream& out);
void write_events_csv(const scenarios::Simulation& simulation, std::ostream& out);

// Writes every file the scenario's outputs ask for into the existing folder `dir` (summary.json
// always). Each file is written under a temporary name and renamed when complete.
void write_outputs(const scenarios::Simulation& simulation, const std::string& dir);

// Writes `text` to `path` atomically (path.tmp, then rename). Throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace railcosim::outputs
