#pragma once
// The runs of a campaign, in one deterministic order, each with the assignments that make its
// scenario from the base. A run's values depend only on (campaign, point, sample, seed): not on
// how many runs there are, their order, the thread count, MPI or shards.
//
// ORDER. A point is one value of each grid key and one zip index. Points are numbered with the
// grid keys as digits, in file order, first key slowest, and the zip index as the fastest digit:
// point = ((g_0 * n_1 + g_1) * n_2 + ...) * zip_length + z. Without zip there is no zip digit;
// without grid the points are the zip indices; with neither there is one point. Within a point,
// Monte-Carlo samples 0..runs-1 (one sample, 0, without monte_carlo), and within a sample the
// seeds in the campaign's order. run_id = 1 + index in that order.
//
// MONTE CARLO. Sample s of point p draws each sampled key, in file order, from
// core::RandomStream(campaign.seed, "campaign/point=<p>/sample=<s>"): uniform(a, b), normal(m, s),
// or choices[uniform_index(n)]. A drawn number is a scalar whose text is the shortest decimal
// that reads back to the same double, marked at the sampled key.
//
// APPLYING. A run's scenario is the base tree with its assignments applied in columns order
// (scenarios::apply_override with the value node): grid keys, zip keys, then sampled keys, each
// in file order. A later key may set a key inside an earlier one's value (grid attacks[0] as a
// whole entry, then sample attacks[0].start); the loader refuses the reverse.
#include <cstdint>
#include <string>
#include <vector>

#include "campaigns/campaign.h"
#include "campaigns/campaign_results.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::campaigns {

struct Assignment {
  std::string path;          // --set key path
  scenarios::YamlNode value; // keeps its campaign-file mark (a drawn number: the sample key's mark)
  // The database column's value (swept_value): a number as the run reads it, else a text.
  SweptValue stored;
  scenarios::SourceMark key_mark;  // of the key path in the campaign file (errors about the path)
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

// What the database stores of a swept value (campaign_results.h SweptValue): a plain scalar that
// the scenario reads as a number (scenarios::scalar_number) is an integer (whole number text in
// int64) or a real, a quoted or word scalar its text without quotes, a map or list its one line
// of flow YAML ({target: "radio:3", start: 30}).
SweptValue swept_value(const scenarios::YamlNode& value);
// The text railcosim stored with meta value_text = scalar, for resuming such folders
// (results_db.h ValueForm): a scalar's text without quotes, a map or list as flow YAML; it was
// an INTEGER or REAL only when it was the number's shortest form (stored_before_typed).
std::string text_before_typed_values(const scenarios::YamlNode& value);

// Pieces of make_plan, for the loader's checks and for running one run without the whole plan.
std::vector<std::string> columns_of(const Campaign& campaign);  // RunPlan::columns
std::uint64_t point_count(const Campaign& campaign);             // may exceed RunPlan::points' type
// The assignments of (point, sample): PlannedRun::assignments of its runs.
std::vector<Assignment> assignments_of(const Campaign& campaign, std::uint32_t point, std::uint32_t sample);

// A run's scenario tree: `tree` (the base's, scenarios::load_scenario_tree) with the assignments
// applied in order (scenarios::apply_override). Throws scenarios::ValidationError.
void apply_assignments(scenarios::YamlNode& tree, const std::vector<Assignment>& assignments);

// A shard of the plan for job arrays: runs whose (run_id - 1) % count == index - 1 (index 1-based),
// in plan order. Throws std::invalid_argument unless 1 <= index <= count.
std::vector<PlannedRun> shard_of(const RunPlan& plan, std::uint32_t index, std::uint32_t count);

}  // namespace railcosim::campaigns
