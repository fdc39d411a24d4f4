#include "campaigns/run_executor.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "core/record_table.h"
#include "core/scheduler.h"
#include "outputs/run.h"
#include "scenarios/overrides.h"
#include "scenarios/run_estimate.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/sha256.h"
#include "scenarios/simulation.h"
#include "scenarios/yaml_emitter.h"

namespace railcosim::campaigns {
namespace {

using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); }

struct NullSink : core::RowSink {
  void row(const core::RecordTable&, std::size_t) override {}
};

// The message of a failed run: the exception's, with the handler's cause of an event error.
std::string error_message(const std::exception& e) {
  std::string text = e.what();
  try {
    std::rethrow_if_nested(e);
  } catch (const std::exception& inner) {
    text += ": ";
    text += inner.what();
  } catch (...) {
  }
  return text;
}

// A run without files: the tables are drained every slice (the time series to `series`, the
// rest forgotten), so memory does not grow with simulated time.
outputs::RunRecord simulate(const scenarios::Scenario& scenario, std::uint64_t seed, core::RowSink& series,
                            scenarios::GainCache& gains) {
  scenarios::Simulation sim(scenario, seed, &gains);
  const std::string& prefix = sim.fleet_config().table_prefix;
  core::RecordTable* series_table = sim.recorder().find(prefix + "series");
  core::RecordTable* events_table = sim.recorder().find(prefix + "events");
  NullSink forget;
  auto drain = [&] {
    if (series_table) series_table->drain(series);
    if (events_table) events_table->drain(forget);
    sim.packet_log().drain_resolved([](const net::CopyRow&) {});
  };
  sim.run(scenarios::RunOptions{}, drain);
  drain();
  sim.packet_log().drain_all([](const net::CopyRow&) {});
  return outputs::make_run_record(sim, {}, &gains);
}

double min_spacing(const outputs::RunRecord& r) {
  double m = std::numeric_limits<double>::quiet_NaN();
  for (const auto& t : r.trains) {
    if (std::isfinite(t.min_spacing_m)) m = std::isnan(m) ? t.min_spacing_m : std::min(m, t.min_spacing_m);
  }
  return m;
}

double peak_position_error(const outputs::RunRecord& r) {
  double m = 0.0;
  for (const auto& t : r.trains) m = std::fmax(m, t.peak_abs_position_error_m);
  return m;
}

std::string divergence_text(const outputs::RunRecord& r) {
  const std::string at = "diverged at " + shortest_decimal(r.diverged_at_s) + " s";
  return r.non_finite_train ? at + " (the state of train " + std::to_string(*r.non_finite_train) + " became non-finite)" : at;
}

// The golden run's scenario: the run's tree without its attacks (golden_tree_of).
scenarios::YamlNode without_attacks(scenarios::YamlNode tree) {
  tree.erase("attacks");
  if (scenarios::YamlNode* timeline = tree.find("timeline"); timeline && timeline->kind == scenarios::YamlNode::Kind::sequence) {
    auto& items = timeline->items;
    items.erase(std::remove_if(items.begin(), items.end(),
                               [](const scenarios::YamlNode& item) {
                                 const scenarios::YamlNode* a = item.is_map() ? item.find("action") : nullptr;
                                 return a && (a->scalar == "attack_start" || a->scalar == "attack_end");
                               }),
                items.end());
    if (items.empty()) tree.erase("timeline");
  }
  return tree;
}

GoldenRun run_golden(const scenarios::YamlNode& tree, const std::string& id, std::uint64_t seed,
                     scenarios::GainCache& gains) {
  const auto started = clock::now();
  GoldenRun g;
  g.row.golden_id = id;
  g.row.seed = seed;
  try {
    const scenarios::Scenario scenario = scenarios::scenario_from_tree(tree);
    TraceRecorder recorder(g.trace);
    outputs::RunRecord record = simulate(scenario, seed, recorder, gains);
    g.row.status = record.diverged() ? RunStatus::diverged : RunStatus::completed;
    if (record.diverged()) g.row.error = divergence_text(record);
    g.facts.diverged = record.diverged();
    g.facts.min_spacing_m = g.row.min_spacing_m = min_spacing(record);
    g.row.peak_abs_position_error_m = peak_position_error(record);
    g.record = std::move(record);
  } catch (const std::exception& e) {
    g.row.status = RunStatus::failed;
    g.row.error = error_message(e);
  }
  g.row.wall_time_s = seconds_since(started);
  return g;
}

