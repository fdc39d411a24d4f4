#pragma once
// The campaign subcommands of the railcosim command: campaign, merge, and report of a campaign
// folder. Options in, exit status out; all work is in campaigns/.
#include <optional>
#include <string>
#include <vector>

namespace railcosim::campaigns {
class MpiTransport;
}

namespace railcosim::cli {

struct CampaignArgs {
  std::string file, out_dir;
  std::optional<std::string> shard;  // as given (an empty one included: refused like any bad i/n)
  unsigned jobs = 1;
  bool mpi = false;
  bool dry_run = false;
};

// `mpi`: this rank's transport under `--mpi` (tools/railcosim/main.cpp opens it), null in a
// railcosim built without MPI.
int do_campaign(const CampaignArgs& args, int argc, char** argv, campaigns::MpiTransport* mpi = nullptr);
int do_merge(const std::string& out_dir, const std::vector<std::string>& inputs);
// `railcosim report DIR` on a campaign folder.
int do_campaign_report(const std::string& dir);

}  // namespace railcosim::cli
