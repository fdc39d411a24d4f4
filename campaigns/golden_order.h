#pragma once
// The order in which a campaign starts its runs, so that the runs sharing a golden run (the same
// scenario without attacks and seed: run_executor.h golden_id) start close together and each
// golden run is computed once while the cache (golden_cache.h) holds only a few, whatever the
// order of the campaign's keys. In plan order, a grid whose non-attack key is swept faster than
// an attack key (attacks[0].end slowest, amets.threshold fastest) uses every golden run of a
// point's seeds again only a point later: with more of them than the cache holds, each was
// recomputed for every run (200 golden runs for 200 runs, 50 distinct). Only the order in which
// runs start changes: a run's result depends on its plan entry alone, and the database records
// each by its run id.
#include <cstddef>
#include <map>
#include <optional>
#include <vector>

#include "campaigns/run_executor.h"
#include "campaigns/run_plan.h"

namespace railcosim::campaigns {

// The runs grouped by golden run, as positions in `runs`: groups in the order of their first run,
// each group's runs in the order of `runs`; a run whose assignments do not apply (it fails
// without a golden run) is a group of its own. One scenario tree is made per (point, sample) in a
// row of `runs` (the seeds of one vary only the id).
std::vector<std::vector<std::size_t>> golden_groups(const CampaignContext& context,
                                                    const std::vector<const PlannedRun*>& runs);

// For threads sharing one cache: `window` groups at a time (the thread count), their runs
// interleaved — the first run of each, then the second of each, ... — so that the threads start
// up to `window` golden runs at once rather than wait for one, and a group's later runs find its
// golden run cached. Positions, as the groups hold them.
std::vector<std::size_t> interleaved(const std::vector<std::vector<std::size_t>>& groups, std::size_t window);

// For MPI workers, each with a cache of its own: a worker gets the next run of the group it works
// on, else the first run of the next group not started, else (every group started) a run of the
// group with the most runs left, whose golden run that worker then computes too (so that no
// worker idles while runs are left: at most one such golden run per worker and group).
class GoldenDispatcher {
 public:
  explicit GoldenDispatcher(std::vector<std::vector<std::size_t>> groups);
  // The next run (a position, as the groups hold them) for `worker`; nothing when none is left.
  std::optional<std::size_t> next(int worker);

 private:
  std::vector<std::vector<std::size_t>> groups_;
  std::vector<std::size_t> handed_;  // per group: how many of its runs were handed out
  std::size_t fresh_ = 0;            // groups from here on are not started
  std::map<int, std::size_t> current_;
};

}  // namespace railcosim::campaigns
