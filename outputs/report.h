#pragma once
// report.html (one self-contained page: inline SVG and CSS, no script, no network access) and
// report.md from the files of a finished run in `dir` (summary.json, and timeseries.csv,
// packets.csv, events.csv when present), so `railcosim report DIR` works on any run folder.
// Every time plot shades the attack (grey) and failure (hatched grey) intervals of summary.json.
#include <string>

namespace railcosim::outputs {

// Throws std::runtime_error if summary.json is missing or unreadable.
void write_report(const std::string& dir);

}  // namespace railcosim::outputs
