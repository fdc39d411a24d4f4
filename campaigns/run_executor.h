#pragma once
// One planned run of a campaign, start to finish: its scenario (the base tree with the run's
// assignments), its golden run (from the cache), the attacked run streamed against the golden
// trace, the classification and the rows the database records. Never throws for a problem of the
// run itself: a point that fails validation, a model that refuses it or a run that throws is a
// RunResult with status failed and the message. A kept file that cannot be written is not the
// run's problem but the environment's (disk full, file size limit, I/O error): execute_run throws
// that outputs::WriteError, the temporary run folder already removed. Shares nothing mutable
// with other runs but the two thread-safe caches.
#include <cstdint>
#include <string>

#include "campaigns/campaign.h"
#include "campaigns/campaign_results.h"
#include "campaigns/golden_cache.h"
#include "campaigns/run_plan.h"
#include "scenarios/gain_cache.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::campaigns {

// What every run of one campaign reads (never written while runs go).
struct CampaignContext {
  Campaign campaign;
  RunPlan plan;
  scenarios::YamlNode base_tree;  // the base scenario after its base: chain
  std::string out_dir;            // DIR; kept run folders go to DIR/runs/<run_id>
};

CampaignContext make_campaign_context(Campaign campaign, std::string out_dir);

RunResult execute_run(const CampaignContext& context, const PlannedRun& run, GoldenCache& goldens,
                      scenarios::GainCache& gains);

// The scenario of a run's golden run: the base tree with the run's assignments, without its
// attacks (the attacks list and the timeline's attack_start/attack_end actions; link failures,
// gusts and everything else stay), before its seed is put in. Throws scenarios::ValidationError
// if an assignment does not apply (the run fails without a golden run).
scenarios::YamlNode golden_tree_of(const CampaignContext& context, const PlannedRun& run);
// The golden run's id: the SHA-256 of that tree as YAML (scenarios::emit_yaml) and the seed, as
// earlier versions recorded it. Runs with the same id share one golden run.
std::string golden_id(const std::string& golden_yaml, std::uint64_t seed);

// The result of a run that could not even be attempted properly (the executor itself threw, e.g.
// out of memory): status failed with `error`, nothing else.
RunResult failed_run(const PlannedRun& run, std::string error);

// The folder a kept run is written to: DIR/runs/000042 (six digits or more, so they sort).
std::string kept_run_dir(const std::string& out_dir, std::uint64_t run_id);

}  // namespace railcosim::campaigns
