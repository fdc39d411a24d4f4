#include "campaign_command.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "campaigns/campaign_folder.h"
#include "campaigns/campaign_loader.h"
#include "campaigns/campaign_report.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/kept_runs_merge.h"
#include "campaigns/merge_staging.h"
#include "campaigns/mpi_campaign.h"
#include "campaigns/results_db.h"
#include "campaigns/run_plan.h"

namespace railcosim::cli {
namespace {

std::string clock_text(double s) {
  const auto t = static_cast<long long>(std::llround(s));
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, t / 60 % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lld:%02lld", t / 60, t % 60);
  return buf;
}

// A bar redrawn in place on a terminal; on a pipe or file, a plain line per 5 % (and the last).
class ProgressPrinter {
 public:
  ProgressPrinter() : tty_(::isatty(STDERR_FILENO) == 1) {}
  void operator()(const campaigns::Progress& p) {
    const double share = p.total ? static_cast<double>(p.recorded) / static_cast<double>(p.total) : 1.0;
    const std::string eta = p.eta_s ? clock_text(*p.eta_s) : "?";
    if (tty_) {
      const int width = 30, filled = static_cast<int>(share * width);
      std::fprintf(stderr, "\rrailcosim: [%s%s] %llu/%llu runs, %llu failed, %s elapsed, ETA %s ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   static_cast<unsigned long long>(p.recorded), static_cast<unsigned long long>(p.total),
                   static_cast<unsigned long long>(p.failed), clock_text(p.elapsed_s).c_str(), eta.c_str());
      if (p.recorded == p.total) std::fprintf(stderr, "\n");
    } else {
      const int step = static_cast<int>(share * 20);
      if (step == last_step_ && p.recorded != p.total) return;
      last_step_ = step;
      std::fprintf(stderr, "railcosim: %llu/%llu runs recorded, %llu failed, %s elapsed, ETA %s\n",
                   static_cast<unsigned long long>(p.recorded), static_cast<unsigned long long>(p.total),
                   static_cast<unsigned long long>(p.failed), clock_text(p.elapsed_s).c_str(), eta.c_str());
    }
    std::fflush(stderr);
  }

