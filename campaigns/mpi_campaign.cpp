#include "campaigns/mpi_campaign.h"

#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>

#include "campaigns/campaign_folder.h"
#include "campaigns/campaign_loader.h"
#include "campaigns/campaign_report.h"
#include "campaigns/golden_order.h"
#include "campaigns/results_db.h"
#include "campaigns/run_executor.h"
#include "campaigns/run_result_codec.h"
#include "outputs/buffered_file.h"
#include "scenarios/validation_error.h"

namespace railcosim::campaigns {
namespace {

// kWriteError instead of kResult: the run could not write a kept file (outputs::WriteError, the
// message): the campaign stops and that run is not recorded, as on a thread.
enum Tag : int { kReady = 1, kResult = 2, kWork = 3, kStop = 4, kCounts = 5, kWriteError = 6 };

// kWork's run index and kCounts' two counts: u64s, little-endian.
std::string u64s(std::initializer_list<std::uint64_t> values) {
  std::string out;
  for (std::uint64_t v : values) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>(v >> (8 * i)));
  }
  return out;
}

std::uint64_t u64_at(const std::string& bytes, std::size_t i) {
  if (bytes.size() < 8 * (i + 1)) throw std::runtime_error("MPI campaign: a message shorter than its counts");
  std::uint64_t v = 0;
  for (int b = 0; b < 8; ++b) v |= std::uint64_t(static_cast<unsigned char>(bytes[8 * i + b])) << (8 * b);
  return v;
}

// The CLI's exit statuses (tools/railcosim/main.cpp), so that every rank of a job that could not
// start exits with the status rank 0 exits with.
int exit_status_of(const std::exception& e) {
  if (dynamic_cast<const scenarios::ValidationError*>(&e) || dynamic_cast<const CampaignMismatchError*>(&e)) return 2;
  if (dynamic_cast<const NotACampaignFolderError*>(&e) || dynamic_cast<const CampaignBusyError*>(&e)) return 3;
  return 1;
}

void worker(MpiTransport& mpi) {
  std::string verdict;
  mpi.broadcast(verdict);  // rank 0's verdict on the folder and the file: empty, or "<status> <message>"
  if (!verdict.empty()) throw MpiWorkerAbort(std::stoi(verdict), verdict.substr(verdict.find(' ') + 1));
  std::string file, out_dir, sha256;
  mpi.broadcast(file);
  mpi.broadcast(out_dir);
  mpi.broadcast(sha256);
  const CampaignContext context = make_campaign_context(load_campaign(file), out_dir);
  if (context.campaign.sha256 != sha256) {
    throw std::runtime_error(file + " changed while the job started (rank 0 read sha256 " + sha256 + ", this rank " +
                             context.campaign.sha256 + ")");
  }
  // Rank 0 hands this worker the runs of one golden run after another (golden_order.h).
  GoldenCache goldens(8);
  scenarios::GainCache gains;
  mpi.send(0, kReady, {});
  for (;;) {
    const MpiTransport::Message order = mpi.receive(0, MpiTransport::kAny);
    if (order.tag == kStop) break;
    const PlannedRun& run = context.plan.runs.at(u64_at(order.bytes, 0));
    RunResult result;
    try {
      result = execute_run(context, run, goldens, gains);
    } catch (const outputs::WriteError& e) {  // the disk's, not the run's: rank 0 stops the campaign
      mpi.send(0, kWriteError, e.what());
      continue;
    } catch (const std::exception& e) {  // as on a thread: the run fails, the campaign goes on
      result = failed_run(run, e.what());
    }
    mpi.send(0, kResult, encode(result));
  }
  mpi.send(0, kCounts, u64s({goldens.computed(), gains.solved()}));
}

}  // namespace

CampaignOutcome run_campaign_mpi(MpiTransport& mpi, const std::string& campaign_file, const CampaignOptions& options) {
  const int size = mpi.size();
  if (size == 1) return run_campaign(campaign_file, options);
  if (mpi.rank() != 0) {
    worker(mpi);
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
    db.emplace(folder->open_database(identity_of(*context)));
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
    mpi.broadcast(verdict);
    throw;
  }
  std::string ok;
  mpi.broadcast(ok);
  std::string file = campaign_file, out = options.out_dir, sha256 = context->campaign.sha256;
  mpi.broadcast(file);
  mpi.broadcast(out);
  mpi.broadcast(sha256);
  outcome.database = folder->database();

  // The runs of one golden run to one worker (its cache is its own), one golden run after another.
  std::vector<const PlannedRun*> todo_runs;
  for (const std::size_t i : todo) todo_runs.push_back(&context->plan.runs[i]);
  GoldenDispatcher dispatcher(golden_groups(*context, todo_runs));
  int active = size - 1;
  std::exception_ptr fatal;
  while (active > 0) {
    const MpiTransport::Message m = mpi.receive(MpiTransport::kAny, MpiTransport::kAny);
    if (m.tag == kResult && !fatal) {
      try {
        const RunResult result = decode_run_result(m.bytes);
        db->record(result);
        count_recorded(progress, result.run.status == RunStatus::failed, ++outcome.ran,
                       std::chrono::duration<double>(clock::now() - started).count());
        if (options.progress) options.progress(progress);
      } catch (...) {
        fatal = std::current_exception();  // stop handing out work; the workers still get their stop
      }
    }
    if (m.tag == kWriteError && !fatal) fatal = std::make_exception_ptr(outputs::WriteError(m.bytes));
    if (const std::optional<std::size_t> next = fatal ? std::nullopt : dispatcher.next(m.source)) {
      mpi.send(m.source, kWork, u64s({todo[*next]}));
    } else {
      mpi.send(m.source, kStop, u64s({0}));
      const MpiTransport::Message counts = mpi.receive(m.source, kCounts);
      outcome.golden_runs += u64_at(counts.bytes, 0);
      outcome.syntheses += u64_at(counts.bytes, 1);
      --active;
    }
  }
  if (fatal) rethrow_fatal(fatal, progress);
  progress.elapsed_s = std::chrono::duration<double>(clock::now() - started).count();
  db.reset();
  if (options.write_outputs) write_campaign_outputs(options.out_dir);
  return outcome;
}

}  // namespace railcosim::campaigns
