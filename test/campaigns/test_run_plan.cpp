// The run plan (campaigns/run_plan.h): its size and order, Monte-Carlo draws that depend only on
// (campaign seed, point, sample), shards, and the shipped campaigns in scenarios/campaigns/.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "campaign_test_support.h"
#include "campaigns/campaign_loader.h"
#include "campaigns/run_plan.h"
#include "core/random_stream.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::campaigns {
namespace {

namespace fs = std::filesystem;

const std::string kBaseLine = "base: " + std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/attack-train3.yaml\n";

Campaign load(const std::string& text) { return load_campaign_text(kBaseLine + text, "c.yaml"); }

std::vector<std::string> texts(const PlannedRun& run) {
  std::vector<std::string> out;
  for (const Assignment& a : run.assignments) out.push_back(a.stored.text);
  return out;
}

std::string shortest(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  EXPECT_EQ(ec, std::errc());
  return std::string(buf, end);
}

scenarios::Scenario scenario_of(const Campaign& c, const PlannedRun& run) {
  scenarios::YamlNode tree = scenarios::load_scenario_tree(c.base);
  apply_assignments(tree, run.assignments);
  return scenarios::scenario_from_tree(tree);
}

// ---- size and order ------------------------------------------------------------------------------

const std::string kGridZip =
    "grid:\n"
    "  amets.rho_max: [0.2, 0.3]\n"
    "  amets.threshold: [adaptive, fixed, adaptive]\n"
    "zip:\n"
    "  attacks[0].start: [20, 25]\n"
    "  attacks[0].target: [\"radio:2\", \"radio:3\"]\n"
    "replicates: 2\n";

// The stored text is what the run reads: a quoted scalar's value without its quotes (so that
// "fixed", 'fixed' and fixed are one value), a number in its canonical form, a whole entry as
// flow YAML.
TEST(RunPlan, ATextValueIsTheScalarWithoutItsQuotesAndAnEntryItsFlowYaml) {
  const RunPlan plan = make_plan(load("grid:\n  amets.threshold: [\"fixed\", adaptive, 'fixed']\n"
                                      "  attacks[0]: [{target: \"radio:3\", start: 30, duration: 4}]\n"
                                      "  amets.rho_max: [0.20]\n"));
  ASSERT_EQ(plan.runs.size(), 3u);
  EXPECT_EQ(texts(plan.runs[0]), (std::vector<std::string>{"fixed", "{target: \"radio:3\", start: 30, duration: 4}", "0.2"}));
  EXPECT_EQ(texts(plan.runs[1])[0], "adaptive");
  EXPECT_EQ(texts(plan.runs[2])[0], "fixed");
}

// A value's kind is how the scenario reads it (scenarios::scalar_number, read_number's rules):
// a plain number is a number however it is written, an integer when written as a whole int64;
// anything read_number refuses as not a (finite) number is a text.
TEST(RunPlan, ASweptValueIsStoredAsTheNumberOrTextTheRunReads) {
  const Campaign c = load("grid:\n  attacks[0].end: [34.0, 3.5e1, 36E0, 37.5, 1e2, 34, 007, -0, -0.0, .5, 9223372036854775808,"
                          " \"34\", '35', !!str 36, +5, 1e400, nan, .inf, fixed, [1, 2]]\n");
  using K = SweptValue::Kind;
  const std::vector<SweptValue> expected = {
      {K::real, "34"},    {K::real, "35"},   {K::real, "36"},   {K::real, "37.5"},  {K::real, "100"},
      {K::integer, "34"}, {K::integer, "7"}, {K::integer, "0"}, {K::real, "-0"},    {K::real, "0.5"},
      {K::real, "9223372036854775808"},     {K::text, "34"},   {K::text, "35"},    {K::text, "36"},
      {K::text, "+5"},    {K::text, "1e400"}, {K::text, "nan"}, {K::text, ".inf"}, {K::text, "fixed"},
      {K::text, "[1, 2]"}};
  ASSERT_EQ(c.grid[0].values.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(swept_value(c.grid[0].values[i]), expected[i]) << i;
  // The plan's assignments carry it; a drawn number is written in its shortest form, so a
  // whole draw is an integer (as it always was) and any other a real.
  EXPECT_EQ(make_plan(c).runs[1].assignments[0].stored, expected[1]);
}

TEST(RunPlan, GridTimesZipTimesReplicatesInOrder) {
  const RunPlan plan = make_plan(load(kGridZip));
  EXPECT_EQ(plan.columns, (std::vector<std::string>{"amets.rho_max", "amets.threshold", "attacks[0].start", "attacks[0].target"}));
  EXPECT_EQ(plan.points, 2u * 3u * 2u);
  ASSERT_EQ(plan.runs.size(), 2u * 3u * 2u * 2u);
  // First grid key slowest, zip index fastest among the point's coordinates, seeds within a point.
  EXPECT_EQ(texts(plan.runs[0]), (std::vector<std::string>{"0.2", "adaptive", "20", "radio:2"}));
  EXPECT_EQ(texts(plan.runs[1]), texts(plan.runs[0]));
  EXPECT_EQ(texts(plan.runs[2]), (std::vector<std::string>{"0.2", "adaptive", "25", "radio:3"}));
  EXPECT_EQ(texts(plan.runs[4]), (std::vector<std::string>{"0.2", "fixed", "20", "radio:2"}));
  EXPECT_EQ(texts(plan.runs[12]), (std::vector<std::string>{"0.3", "adaptive", "20", "radio:2"}));
  EXPECT_EQ(texts(plan.runs[23]), (std::vector<std::string>{"0.3", "adaptive", "25", "radio:3"}));
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(plan.runs[i].run_id, i + 1);
    EXPECT_EQ(plan.runs[i].point, i / 2);
    EXPECT_EQ(plan.runs[i].sample, 0u);
    EXPECT_EQ(plan.runs[i].seed, i % 2 + 1);
  }
}

TEST(RunPlan, WithoutAGridThePointsAreTheZipIndices) {
  const RunPlan plan = make_plan(load("zip:\n  attacks[0].end: [31, 32, 34]\n  amets.gamma: [0.1, 0.2, 0.3]\nseeds: [5]\n"));
  EXPECT_EQ(plan.points, 3u);
  ASSERT_EQ(plan.runs.size(), 3u);
  EXPECT_EQ(texts(plan.runs[2]), (std::vector<std::string>{"34", "0.3"}));
  EXPECT_EQ(plan.runs[2].seed, 5u);
}

TEST(RunPlan, WithoutGridOrZipThereIsOnePointPerSeed) {
  const RunPlan plan = make_plan(load("seeds: [3, 9, 11]\n"));
  EXPECT_TRUE(plan.columns.empty());
  EXPECT_EQ(plan.points, 1u);
  ASSERT_EQ(plan.runs.size(), 3u);
  EXPECT_EQ(plan.runs[1].seed, 9u);
  EXPECT_TRUE(plan.runs[1].assignments.empty());
}

TEST(RunPlan, SamplesComeBeforeSeedsWithinAPoint) {
  const RunPlan plan = make_plan(load("grid:\n  amets.rho_max: [0.2, 0.3]\nreplicates: 2\n"
                                      "monte_carlo:\n  runs: 3\n  sample:\n    amets.gamma: {uniform: [0.05, 0.2]}\n"));
  ASSERT_EQ(plan.runs.size(), 2u * 3u * 2u);
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(plan.runs[i].point, i / 6);
    EXPECT_EQ(plan.runs[i].sample, i / 2 % 3);
    EXPECT_EQ(plan.runs[i].seed, i % 2 + 1);
  }
  EXPECT_EQ(texts(plan.runs[0]), texts(plan.runs[1]));  // one draw for both seeds
  EXPECT_NE(texts(plan.runs[0]), texts(plan.runs[2]));
}

