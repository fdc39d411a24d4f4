#include "campaigns/campaign_runner.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <mutex>
#include <set>
#include <string_view>

#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>

#include "campaigns/campaign_folder.h"
#include "campaigns/campaign_loader.h"
#include "campaigns/campaign_report.h"
#include "campaigns/golden_order.h"
#include "campaigns/results_db.h"
#include "campaigns/run_executor.h"
#include "outputs/buffered_file.h"
#include "scenarios/yaml_emitter.h"

namespace railcosim::campaigns {

Shard parse_shard(const std::string& text) {
  const auto bad = [&] {
    return std::invalid_argument("--shard '" + text + "': expected i/n, two whole numbers in decimal digits only (no "
                                 "sign, space or other character) with 1 <= i <= n <= " + std::to_string(kMaxShards) +
                                 ", e.g. --shard 2/8");
  };
  // Digits only, as a whole: from_chars alone would take a leading '-' (and stoul spaces and '+').
  // Leading zeros are decimal (08 is 8): job scripts pad numbers, and nothing here reads octal.
  const auto number = [&](std::string_view digits) {
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos) throw bad();
    std::uint64_t value = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc() || end != digits.data() + digits.size()) throw bad();  // too large
    return value;
  };
  const std::string_view whole(text);
  const auto slash = whole.find('/');
  if (slash == std::string_view::npos) throw bad();
  const std::uint64_t i = number(whole.substr(0, slash)), n = number(whole.substr(slash + 1));
  if (i < 1 || i > n || n > kMaxShards) throw bad();
  return Shard{static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(n)};
}

namespace {

std::string described(const SweptValue& v) {
  return v.kind == SweptValue::Kind::text ? "the text '" + v.text + "'" : "the number " + v.text;
}

// The first value of the plan that a folder of value_text = scalar stored otherwise than this
// railcosim does (34.0 was the text 34.0, "34" the number 34), described; empty when none. A
// folder without value_text stored the same for every value but quoted ones (refused apart).
std::string typed_difference(const CampaignContext& context) {
  const Campaign& c = context.campaign;
  auto differs = [](const std::string& path, const scenarios::YamlNode& v) -> std::string {
    const SweptValue before = stored_before_typed(text_before_typed_values(v));
    const SweptValue now = swept_value(v);
    if (before == now) return "";
    return path + " = " + scenarios::emit_flow(v) + ": before " + described(before) + ", now " + described(now);
  };
  for (const auto* keys : {&c.grid, &c.zip}) {
    for (const SweptKey& k : *keys)
      for (const scenarios::YamlNode& v : k.values)
        if (std::string d = differs(k.path, v); !d.empty()) return d;
  }
  const std::size_t first_sampled = c.grid.size() + c.zip.size();
  for (std::size_t s = 0; s < c.monte_carlo.sample.size(); ++s) {
    const SampledKey& k = c.monte_carlo.sample[s];
    if (k.distribution.kind == Distribution::Kind::choice) {
      for (const scenarios::YamlNode& v : k.distribution.choices)
        if (std::string d = differs(k.path, v); !d.empty()) return d;
      continue;
    }
    // Drawn numbers, from the plan: one run per (point, sample), the seeds being the innermost.
    // (Only a draw of exactly -0 was stored otherwise: the text -0, now the number 0.)
    const std::vector<PlannedRun>& runs = context.plan.runs;
    for (std::size_t r = 0; r < runs.size(); r += c.seeds.size())
      if (std::string d = differs(k.path, runs[r].assignments[first_sampled + s].value); !d.empty()) return d;
  }
  return "";
}

}  // namespace

CampaignIdentity identity_of(const CampaignContext& context) {
  const Campaign& c = context.campaign;
  CampaignIdentity id{c.file, c.sha256, c.name, c.description, context.plan.columns, std::vector<std::string>{},
                      context.plan.runs.size()};
  for (const auto* keys : {&c.grid, &c.zip}) {
    for (const SweptKey& k : *keys) id.point_columns->push_back(k.path);
  }
  // Over the file's values, not the plan's runs (a drawn number is never quoted): a scalar whose
  // stored text was, before value_text, its flow YAML with quotes.
  auto quoted = [](const scenarios::YamlNode& v) {
    return v.kind == scenarios::YamlNode::Kind::scalar && scenarios::emit_flow(v) != v.scalar;
  };
  for (const auto* keys : {&c.grid, &c.zip}) {
    for (const SweptKey& k : *keys) id.quoted_values_in_plan |= std::any_of(k.values.begin(), k.values.end(), quoted);
  }
  for (const SampledKey& k : c.monte_carlo.sample) {
    const auto& choices = k.distribution.choices;
    id.quoted_values_in_plan |= std::any_of(choices.begin(), choices.end(), quoted);
  }
  id.typed_difference = typed_difference(context);
  return id;
}

