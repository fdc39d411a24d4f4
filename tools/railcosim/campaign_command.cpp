#include "campaign_command.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "campaigns/campaign_folder.h"
#include "campaigns/campaign_loader.h"
#include "campaigns/campaign_report.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/results_db.h"
#include "campaigns/run_plan.h"
#ifdef RAILCOSIM_HAVE_MPI
#include "campaigns/mpi_campaign.h"
#endif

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

}  // namespace

int do_campaign(const CampaignArgs& args, int argc, char** argv) {
  (void)argc;
  (void)argv;
  campaigns::CampaignOptions options;
  options.out_dir = args.out_dir;
  options.jobs = args.jobs;
  if (!args.shard.empty()) {
    try {
      options.shard = campaigns::parse_shard(args.shard);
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
#ifdef RAILCOSIM_HAVE_MPI
    const bool root = campaigns::mpi_rank() == 0;
    if (root) options.progress = [&printer](const campaigns::Progress& p) { printer(p); };
    const campaigns::CampaignOutcome o = campaigns::run_campaign_mpi(args.file, options);
    if (root) print_result(args.out_dir, o);
    return 0;
#else
    std::cerr << "railcosim: --mpi: this railcosim was built without MPI (install libopenmpi-dev and rebuild)\n";
    return 2;
#endif
  }
  options.progress = [&printer](const campaigns::Progress& p) { printer(p); };
  const campaigns::CampaignOutcome o = campaigns::run_campaign(args.file, options);
  print_result(args.out_dir, o);
  return 0;
}

int do_merge(const std::string& out_dir, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  if (fs::exists(out_dir)) throw campaigns::NotACampaignFolderError(out_dir + " already exists; merge writes a new folder");
  std::vector<std::string> databases;
  for (const std::string& dir : inputs) {
    if (!campaigns::is_campaign_folder(dir)) {
      throw campaigns::NotACampaignFolderError(dir + " is not a campaign folder (no campaign.sqlite)");
    }
    databases.push_back((fs::path(dir) / "campaign.sqlite").string());
  }
  const fs::path tmp = fs::path(out_dir).lexically_normal().string() + ".partial";
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    fs::create_directories(tmp);
    campaigns::merge_databases((tmp / "campaign.sqlite").string(), databases);
    campaigns::write_campaign_outputs(tmp.string());
    fs::rename(tmp, out_dir);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  const campaigns::CampaignData data = campaigns::ResultsDb::open_read_only((fs::path(out_dir) / "campaign.sqlite").string()).read_all();
  std::cout << "merged:  " << inputs.size() << " folder(s), " << data.runs.size() << " of " << data.planned_runs
            << " runs\nresults: " << out_dir << "/ (campaign.sqlite, runs.csv, summary.json, report.html)\n";
  return 0;
}

int do_campaign_report(const std::string& dir) {
  campaigns::write_campaign_outputs(dir);
  std::cout << "report:  " << dir << "/report.html (and summary.json, runs.csv)\n";
  return 0;
}

}  // namespace railcosim::cli
