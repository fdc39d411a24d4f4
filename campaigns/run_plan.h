#pragma once
// The runs of a campaign, in one deterministic order, each with the assignments that make its
// scenario from the base. A run's values depend only on (campaign, point, sample, seed): not on
// how many runs there are, their order, the thread count, MPI or shards.
//
// ORDER. Points are the grid's Cartesian product (first key slowest) times the zip index
// (slowest of all when there is no grid... see make_plan); within a point, Monte-Carlo samples,
// then seeds. run_id = 1 + index in that order.
//
// MONTE CARLO. Sample s of point p draws each sampled key, in file order, from
// core::RandomStream(campaign.seed, "campaign/point=<p>/sample=<s>").
#include <cstdint>
#include <string>
#include <vector>

#include "campaigns/campaign.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::campaigns {

struct Assignment {
  std::string path;          // --set key path
  scenarios::YamlNode value; // keeps its campaign-file mark (a drawn number: the sample key's mark)
  std::string text;          // the value as one line of YAML flow text (database columns)
};

struct PlannedRun {
  std::uint64_t run_id = 0;  // 1-based
  std::uint32_t point = 0;   // 0-based
  std::uint32_t sample = 0;  // 0-based Monte-Carlo draw; 0 without monte_carlo
  std::uint64_t seed = 0;    // simulation seed
  std::vector<Assignment> assignments;  // one per RunPlan::columns entry, same order
};

struct RunPlan {
  // The swept key paths: grid keys, zip keys, then sampled keys (the database's value columns).
  std::vector<std::string> columns;
  std::uint32_t points = 0;
  std::vector<PlannedRun> runs;
};

RunPlan make_plan(const Campaign& campaign);

// A shard of the plan for job arrays: runs whose (run_id - 1) % count == index - 1 (index 1-based).
std::vector<PlannedRun> shard_of(const RunPlan& plan, std::uint32_t index, std::uint32_t count);

}  // namespace railcosim::campaigns
