#pragma once
// The files of a finished run (every column and key in docs/outputs.md):
//   summary.json    the run record (outputs/run_record.h): identity, outcome, per-train numbers,
//                   attack intervals, gains, warnings, provenance
//   timeseries.csv  one row per recorded instant and train (leader = train 0)
//   packets.csv     one row per packet copy (message, listener) with its outcome
//   events.csv      triggers, β changes, attack and failure starts/ends, timeline actions
// A normal run streams the CSV files while it goes (outputs/run_streams.h). These functions write
// them from a Simulation that kept its tables in memory (run() without after_slice), through the
// same formatting code (outputs/csv_streams.h): tests and golden traces use them.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "outputs/run_record.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {

// to_json(make_run_record(simulation)).
nlohmann::ordered_json make_summary(const scenarios::Simulation& simulation);
void write_timeseries_csv(const scenarios::Simulation& simulation, std::ostream& out);
void write_packets_csv(const scenarios::Simulation& simulation, std::ostream& out);
void write_events_csv(const scenarios::Simulation& simulation, std::ostream& out);

// Writes `text` to `path` atomically (path.tmp, then rename; path.tmp is removed if anything
// fails). Throws WriteError naming the file and the reason. With `mode`, the file gets exactly
// that mode, set on path.tmp before the rename: a failure to set it leaves `path` as it was.
void write_file_atomically(const std::string& path, const std::string& text,
                           std::optional<std::filesystem::perms> mode = std::nullopt);

}  // namespace railcosim::outputs
