#pragma once
// `railcosim campaign FILE --out DIR [-j N] [--shard i/n]`: every planned run not yet in
// DIR/campaign.sqlite, on a Boost.Asio thread_pool of N workers (one simulation per worker, the
// gain syntheses and golden runs shared through thread-safe caches), each run recorded in one
// transaction as soon as it ends; then DIR/summary.json, runs.csv and report.html.
//
// RESUME. Rerunning the same command on the same DIR keeps every recorded run and runs only the
// others, so nothing is done twice, also after a kill -9 at any moment (a run being written is
// either wholly in the database or not at all). A DIR recorded by another or a changed campaign
// file (or base scenario) is refused (CampaignMismatchError). A DIR that exists but is not a
// campaign folder is refused (NotACampaignFolderError), so a typo in --out never writes into
// someone's folder. Two processes on one DIR: the second is refused (CampaignBusyError).
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "campaigns/campaign.h"
#include "campaigns/results_db.h"
#include "campaigns/run_plan.h"

namespace railcosim::campaigns {

class NotACampaignFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
class CampaignBusyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Progress {
  std::uint64_t total = 0;     // runs of this invocation's plan (or shard)
  std::uint64_t recorded = 0;  // in the database, this invocation's and earlier ones'
  std::uint64_t failed = 0;    // of those, failed (validation, exception)
  std::uint64_t resumed = 0;   // recorded before this invocation started
  double elapsed_s = 0.0;      // since this invocation started
  std::optional<double> eta_s; // from this invocation's pace; unset until a run ends
};

struct Shard {
  std::uint32_t index = 1, count = 1;  // 1-based index
};

struct CampaignOptions {
  std::string out_dir;
  unsigned jobs = 1;
  std::optional<Shard> shard;
  // Called after every recorded run (from the thread that recorded it, one call at a time).
  std::function<void(const Progress&)> progress;
  // Write summary.json, runs.csv and report.html at the end (tests of the database turn it off).
  bool write_outputs = true;
};

struct CampaignOutcome {
  Progress progress;             // at the end
  std::uint64_t ran = 0;         // runs done by this invocation
  std::uint64_t golden_runs = 0; // golden runs simulated by this invocation
  std::uint64_t syntheses = 0;   // distinct gain problems solved by this invocation
  std::string database;          // DIR/campaign.sqlite
};

struct CampaignContext;
// What the database records of the campaign: file, sha256, names, columns, planned runs.
CampaignIdentity identity_of(const CampaignContext& context);

// After a run is recorded (`ran` of them by this invocation, `elapsed_s` since it started):
// the counts, the elapsed time and the ETA at this invocation's pace. Threads and MPI alike.
void count_recorded(Progress& progress, bool failed, std::uint64_t ran, double elapsed_s);

// Of `runs`, how many the database holds as failed (a resumed shard counts only its own).
std::uint64_t count_failed(const ResultsDb& db, const std::vector<PlannedRun>& runs);

// At most this many shards (a campaign has at most 10^6 runs).
inline constexpr std::uint64_t kMaxShards = 1000000;

// Parses a shard "i/n": exactly two whole numbers of ASCII decimal digits around one '/', nothing
// else (no sign, space, second '/'), 1 <= i <= n <= kMaxShards; leading zeros are decimal ("08/10"
// is 8 of 10). Throws std::invalid_argument naming the text and what is expected.
Shard parse_shard(const std::string& text);

// After a run that could not write a kept file (outputs::WriteError: disk full, file size limit,
// I/O error, read-only — the environment's problem, not the run's): rethrows that WriteError with
// how many runs are recorded; other failures as they are. The run that hit it, and any run still
// going, are not recorded, so that a resume redoes them. Threads and MPI alike.
[[noreturn]] void rethrow_fatal(const std::exception_ptr& fatal, const Progress& progress);

// Loads the campaign (scenarios::ValidationError on a bad file), prepares DIR and runs. A kept
// file that cannot be written stops the campaign (no new run starts) with outputs::WriteError.
CampaignOutcome run_campaign(const std::string& campaign_file, const CampaignOptions& options);
CampaignOutcome run_campaign(const Campaign& campaign, const CampaignOptions& options);

}  // namespace railcosim::campaigns
