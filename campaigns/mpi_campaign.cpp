#include "campaigns/mpi_campaign.h"

#include <mpi.h>

#include <chrono>
#include <set>

#include "campaigns/campaign_folder.h"
#include "campaigns/campaign_loader.h"
#include "campaigns/campaign_report.h"
#include "campaigns/results_db.h"
#include "campaigns/run_executor.h"
#include "campaigns/run_result_codec.h"
#include "scenarios/validation_error.h"

namespace railcosim::campaigns {
namespace {

enum Tag : int { kReady = 1, kResult = 2, kWork = 3, kStop = 4, kCounts = 5 };

void broadcast_text(std::string& text) {
  unsigned long long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  text.resize(n);
  if (n > 0) MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
}

// The CLI's exit statuses (tools/railcosim/main.cpp), so that every rank of a job that could not
// start exits with the status rank 0 exits with.
int exit_status_of(const std::exception& e) {
  if (dynamic_cast<const scenarios::ValidationError*>(&e) || dynamic_cast<const CampaignMismatchError*>(&e)) return 2;
  if (dynamic_cast<const NotACampaignFolderError*>(&e) || dynamic_cast<const CampaignBusyError*>(&e)) return 3;
  return 1;
}

void worker() {
  std::string verdict;
  broadcast_text(verdict);  // rank 0's verdict on the folder and the file: empty, or "<status> <message>"
  if (!verdict.empty()) throw MpiWorkerAbort(std::stoi(verdict), verdict.substr(verdict.find(' ') + 1));
  std::string file, out_dir, sha256;
  broadcast_text(file);
  broadcast_text(out_dir);
  broadcast_text(sha256);
  const CampaignContext context = make_campaign_context(load_campaign(file), out_dir);
  if (context.campaign.sha256 != sha256) {
    throw std::runtime_error(file + " changed while the job started (rank 0 read sha256 " + sha256 + ", this rank " +
                             context.campaign.sha256 + ")");
  }
  GoldenCache goldens(8 + context.campaign.seeds.size());  // as campaign_runner.cpp
  scenarios::GainCache gains;
  MPI_Send(nullptr, 0, MPI_BYTE, 0, kReady, MPI_COMM_WORLD);
  for (;;) {
    unsigned long long index = 0;
    MPI_Status st;
    MPI_Recv(&index, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    if (st.MPI_TAG == kStop) break;
    const PlannedRun& run = context.plan.runs.at(index);
    RunResult result;
    try {
      result = execute_run(context, run, goldens, gains);
    } catch (const std::exception& e) {  // as on a thread: the run fails, the campaign goes on
      result = failed_run(run, e.what());
    }
    const std::string bytes = encode(result);
    MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD);
  }
  unsigned long long counts[2] = {goldens.computed(), gains.solved()};
  MPI_Send(counts, 2, MPI_UNSIGNED_LONG_LONG, 0, kCounts, MPI_COMM_WORLD);
}

}  // namespace

int mpi_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

CampaignOutcome run_campaign_mpi(const std::string& campaign_file, const CampaignOptions& options) {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size == 1) return run_campaign(campaign_file, options);
  if (mpi_rank() != 0) {
    worker();
    return {};
  }

  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  std::optional<CampaignFolder> folder;
  std::optional<ResultsDb> db;
  std::optional<CampaignContext> context;
  std::vector<std::size_t> todo;  // indices into context->plan.runs
  CampaignOutcome outcome;
  Progress& progress = outcome.progress;
  try {
    Campaign campaign = load_campaign(campaign_file);
    folder.emplace(options.out_dir);
    context.emplace(make_campaign_context(std::move(campaign), options.out_dir));
    db.emplace(ResultsDb::create_or_open(folder->database(), identity_of(*context)));
    const std::set<std::uint64_t> recorded = db->recorded_run_ids();
    std::vector<PlannedRun> mine;  // this invocation's runs (the shard's, or all)
    for (std::size_t i = 0; i < context->plan.runs.size(); ++i) {
      const PlannedRun& r = context->plan.runs[i];
      if (options.shard && (r.run_id - 1) % options.shard->count != options.shard->index - 1) continue;
      mine.push_back(r);
      if (recorded.count(r.run_id)) ++progress.recorded;
      else todo.push_back(i);
    }
    progress.total = mine.size();
    progress.resumed = progress.recorded;
    progress.failed = count_failed(*db, mine);
  } catch (const std::exception& e) {
    std::string verdict = std::to_string(exit_status_of(e)) + " " + e.what();
    broadcast_text(verdict);
    throw;
  }
  std::string ok;
  broadcast_text(ok);
  std::string file = campaign_file, out = options.out_dir, sha256 = context->campaign.sha256;
  broadcast_text(file);
  broadcast_text(out);
  broadcast_text(sha256);
  outcome.database = folder->database();

  std::size_t next = 0;
  int active = size - 1;
  std::exception_ptr fatal;
  while (active > 0) {
    MPI_Status st;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    std::string bytes(static_cast<std::size_t>(count), '\0');
    MPI_Recv(bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kResult && !fatal) {
      try {
        const RunResult result = decode_run_result(bytes);
        db->record(result);
        count_recorded(progress, result.run.status == RunStatus::failed, ++outcome.ran,
                       std::chrono::duration<double>(clock::now() - started).count());
        if (options.progress) options.progress(progress);
      } catch (...) {
        fatal = std::current_exception();  // stop handing out work; the workers still get their stop
      }
    }
    if (next < todo.size() && !fatal) {
      unsigned long long index = todo[next++];
      MPI_Send(&index, 1, MPI_UNSIGNED_LONG_LONG, st.MPI_SOURCE, kWork, MPI_COMM_WORLD);
    } else {
      unsigned long long none = 0, counts[2] = {0, 0};
      MPI_Send(&none, 1, MPI_UNSIGNED_LONG_LONG, st.MPI_SOURCE, kStop, MPI_COMM_WORLD);
      MPI_Recv(counts, 2, MPI_UNSIGNED_LONG_LONG, st.MPI_SOURCE, kCounts, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      outcome.golden_runs += counts[0];
      outcome.syntheses += counts[1];
      --active;
    }
  }
  if (fatal) std::rethrow_exception(fatal);
  progress.elapsed_s = std::chrono::duration<double>(clock::now() - started).count();
  db.reset();
  if (options.write_outputs) write_campaign_outputs(options.out_dir);
  return outcome;
}

}  // namespace railcosim::campaigns
