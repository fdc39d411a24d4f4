#pragma once
// The file that makes a folder railcosim's own: `railcosim run` (and `live`) put it into every run
// folder they write, and only a folder holding it is replaced by `run --force` or written into by
// `report DIR`. A folder without it is the user's, whatever else it holds. Within a marked folder
// only railcosim's own entries are: --force replaces the folder as a whole, so a file or folder
// the user added to it makes it the user's to empty first.
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace railcosim::outputs {

inline constexpr const char* kRunFolderMarker = ".railcosim-run";
// The marker of a folder `--figures` writes (outputs/report_figures.h), and its first line.
inline constexpr const char* kFiguresFolderMarker = ".railcosim-figures";
inline constexpr const char* kFiguresFolderMarkerText = "railcosim figures folder";

// `dir` holds the marker: a regular file (not a link) whose first line starts "railcosim run folder".
bool has_run_folder_marker(const std::filesystem::path& dir);

// `dir` is a folder `--figures` wrote: its marker (a regular file, not a link, whose first line
// starts with kFiguresFolderMarkerText) and nothing else but regular .svg, .pdf and .png files.
bool is_figures_folder(const std::filesystem::path& dir);

// The entries of the run folder `dir` that railcosim does not write, sorted, a folder's name
// with a trailing '/'. Railcosim's own are regular files (not links) named
//   .railcosim-run, timeseries.csv, packets.csv, events.csv, packets.pcap, results.mat,
//   scenario.yaml, summary.json, report.html, report.md (outputs/), endpoints.json, live.json,
//   live.keys, external-N.key (live/live_run.cpp),
// any of these with .tmp appended (the temporary name each is written under: a killed
// `report DIR`, or a killed run's .DIR.partial, leaves one), and folders for which
// is_figures_folder holds (`--figures DIR/fig`). Anything else is the user's, an empty folder
// or a nested run folder included. `ec` is set if `dir` cannot be listed.
std::vector<std::string> foreign_entries(const std::filesystem::path& dir, std::error_code& ec);

// "a/, b.txt, c and 2 more": the first few of `names`, for a message.
std::string few_of(const std::vector<std::string>& names);

}  // namespace railcosim::outputs