 private:
  bool tty_;
  int last_step_ = -1;
};

void print_result(const std::string& dir, const campaigns::CampaignOutcome& o) {
  const campaigns::Progress& p = o.progress;
  std::cout << "campaign: " << p.recorded << " of " << p.total << " runs recorded (" << o.ran << " now, "
            << p.resumed << " before), " << p.failed << " failed; " << o.golden_runs << " golden run(s), "
            << o.syntheses << " gain synthesis(es)\n";
  std::cout << "results:  " << dir << "/ (campaign.sqlite, runs.csv, summary.json, report.html)\n";
  if (p.failed > 0) {
    std::cerr << "railcosim: warning: " << p.failed
              << " run(s) failed; their messages are in runs.csv (error), summary.json (failures) and the report\n";
  }
}

// 0, or 1 when every run of the campaign failed (a job script must see that; some failed runs
// are results, recorded with their messages).
int exit_status(const campaigns::CampaignOutcome& o) {
  const campaigns::Progress& p = o.progress;
  if (p.total > 0 && p.failed == p.total) {
    std::cerr << "railcosim: every run failed; see runs.csv (error) for why\n";
    return 1;
  }
  return 0;
}

}  // namespace

int do_campaign(const CampaignArgs& args, int argc, char** argv, campaigns::MpiTransport* mpi) {
  (void)argc;
  (void)argv;
  campaigns::CampaignOptions options;
  options.out_dir = args.out_dir;
  options.jobs = args.jobs;
  if (args.shard) {
    try {
      options.shard = campaigns::parse_shard(*args.shard);
    } catch (const std::invalid_argument& e) {
      std::cerr << "railcosim: " << e.what() << "\n";
      return 2;
    }
  }
  if (args.dry_run) {
    const campaigns::Campaign c = campaigns::load_campaign(args.file);
    const campaigns::RunPlan plan = campaigns::make_plan(c);
    std::size_t runs = plan.runs.size();
    if (options.shard) runs = campaigns::shard_of(plan, options.shard->index, options.shard->count).size();
    std::cout << args.file << ": ok (" << plan.points << " point(s), " << runs << " run(s)";
    if (!plan.columns.empty()) {
      std::cout << "; swept:";
      for (const auto& c2 : plan.columns) std::cout << " " << c2;
    }
    std::cout << ")\n";
    return 0;
  }
  ProgressPrinter printer;
  if (args.mpi) {
    if (mpi == nullptr) {
      std::cerr << "railcosim: --mpi: this railcosim was built without MPI (install libopenmpi-dev and rebuild)\n";
      return 2;
    }
    const bool root = mpi->rank() == 0;
    if (root) options.progress = [&printer](const campaigns::Progress& p) { printer(p); };
    const campaigns::CampaignOutcome o = campaigns::run_campaign_mpi(*mpi, args.file, options);
    if (!root) return 0;
    print_result(args.out_dir, o);
    return exit_status(o);
  }
  options.progress = [&printer](const campaigns::Progress& p) { printer(p); };
  const campaigns::CampaignOutcome o = campaigns::run_campaign(args.file, options);
  print_result(args.out_dir, o);
  return exit_status(o);
}

int do_merge(const std::string& out_dir, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  fs::path target = fs::path(out_dir).lexically_normal();
  if (!target.has_filename() && target.has_parent_path()) target = target.parent_path();  // "out/"
  auto refuse_existing_out = [&] {
    if (campaigns::is_campaign_folder(target.string()) && campaigns::is_campaign_folder_locked(target.string())) {
      // Held by a writer (campaign, report) or a reader (another merge): in use either way.
      throw campaigns::CampaignBusyError("another railcosim process is using " + out_dir + " (" +
                                         (target / ".lock").string() +
                                         " is locked); merge writes a new folder: choose another OUT");
    }
    throw campaigns::NotACampaignFolderError(out_dir + " already exists; merge writes a new folder");
  };
  if (fs::exists(fs::symlink_status(target))) refuse_existing_out();
  std::vector<std::string> databases;
  // Each input held with a shared lock until OUT is complete: a shard whose campaign still runs
  // (or whose report is being rewritten) is refused, and no campaign starts on it meanwhile.
  std::vector<std::unique_ptr<campaigns::CampaignFolderLock>> held;
  for (const std::string& dir : inputs) {
    if (!campaigns::is_campaign_folder(dir)) {
      throw campaigns::NotACampaignFolderError(dir + " is not a campaign folder (no campaign.sqlite)");
    }
    const std::string lock = (fs::path(dir) / ".lock").string();
    held.push_back(std::make_unique<campaigns::CampaignFolderLock>(
        dir, "another railcosim process is writing " + dir + " (" + lock + " is locked); merge it when it has finished",
        campaigns::CampaignFolderLock::Mode::shared));
    databases.push_back((fs::path(dir) / "campaign.sqlite").string());
  }
  // A folder a merge into OUT left when it was killed (kill -9, a power cut) is removed if it is
  // surely one (campaigns/merge_staging.h), else named.
  for (const campaigns::MergeLeftover& l : campaigns::remove_merge_leftovers(target)) {
    if (l.removed) std::cout << "removed: " << l.path.string() << " (left by an interrupted merge into " << out_dir << ")\n";
    else std::cerr << "railcosim: warning: " << l.path.string() << " is named like the folder of a merge into " << out_dir
                   << " but is left as it is: " << l.why_left << "\n";
  }
  // Built in a fresh folder of our own next to OUT (never a name someone else uses) and renamed
  // when complete, so OUT is whole or absent and nothing else is ever removed.
  campaigns::MergeStaging staging(target);
  const fs::path& tmp = staging.dir();
  campaigns::merge_databases((tmp / "campaign.sqlite").string(), databases);
  // Kept run folders (keep:) come along; a run present in two shards is the same run.
  campaigns::merge_kept_runs(tmp.string(), inputs);
  campaigns::write_campaign_outputs(tmp.string());
  // The counts for the message, read while OUT is still ours alone (once renamed, a campaign may start on it).
  const campaigns::CampaignData data = campaigns::ResultsDb::open_read_only((tmp / "campaign.sqlite").string()).read_all();
  // Renamed with its .lock still held (it becomes OUT/.lock, as a campaign leaves one): killed at
  // any instant before, the folder is a leftover the next merge removes.
  // Never over a folder that appeared meanwhile (a campaign started on OUT): rename(2) would
  // replace an empty one silently.
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) != 0) {
    const int error = errno;
    if (error == EEXIST) refuse_existing_out();
    if (error != EINVAL) throw std::runtime_error("cannot rename " + tmp.string() + " to " + out_dir + ": " + std::strerror(error));
    if (fs::exists(fs::symlink_status(target))) refuse_existing_out();  // a file system without RENAME_NOREPLACE
    fs::rename(tmp, target);
  }
  staging.renamed();
  std::cout << "merged:  " << inputs.size() << " folder(s), " << data.runs.size() << " of " << data.planned_runs
            << " runs\nresults: " << out_dir << "/ (campaign.sqlite, runs.csv, summary.json, report.html)\n";
  return 0;
}

int do_campaign_report(const std::string& dir) {
  // The campaign writing DIR rewrites these files too: not while it runs (exit 3, as campaign).
  const std::string lock = (std::filesystem::path(dir) / ".lock").string();
  const campaigns::CampaignFolderLock held(dir, "another railcosim process is writing " + dir + " (" + lock +
                                                    " is locked); run report when it has finished");
  campaigns::write_campaign_outputs(dir);
  std::cout << "report:  " << dir << "/report.html (and summary.json, runs.csv)\n";
  return 0;
}

}  // namespace railcosim::cli
