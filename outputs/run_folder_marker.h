#pragma once
// The file that makes a folder railcosim's own: `railcosim run` (and `live`) put it into every run
// folder they write, and only a folder holding it is replaced by `run --force` or written into by
// `report DIR`. A folder without it is the user's, whatever else it holds.
#include <filesystem>

namespace railcosim::outputs {

inline constexpr const char* kRunFolderMarker = ".railcosim-run";

// `dir` holds the marker: a regular file (not a link) whose first line starts "railcosim run folder".
bool has_run_folder_marker(const std::filesystem::path& dir);

}  // namespace railcosim::outputs
