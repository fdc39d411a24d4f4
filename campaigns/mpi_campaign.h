#pragma once
// `mpirun -np K railcosim campaign FILE --out DIR --mpi`: rank 0 owns DIR and its database and
// hands out runs one at a time to ranks 1..K-1 as they become free (dynamic load balancing: a
// slow run never holds up a queue); a worker loads the campaign itself (the file must be
// readable on every node, as must DIR for kept run folders), runs a run exactly as a thread would
// (campaigns/run_executor.h) and sends the encoded RunResult back; rank 0 records it. The rows are
// those of `-j N`. With one rank, the runs go on a thread pool of options.jobs workers instead.
// MPI itself is behind campaigns/mpi_transport.h (the railcosim command opens it only for --mpi).
#include "campaigns/campaign_runner.h"
#include "campaigns/mpi_transport.h"

namespace railcosim::campaigns {

// Call on every rank with its transport. Rank 0 returns the outcome and throws what run_campaign
// would; a worker returns an empty outcome, and throws MpiWorkerAbort when rank 0 could not
// start (rank 0 reports why).
CampaignOutcome run_campaign_mpi(MpiTransport& mpi, const std::string& campaign_file, const CampaignOptions& options);

class MpiWorkerAbort : public std::runtime_error {
 public:
  MpiWorkerAbort(int exit_status, const std::string& why) : std::runtime_error(why), exit_status_(exit_status) {}
  // The status rank 0 exits with (the CLI's: 2 invalid campaign, 3 folder refused, 1 otherwise).
  int exit_status() const { return exit_status_; }

 private:
  int exit_status_;
};

}  // namespace railcosim::campaigns