// The run's seed as its scenario's simulation.seed: the seed that runs is the one in the run's
// resolved scenario, so that a kept run's scenario.yaml reruns it (docs/campaigns.md). A
// `simulation` that is not a mapping is left as it is, for the reader to refuse as before.
void put_seed(scenarios::YamlNode& tree, std::uint64_t seed) {
  scenarios::YamlNode* simulation = tree.is_map() ? tree.find("simulation") : nullptr;
  if (!simulation || !simulation->is_map()) return;
  scenarios::YamlNode value;
  value.kind = scenarios::YamlNode::Kind::scalar;
  value.mark = simulation->mark;
  value.scalar = std::to_string(seed);
  scenarios::apply_override(tree, "simulation.seed", value, simulation->mark);
}

// The run's scenario with the output files the campaign keeps (none unless keep: asks).
scenarios::Scenario with_kept_outputs(scenarios::Scenario s, const KeepSpec& keep) {
  s.outputs.timeseries = keep.timeseries;
  s.outputs.packets = keep.packets;
  s.outputs.events = keep.events;
  return s;
}

}  // namespace

CampaignContext make_campaign_context(Campaign campaign, std::string out_dir) {
  CampaignContext c;
  c.plan = make_plan(campaign);
  c.base_tree = scenarios::load_scenario_tree(campaign.base);
  c.campaign = std::move(campaign);
  c.out_dir = std::move(out_dir);
  return c;
}

std::string kept_run_dir(const std::string& out_dir, std::uint64_t run_id) {
  char name[32];
  std::snprintf(name, sizeof name, "%06llu", static_cast<unsigned long long>(run_id));
  return (std::filesystem::path(out_dir) / "runs" / name).string();
}

scenarios::YamlNode golden_tree_of(const CampaignContext& context, const PlannedRun& run) {
  scenarios::YamlNode tree = context.base_tree;
  apply_assignments(tree, run.assignments);
  return without_attacks(std::move(tree));
}

std::string golden_id(const std::string& golden_yaml, std::uint64_t seed) {
  return scenarios::sha256_hex(golden_yaml + "\nseed: " + std::to_string(seed));
}

RunResult failed_run(const PlannedRun& run, std::string error) {
  RunResult result;
  result.run.run_id = run.run_id;
  result.run.point = run.point;
  result.run.sample = run.sample;
  result.run.seed = run.seed;
  for (const Assignment& a : run.assignments) result.run.values.push_back(a.stored);
  result.run.status = RunStatus::failed;
  result.run.error = std::move(error);
  return result;
}

