// write_campaign_outputs (campaigns/campaign_report.h): the files a campaign folder shows, all
// rebuilt from the database alone.
#include <filesystem>
#include <fstream>

#include "campaigns/campaign_folder.h"
#include "campaigns/campaign_report.h"
#include "campaigns/results_db.h"
#include "campaigns/statistics.h"

namespace railcosim::campaigns {
namespace {

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

void write_campaign_outputs(const std::string& dir) {
  const std::filesystem::path folder(dir);
  const CampaignData data = ResultsDb::open_read_only((folder / "campaign.sqlite").string()).read_all();
  const CampaignStats stats = compute_statistics(data);
  write_atomically(folder / "summary.json", to_json(data, stats).dump(2) + "\n");
  write_runs_csv(data, (folder / "runs.csv").string());
  write_atomically(folder / "report.html", campaign_report_html(data, stats));
}

}  // namespace railcosim::campaigns
