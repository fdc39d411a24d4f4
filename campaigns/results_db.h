#pragma once
// DIR/campaign.sqlite: the campaign's results, in SQLite (WAL journal, one transaction per run,
// so a kill at any moment loses at most the run being written and never leaves half of one).
// Schema in docs/campaigns.md:
//   meta(key PRIMARY KEY, value)           campaign sha256, file, name, description, columns and
//                                          point_columns (JSON),
//                                          planned_runs, schema_version, railcosim_version,
//                                          value_text (typed; scalar or absent in older folders)
//   runs(run_id PRIMARY KEY, point, sample, seed, "<key path>"..., status, error, outcome,
//        severe_reason, golden_id, position_deviation_m, velocity_deviation_mps, wall_time_s)
//   trains(run_id, train, <every TrainNumbers field>, PRIMARY KEY(run_id, train))
//   attacks(run_id, idx, target, start_s, end_s, classification, cause, cut_off, packets_dropped)
//   packets(run_id, sender, kind, cause, link, count)
//   goldens(golden_id PRIMARY KEY, seed, status, error, min_spacing_m, peak_abs_position_error_m,
//           wall_time_s)
// The swept values are columns named by their key path, holding the value a run read
// (campaign_results.h SweptValue): a number as an INTEGER or REAL (34, 34.0, 3.5e1, 1e2: so
// `WHERE "attacks[0].end" > 32` works), a text as TEXT ("34" quoted, radio:1, a flow entry).
// Stored exactly as recorded, with these rules (read_all returns the same rows):
//   - a swept value's SQLite type is its kind; the storage class read back gives the kind, and
//     the number's canonical text (std::to_string, shortest_decimal) its text;
//   - NaN and ±inf are NULL and read back as NaN (summary.json writes them as null); in REAL
//     columns SQLite keeps no sign of zero (-0.0 reads back as 0.0);
//   - seeds and counts above INT64_MAX are their decimal text (columns without declared type);
//     run_id is the table's rowid, so at most INT64_MAX;
//   - detection_delays_s and cut_off are JSON arrays (text).
// A swept key path may not be named like a runs column (std::invalid_argument at creation).
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaigns/campaign_results.h"
#include "outputs/csv_reader.h"