TEST(RunPlan, AssignmentsMakeTheRunsScenario) {
  const Campaign c = load(kGridZip);
  const RunPlan plan = make_plan(c);
  const scenarios::Scenario s = scenario_of(c, plan.runs[23]);
  EXPECT_DOUBLE_EQ(s.amets.rho_max, 0.3);
  EXPECT_FALSE(s.amets.fixed_threshold);
  ASSERT_EQ(s.attacks.size(), 1u);
  EXPECT_DOUBLE_EQ(s.attacks[0].start_s, 25.0);
  EXPECT_EQ(s.attacks[0].target, "radio:3");
  EXPECT_EQ(plan.runs[23].assignments[0].key_mark.line, 3);
}

TEST(RunPlan, AFailingValueIsThatRunsErrorPointingIntoTheCampaign) {
  const Campaign c = load("grid:\n  amets.rho_max: [5, 0.2]\n");
  const RunPlan plan = make_plan(c);
  try {
    scenario_of(c, plan.runs[0]);
    FAIL() << "no error";
  } catch (const scenarios::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), "c.yaml:3:19: error: amets.rho_max = 5 is out of range; expected a number in (0, 1]");
  }
  EXPECT_NO_THROW(scenario_of(c, plan.runs[1]));
}

// ---- Monte Carlo ---------------------------------------------------------------------------------

