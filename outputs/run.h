#pragma once
// One complete run: simulate while streaming the outputs into a temporary sibling folder, write
// summary.json and the report from the run record, then rename the folder to
// RunOptions::out_dir. A run that fails (exception from the models or the writers) removes the
// temporary folder: no half-written output is ever left behind.
#include <functional>
#include <stdexcept>
#include <string>

#include "core/row_sink.h"
#include "outputs/buffered_file.h"
#include "outputs/run_record.h"
#include "scenarios/gain_cache.h"
#include "scenarios/run_options.h"
#include "scenarios/scenario.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {

// out_dir exists and RunOptions::force is not set, or it is not a folder --force may replace (not
// a run folder, or one holding entries railcosim does not write: outputs/run_folder_marker.h).
// Thrown before anything runs, and again at the commit if out_dir changed so meanwhile (a file
// put into it during the run): then the old folder stays as it is and the new one is removed.
class OutputExistsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Another process holds the lock of out_dir (a run into the same folder is under way).
class RunBusyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The former result type: the record has out_dir, report_html and diverged() too.
using RunResult = RunRecord;

// What a caller above (a campaign) attaches to one run, beyond the options.
struct RunHooks {
  // Sees every row of the fleet's time-series table as it is streamed (train 0 included).
  core::RowSink* series_observer = nullptr;
  // Shared gain syntheses and verifications (scenarios/gain_cache.h); nullptr: for this run alone.
  scenarios::GainCache* gains = nullptr;
  // Live co-simulation (live/): the network wrapper and the fleet hook of the run's assembly.
  scenarios::SimulationHooks simulation;
  // Called under the folder lock once the temporary folder exists, before the simulation is
  // built: (out_dir, tmp_dir). A file written to tmp_dir and named in the record's files by
  // before_commit is committed with the rest.
  std::function<void(const std::string& out_dir, const std::string& tmp_dir)> on_started;
  // Called after the simulation, before the report and summary.json: may write files into
  // tmp_dir, add their names to record.files and fill record.live.
  std::function<void(const std::string& tmp_dir, RunRecord& record)> before_commit;
  // Tests: called at each step k = 1..4 of the final commit (docs/outputs.md "Commit"), before
  // RunOptions::kill_at_commit_step's kill: 1 before out is checked again and renamed, 3 after the
  // new folder is in place and before the old one is checked again and removed.
  std::function<void(int step)> commit_step;
  // Set by a campaign for the runs it keeps (DIR/runs/NNNNNN). A campaign's database refers to
  // its run folders by their place, so any other --out at or under DIR/runs/ (DIR holding
  // campaign.sqlite), existing or not, is refused with OutputExistsError, --force or not.
  bool campaign_run = false;
};

// Folder layout: timeseries.csv, packets.csv, events.csv (as selected), scenario.yaml (the
// resolved scenario, when Scenario::resolved_yaml is set), summary.json, report.html/report.md.
RunRecord run_scenario(const scenarios::Scenario& scenario, const scenarios::RunOptions& options,
                       const RunHooks& hooks = {});

}  // namespace railcosim::outputs