void count_recorded(Progress& p, bool failed, std::uint64_t ran, double elapsed_s) {
  ++p.recorded;
  if (failed) ++p.failed;
  p.elapsed_s = elapsed_s;
  p.eta_s = elapsed_s / static_cast<double>(ran) * static_cast<double>(p.total - p.recorded);
}

std::uint64_t count_failed(const ResultsDb& db, const std::vector<PlannedRun>& runs) {
  const std::set<std::uint64_t> failed = db.failed_run_ids();
  std::uint64_t n = 0;
  for (const PlannedRun& r : runs) n += failed.count(r.run_id);
  return n;
}

[[noreturn]] void rethrow_fatal(const std::exception_ptr& fatal, const Progress& progress) {
  try {
    std::rethrow_exception(fatal);
  } catch (const outputs::WriteError& e) {
    throw outputs::WriteError(std::string(e.what()) + "; the campaign stopped with " + std::to_string(progress.recorded) +
                              " of " + std::to_string(progress.total) +
                              " runs recorded (the others are not: the same command resumes it)");
  }
}

CampaignOutcome run_campaign(const std::string& campaign_file, const CampaignOptions& options) {
  return run_campaign(load_campaign(campaign_file), options);
}

CampaignOutcome run_campaign(const Campaign& campaign, const CampaignOptions& options) {
  using clock = std::chrono::steady_clock;
  const auto started = clock::now();
  CampaignFolder folder(options.out_dir);
  const CampaignContext context = make_campaign_context(campaign, options.out_dir);
  const std::vector<PlannedRun> runs =
      options.shard ? shard_of(context.plan, options.shard->index, options.shard->count) : context.plan.runs;

  ResultsDb db = folder.open_database(identity_of(context));
  const std::set<std::uint64_t> recorded = db.recorded_run_ids();

  CampaignOutcome outcome;
  outcome.database = folder.database();
  Progress& progress = outcome.progress;
  progress.total = runs.size();
  std::vector<const PlannedRun*> todo;
  for (const PlannedRun& r : runs) {
    if (recorded.count(r.run_id)) {
      ++progress.recorded;
    } else {
      todo.push_back(&r);
    }
  }
  progress.resumed = progress.recorded;
  progress.failed = count_failed(db, runs);

  const unsigned jobs = std::max(1u, options.jobs);
  // The runs sharing a golden run started together (golden_order.h), so that each golden run is
  // computed once with room in the cache for what the threads have in flight.
  const std::vector<std::size_t> order = interleaved(golden_groups(context, todo), jobs);
  GoldenCache goldens(2 * jobs + 8);
  scenarios::GainCache gains;
  std::mutex db_mutex;  // the one connection, one run's transaction at a time
  std::mutex fatal_mutex;
  std::exception_ptr fatal;
  std::atomic<bool> stop{false};
  {
    boost::asio::thread_pool pool(jobs);
    for (const std::size_t i : order) {
      boost::asio::post(pool, [&, run = todo[i]] {
        // Nothing may escape a pool task (it would end the process): a failure of the executor
        // is the run's, a failure to record or to write a kept file is the campaign's.
        try {
          if (stop) return;
          RunResult result;
          try {
            result = execute_run(context, *run, goldens, gains);
          } catch (const outputs::WriteError&) {
            throw;  // the disk's, not the run's: not recorded, so that a resume redoes it
          } catch (const std::exception& e) {  // not the run's own problem (e.g. out of memory)
            result = failed_run(*run, e.what());
          }
          std::lock_guard lock(db_mutex);
          if (stop) return;
          db.record(result);
          count_recorded(progress, result.run.status == RunStatus::failed, ++outcome.ran,
                         std::chrono::duration<double>(clock::now() - started).count());
          if (options.progress) options.progress(progress);
        } catch (...) {  // the database is the campaign: stop rather than lose runs
          std::lock_guard lock(fatal_mutex);
          if (!fatal) fatal = std::current_exception();
          stop = true;
        }
      });
    }
    pool.join();
  }
  if (fatal) rethrow_fatal(fatal, outcome.progress);
  outcome.golden_runs = goldens.computed();
  outcome.syntheses = gains.solved();
  progress.elapsed_s = std::chrono::duration<double>(clock::now() - started).count();
  if (options.write_outputs) write_campaign_outputs(options.out_dir);
  return outcome;
}

}  // namespace railcosim::campaigns