RunResult execute_run(const CampaignContext& context, const PlannedRun& run, GoldenCache& goldens,
                      scenarios::GainCache& gains) {
  const auto started = clock::now();
  RunResult result;
  RunRow& row = result.run;
  row.run_id = run.run_id;
  row.point = run.point;
  row.sample = run.sample;
  row.seed = run.seed;
  for (const Assignment& a : run.assignments) row.values.push_back(a.stored);
  auto done = [&]() -> RunResult {
    row.wall_time_s = seconds_since(started);
    return std::move(result);
  };

  scenarios::YamlNode tree = context.base_tree;
  scenarios::YamlNode golden_tree;
  scenarios::Scenario scenario;
  try {
    apply_assignments(tree, run.assignments);  // errors about a value point into the campaign file
    // Taken before the seed is put in: a golden id (the SHA-256 of this tree and the seed) stays
    // what earlier versions recorded, so that a resume or a merge with their folders finds them.
    golden_tree = without_attacks(tree);
    put_seed(tree, run.seed);
    scenario = scenarios::scenario_from_tree(tree);
    // The budget of `railcosim run` (scenarios/run_estimate.h), per run: an oversized point is a
    // failed run with the estimate and how to shrink it, not a machine out of memory or disk.
    const scenarios::Scenario sized = with_kept_outputs(scenario, context.campaign.keep);
    scenarios::check_run_budget(sized, scenarios::estimate_run(sized, 1.0, scenarios::kDefaultSliceRows, context.campaign.keep.report),
                                {scenarios::kDefaultMaxOutputBytes, scenarios::kDefaultMaxMemoryBytes});
  } catch (const std::exception& e) {
    row.status = RunStatus::failed;
    row.error = error_message(e);
    return done();
  }

  row.golden_id = golden_id(scenarios::emit_yaml(golden_tree), run.seed);
  const std::shared_ptr<const GoldenRun> golden =
      goldens.get(row.golden_id, [&] { return run_golden(golden_tree, row.golden_id, run.seed, gains); });
  result.golden = golden->row;

  const KeepSpec& keep = context.campaign.keep;
  TraceComparator comparator(golden->trace);
  outputs::RunRecord record;
  try {
    if (keep.any()) {
      scenarios::Scenario kept = with_kept_outputs(scenario, keep);
      // summary.json scenario_sha256: the run has no file chain of its own (the base with the
      // run's assignments and seed), so the hash is of the resolved scenario, the folder's
      // scenario.yaml. A function of the tree alone: the same at any thread count and on any rank.
      kept.sha256 = scenarios::sha256_hex(kept.resolved_yaml);
      scenarios::RunOptions options;
      options.out_dir = kept_run_dir(context.out_dir, run.run_id);
      options.force = true;  // a folder left by an interrupted attempt at this very run
      options.write_report = keep.report;
      outputs::RunHooks hooks;
      hooks.series_observer = &comparator;
      hooks.gains = &gains;
      hooks.campaign_run = true;  // the one writer of DIR/runs/ (railcosim run is refused there)
      try {
        record = outputs::run_scenario(kept, options, hooks);
      } catch (const outputs::OutputExistsError& e) {
        // Something of the user's is where the run's folder goes (a file added to the folder of a
        // run the database did not record, ...): not the run's failure but the folder's, as a
        // full disk. The campaign stops, the run unrecorded, so that the same command redoes it.
        throw outputs::WriteError(std::string("cannot write the kept run folder: ") + e.what());
      }
    } else if (scenario.attacks.empty() && golden->record) {
      record = *golden->record;  // no attack: the run is its own golden run
    } else {
      record = simulate(scenario, run.seed, comparator, gains);
    }
  } catch (const outputs::WriteError&) {
    throw;  // the environment's, not the run's (run_executor.h)
  } catch (const std::exception& e) {
    row.status = RunStatus::failed;
    row.error = error_message(e);
    return done();
  }

  row.status = record.diverged() ? RunStatus::diverged : RunStatus::completed;
  if (record.diverged()) row.error = divergence_text(record);
  for (const outputs::TrainNumbers& t : record.trains) result.trains.push_back({run.run_id, t});
  for (std::size_t i = 0; i < record.attacks.size(); ++i) {
    result.attacks.push_back({run.run_id, static_cast<std::uint32_t>(i), record.attacks[i]});
  }
  result.packets = packet_rows(run.run_id, record.packets);

  if (golden->row.status == RunStatus::failed) {
    row.error = "golden run failed: " + golden->row.error;  // not classified: nothing to compare with
    return done();
  }
  Deviation deviation;
  if (scenario.attacks.empty() && !keep.any()) {
    deviation.identical = true;
  } else {
    deviation = {comparator.max_position_deviation_m(), comparator.max_velocity_deviation_mps(), comparator.identical()};
  }
  row.position_deviation_m = deviation.position_m;
  row.velocity_deviation_mps = deviation.velocity_mps;
  const Classification c = classify(record, golden->facts, deviation, context.campaign.outcome,
                                    safety_distance_m(context.campaign.outcome, scenario));
  row.outcome = c.outcome;
  row.severe_reason = c.severe_reason;
  return done();
}

}  // namespace railcosim::campaigns