namespace railcosim::campaigns {

// The folder holds results of another campaign (or of a changed campaign file).
class CampaignMismatchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file is not a campaign database, or is damaged: not SQLite (random bytes, a symbolic link
// to some other file), truncated or corrupt (SQLITE_NOTADB, SQLITE_CORRUPT), no table at all
// (create_or_open takes only a file of 0 bytes for a new database), no meta table or meta
// without a key, a schema version this build cannot read. The text is `PATH: error: why`.
// A DamagedInputError, so `report` and `merge` exit 2 with it; `campaign` refuses such a folder
// as not a campaign folder (CampaignFolder::open_database, exit 3).
class NotACampaignDatabaseError : public outputs::DamagedInputError {
 public:
  using outputs::DamagedInputError::DamagedInputError;
};

// How a folder stores swept values (meta value_text). Older railcosim versions wrote the first
// two; this one writes typed and resumes an older folder only where the forms agree.
enum class ValueForm {
  flow_yaml,    // no value_text: every value as flow YAML, quotes included ("radio:1" with them)
  scalar_text,  // value_text = scalar: a scalar's text without quotes; a number only when the text
                // is the number's shortest form (stored_before_typed), so 34.0 was TEXT, "34" INTEGER
  typed,        // value_text = typed: SweptValue, the number or text the run read
};

struct CampaignIdentity {
  std::string campaign_file, sha256, name, description;
  std::vector<std::string> columns;
  std::optional<std::vector<std::string>> point_columns;  // grid and zip key paths (meta point_columns)
  std::uint64_t planned_runs = 0;
  ValueForm value_form = ValueForm::typed;
  // Set by the campaign runner (not stored): some swept value of the campaign is a text whose
  // old form had quotes, so that resuming a flow_yaml folder would mix the two forms
  // (create_or_open refuses that).
  bool quoted_values_in_plan = false;
  // Set by the campaign runner (not stored): a value of the plan that the older forms stored
  // otherwise than typed ("attacks[0].end = 34.0: before the text 34.0, now the number 34"),
  // empty when none; create_or_open refuses to resume an older folder when it is not empty.
  std::string typed_difference = {};
};

class ResultsDb {
 public:
  // Creates the database with `identity`, or opens an existing one and checks that its sha256
  // and columns are identity's: otherwise CampaignMismatchError naming both files and what to do
  // ("use another --out, or delete DIR to start again"). A folder of an older railcosim (value
  // form flow_yaml or scalar_text) is refused the same way if identity.quoted_values_in_plan and
  // it is flow_yaml (its values have quotes the new ones would not), or if
  // identity.typed_difference is set (a value the older form stored as another SQLite type or
  // text), else marked value_text = typed (the forms are the same for its values) and resumed.
  // Throws NotACampaignDatabaseError if the file is not a campaign database or is damaged (left
  // as it was), std::runtime_error with SQLite's message (and the path) if it cannot be opened.
  static ResultsDb create_or_open(const std::string& path, const CampaignIdentity& identity);
  // An existing database, read-only (report, merge). Throws NotACampaignDatabaseError, or
  // std::runtime_error (cannot open). Creates nothing beside it: a file with no -wal or
  // -journal beside it (its writer exited) is the whole database and is opened immutable (no
  // locks, no -shm or -wal, which SQLite's read-only access to a WAL file leaves behind), so no
  // writer may start while it is open: the caller holds DIR/.lock. One with a -wal (a writer
  // still open, or killed) is read through it and its -shm.
  static ResultsDb open_read_only(const std::string& path);

  ResultsDb(ResultsDb&&) noexcept;
  ResultsDb& operator=(ResultsDb&&) noexcept;
  ~ResultsDb();

  const CampaignIdentity& identity() const;
  std::set<std::uint64_t> recorded_run_ids() const;
  std::set<std::uint64_t> failed_run_ids() const;  // recorded with status failed
  std::set<std::string> recorded_golden_ids() const;

  // One transaction: the run's rows, and its golden row unless one with that id exists. A run_id
  // already recorded is refused (std::logic_error): a run is never recorded twice. So are rows
  // that cannot be this run's (values not one per column, a child row of another run_id) and a
  // read-only database. On any error nothing of the run is written. Safe to call from several
  // threads (one connection, serialised).
  // Durability: WAL with synchronous=NORMAL. A killed process loses no committed run; a power
  // cut may lose the last commits, never leaving part of a run.
  void record(const RunResult& result);

  // Everything, ordered (campaign_results.h CampaignData). NotACampaignDatabaseError if SQLite
  // finds the file damaged on the way (a truncated file whose meta page survived).
  CampaignData read_all() const;

 private:
  struct Impl;
  explicit ResultsDb(std::unique_ptr<Impl> impl);
  CampaignData read_all_rows() const;  // read_all without the verdict on the file
  std::unique_ptr<Impl> impl_;
};

// How railcosim before value_text = typed stored the text of a swept value (its form's text,
// e.g. run_plan.h text_before_typed_values): an INTEGER or REAL only if that number prints back
// as the same text ("32", "0.2"), else TEXT ("34.0", "1e3", "-0").
SweptValue stored_before_typed(const std::string& text);

// DIR/runs.csv: runs ⨝ trains, one line per (run, train) (a failed run: one line, train empty),
// ordered by run_id then train, RFC 4180; written under a temporary name and renamed. A write that
// fails (disk full, file size limit, I/O error, read-only) throws outputs::WriteError naming the
// file and the reason, leaves no temporary and an earlier runs.csv as it was.
// Header: the runs columns, then train and the trains columns. Numbers in shortest round-trip
// form, NaN empty, outcome empty when unset; LF line ends (as the run folder's CSV files).
void write_runs_csv(const CampaignData& data, const std::string& path);

// `railcosim merge OUT DIR...`: the databases of shard folders into OUT's (created; must not
// exist). All must have the same sha256, columns and value form (CampaignMismatchError
// otherwise). A run or golden present in several inputs is taken once (from the first holding it); if their
// deterministic fields (all but wall_time_s, the run's train/attack/packet rows included) differ,
// throws std::runtime_error naming the run and both files. planned_runs: the largest. Built as
// OUT.tmp and renamed, so OUT is complete or absent; OUT has a rollback journal until the next
// create_or_open turns it back to WAL. The inputs are read as open_read_only reads (nothing
// created beside them; the caller holds their DIR/.lock).
void merge_databases(const std::string& out_path, const std::vector<std::string>& input_paths);

}  // namespace railcosim::campaigns
