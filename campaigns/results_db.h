#pragma once
// DIR/campaign.sqlite: the campaign's results, in SQLite (WAL journal, one transaction per run,
// so a kill at any moment loses at most the run being written and never leaves half of one).
// Schema in docs/campaigns.md:
//   meta(key PRIMARY KEY, value)           campaign sha256, file, name, description, columns (JSON),
//                                          planned_runs, schema_version, railcosim_version
//   runs(run_id PRIMARY KEY, point, sample, seed, "<key path>"..., status, error, outcome,
//        severe_reason, golden_id, position_deviation_m, velocity_deviation_mps, wall_time_s)
//   trains(run_id, train, <every TrainNumbers field>, PRIMARY KEY(run_id, train))
//   attacks(run_id, idx, target, start_s, end_s, classification, cause, cut_off, packets_dropped)
//   packets(run_id, sender, kind, cause, link, count)
//   goldens(golden_id PRIMARY KEY, seed, status, error, min_spacing_m, peak_abs_position_error_m,
//           wall_time_s)
// The swept values are columns named by their key path, holding the value's YAML text (numbers
// are stored as SQLite numbers when the text is one, so `WHERE "attacks[0].end" > 32` works).
#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaigns/campaign_results.h"

namespace railcosim::campaigns {

// The folder holds results of another campaign (or of a changed campaign file).
class CampaignMismatchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CampaignIdentity {
  std::string campaign_file, sha256, name, description;
  std::vector<std::string> columns;
  std::uint64_t planned_runs = 0;
};

class ResultsDb {
 public:
  // Creates the database with `identity`, or opens an existing one and checks that its sha256
  // and columns are identity's: otherwise CampaignMismatchError naming both files and what to do
  // ("use another --out, or delete DIR to start again"). Throws std::runtime_error with
  // SQLite's message (and the path) if the file cannot be opened or is not a campaign database.
  static ResultsDb create_or_open(const std::string& path, const CampaignIdentity& identity);
  // An existing database, read-only (report, merge). Throws std::runtime_error.
  static ResultsDb open_read_only(const std::string& path);

  ResultsDb(ResultsDb&&) noexcept;
  ResultsDb& operator=(ResultsDb&&) noexcept;
  ~ResultsDb();

  const CampaignIdentity& identity() const;
  std::set<std::uint64_t> recorded_run_ids() const;
  std::set<std::string> recorded_golden_ids() const;

  // One transaction: the run's rows, and its golden row unless one with that id exists. A run_id
  // already recorded is refused (std::logic_error): a run is never recorded twice.
  void record(const RunResult& result);

  // Everything, ordered (campaign_results.h CampaignData).
  CampaignData read_all() const;

 private:
  struct Impl;
  explicit ResultsDb(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// DIR/runs.csv: runs ⨝ trains, one line per (run, train) (a failed run: one line, train empty),
// ordered by run_id then train, RFC 4180; written under a temporary name and renamed.
void write_runs_csv(const CampaignData& data, const std::string& path);

// `railcosim merge OUT DIR...`: the databases of shard folders into OUT's (created; must not
// exist). All must have the same sha256 and columns (CampaignMismatchError otherwise). A run or
// golden present in several inputs is taken once; if their deterministic fields differ, throws
// std::runtime_error naming the run.
void merge_databases(const std::string& out_path, const std::vector<std::string>& input_paths);

}  // namespace railcosim::campaigns
