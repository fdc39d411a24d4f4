#pragma once
// `railcosim merge`: the kept run folders (keep:, DIR/runs/NNNNNN) of the input folders into
// OUT/runs. A run kept in several inputs is one run, so its folders must be the same: the same
// entries, and every file the same bytes but for the value of summary.json's "wall_time_s" (the
// one thing two executions of a run may differ in, as the wall_time_s its database row is merged
// without) and results.mat, compared by presence only (it holds that wall time compressed, and
// nothing summary.json and the CSVs do not). The first input's copy is taken, as merge_databases
// takes the first's rows.
#include <string>
#include <vector>

namespace railcosim::campaigns {

// Copies every DIR/runs/NNNNNN folder of `inputs` into OUT_DIR/runs/ (a .NNNNNN.partial of an
// interrupted run is not a run's folder and is left out). Throws CampaignMismatchError
// (results_db.h) naming the run, both folders and the first difference when a run's folders
// differ, std::filesystem::filesystem_error when a folder cannot be read or copied.
void merge_kept_runs(const std::string& out_dir, const std::vector<std::string>& inputs);

}  // namespace railcosim::campaigns