std::string monte_carlo(std::uint32_t runs, const std::string& grid_values, std::uint64_t seed = 7) {
  return "seed: " + std::to_string(seed) + "\ngrid:\n  amets.threshold: " + grid_values +
         "\nmonte_carlo:\n  runs: " + std::to_string(runs) +
         "\n  sample:\n"
         "    attacks[0].start: {uniform: [20, 70]}\n"
         "    amets.gamma: {normal: [0.1, 0.01]}\n"
         "    attacks[0].target: {choice: [\"radio:1\", \"radio:2\", \"radio:3\"]}\n";
}

TEST(RunPlan, ASampleDrawsFromItsOwnNamedStream) {
  const RunPlan plan = make_plan(load(monte_carlo(5, "[adaptive, fixed]")));
  // Point 1, sample 3, one seed: run index 1 * 5 + 3.
  const PlannedRun& run = plan.runs[8];
  ASSERT_EQ(run.point, 1u);
  ASSERT_EQ(run.sample, 3u);
  core::RandomStream draws(7, "campaign/point=1/sample=3");
  const double start = draws.uniform(20, 70);
  const double gamma = draws.normal(0.1, 0.01);
  const std::string target = std::vector<std::string>{"radio:1", "radio:2", "radio:3"}[draws.uniform_index(3)];
  EXPECT_EQ(texts(run), (std::vector<std::string>{"fixed", shortest(start), shortest(gamma), target}));
  // The text reads back to the very number drawn; a drawn number is marked at its key.
  EXPECT_EQ(std::stod(run.assignments[1].value.scalar), start);
  EXPECT_EQ(run.assignments[1].value.mark.line, 8);
  EXPECT_EQ(run.assignments[1].value.mark.column, 5);
}

TEST(RunPlan, ASamplesValuesDoNotDependOnTheNumberOfRuns) {
  const RunPlan few = make_plan(load(monte_carlo(5, "[adaptive, fixed]")));
  const RunPlan many = make_plan(load(monte_carlo(50, "[adaptive, fixed]")));
  ASSERT_EQ(many.runs.size(), 100u);
  for (const PlannedRun& run : few.runs) {
    EXPECT_EQ(texts(run), texts(many.runs[run.point * 50 + run.sample])) << run.point << "/" << run.sample;
  }
}

TEST(RunPlan, ASamplesDrawsDoNotDependOnTheGridSize) {
  const RunPlan small = make_plan(load(monte_carlo(4, "[adaptive]")));
  const RunPlan large = make_plan(load(monte_carlo(4, "[adaptive, fixed, adaptive]")));
  ASSERT_EQ(large.points, 3u);
  for (std::size_t s = 0; s < 4; ++s) {
    const auto a = texts(small.runs[s]), b = texts(large.runs[s]);
    EXPECT_EQ(std::vector<std::string>(a.begin() + 1, a.end()), std::vector<std::string>(b.begin() + 1, b.end()));
  }
  // Point 2 has the same grid value as point 0 but draws its own numbers.
  EXPECT_NE(texts(large.runs[0]), texts(large.runs[8]));
}

TEST(RunPlan, TheCampaignSeedChangesTheDraws) {
  const RunPlan a = make_plan(load(monte_carlo(3, "[adaptive]", 7)));
  const RunPlan b = make_plan(load(monte_carlo(3, "[adaptive]", 8)));
  EXPECT_NE(texts(a.runs[0]), texts(b.runs[0]));
  EXPECT_EQ(texts(a.runs[0]), texts(make_plan(load(monte_carlo(3, "[adaptive]", 7))).runs[0]));
}

