// write_campaign_outputs (campaigns/campaign_report.h): the files a campaign folder shows, all
// rebuilt from the database alone.
#include <filesystem>

#include "campaigns/campaign_report.h"
#include "campaigns/results_db.h"
#include "campaigns/statistics.h"
#include "outputs/output_writer.h"

namespace railcosim::campaigns {

void write_campaign_outputs(const std::string& dir) {
  const std::filesystem::path folder(dir);
  const CampaignData data = ResultsDb::open_read_only((folder / "campaign.sqlite").string()).read_all();
  const CampaignStats stats = compute_statistics(data);
  outputs::write_file_atomically((folder / "summary.json").string(), to_json(data, stats).dump(2) + "\n");
  write_runs_csv(data, (folder / "runs.csv").string());
  outputs::write_file_atomically((folder / "report.html").string(), campaign_report_html(data, stats));
}

}  // namespace railcosim::campaigns