TEST(RunPlan, AChoiceKeepsTheCampaignValue) {
  const RunPlan plan = make_plan(load(monte_carlo(20, "[adaptive]")));
  std::set<std::string> seen;
  for (const PlannedRun& run : plan.runs) {
    const scenarios::YamlNode& v = run.assignments[3].value;
    EXPECT_TRUE(v.quoted);
    EXPECT_EQ(v.mark.line, 10);  // the choice's own position in the campaign file
    seen.insert(v.scalar);
  }
  EXPECT_EQ(seen, (std::set<std::string>{"radio:1", "radio:2", "radio:3"}));
}

// ---- shards --------------------------------------------------------------------------------------

TEST(RunPlan, ShardsPartitionThePlan) {
  const RunPlan plan = make_plan(load(kGridZip));
  for (const std::uint32_t count : {1u, 3u, 5u, 48u, 50u}) {
    std::vector<std::uint64_t> ids;
    for (std::uint32_t index = 1; index <= count; ++index) {
      for (const PlannedRun& run : shard_of(plan, index, count)) {
        EXPECT_EQ((run.run_id - 1) % count, index - 1);
        EXPECT_EQ(texts(run), texts(plan.runs[run.run_id - 1]));
        ids.push_back(run.run_id);
      }
    }
    std::sort(ids.begin(), ids.end());
    std::vector<std::uint64_t> all(plan.runs.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i + 1;
    EXPECT_EQ(ids, all) << count << " shards";  // every run once: union = plan, disjoint
  }
}

TEST(RunPlan, AShardIndexOutsideOneToCountIsRefused) {
  const RunPlan plan = make_plan(load(kGridZip));
  EXPECT_THROW(shard_of(plan, 0, 3), std::invalid_argument);
  EXPECT_THROW(shard_of(plan, 4, 3), std::invalid_argument);
  EXPECT_THROW(shard_of(plan, 1, 0), std::invalid_argument);
}

// ---- the shipped campaigns -----------------------------------------------------------------------

std::vector<fs::path> shipped_campaigns() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios/campaigns")) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedCampaigns, EveryShippedCampaignLoadsAndEveryPointsScenarioIsValid) {
  const std::vector<fs::path> files = shipped_campaigns();
  ASSERT_EQ(files.size(), 4u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    const Campaign c = load_campaign(f.string());
    const RunPlan plan = make_plan(c);
    ASSERT_FALSE(plan.runs.empty());
    // Every point's first run, and every run of the first point (all its samples and seeds).
    for (const PlannedRun& run : plan.runs) {
      if (run.point != 0 && (run.sample != 0 || run.seed != c.seeds.front())) continue;
      try {
        scenario_of(c, run);
      } catch (const scenarios::ValidationError& e) {
        ADD_FAILURE() << "run " << run.run_id << ": " << e.what();
      }
    }
  }
}

TEST(ShippedCampaigns, TheirPlansHaveTheDocumentedSizes) {
  const std::string dir = std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/campaigns/";
  const RunPlan duration = make_plan(load_campaign(dir + "paper-attack-duration-threshold.yaml"));
  EXPECT_EQ(duration.points, 10u);
  EXPECT_EQ(duration.runs.size(), 30u);
  const Campaign energy = load_campaign(dir + "energy-limited-monte-carlo.yaml");
  const RunPlan energy_plan = make_plan(energy);
  EXPECT_EQ(energy_plan.runs.size(), 200u);
  // The sampled attack lasts 0.5-6 s, starts in [20, 70) s and targets a follower.
  for (const PlannedRun& run : energy_plan.runs) {
    const scenarios::Scenario s = scenario_of(energy, run);
    ASSERT_EQ(s.attacks.size(), 1u);
    const double length = s.attacks[0].end_s - s.attacks[0].start_s;
    EXPECT_GE(length, 0.5 - 1e-9);
    EXPECT_LT(length, 6.0 + 1e-9);
    EXPECT_GE(s.attacks[0].start_s, 20.0);
    EXPECT_LT(s.attacks[0].start_s, 70.0);
  }
  EXPECT_EQ(make_plan(load_campaign(dir + "realistic-gsmr-bearer-sampling.yaml")).runs.size(), 24u);
  // 7 section 4 cases x 2 information models (docs/paper-reproduction.md).
  EXPECT_EQ(make_plan(load_campaign(dir + "paper-reproduction.yaml")).runs.size(), 14u);
}

}  // namespace
}  // namespace railcosim::campaigns
