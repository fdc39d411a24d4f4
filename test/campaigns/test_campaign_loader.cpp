// Campaign files read strictly (campaigns/campaign_loader.h): every refusal with the message a
// user reads, the defaults, and what is left to the runs (a value that fails validation).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "campaigns/campaign_loader.h"
#include "scenarios/sha256.h"
#include "scenarios/validation_error.h"

namespace railcosim::campaigns {
namespace {

namespace fs = std::filesystem;

const std::string kPaper = std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/";
const std::string kBase = kPaper + "attack-train3.yaml";
const std::string kBaseLine = "base: " + kBase + "\n";

// A fresh folder under the system's temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "railcosim-campaign-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Campaign load(const std::string& text) { return load_campaign_text(text, "c.yaml"); }

std::string error_of(const std::string& text, const std::string& file = "c.yaml") {
  try {
    load_campaign_text(text, file);
  } catch (const scenarios::ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

// ---- what a loaded campaign holds ----------------------------------------------------------------

TEST(CampaignLoader, AMinimalCampaignTakesItsDefaults) {
  TempDir dir;
  const std::string file = dir.write("my-campaign.yaml", kBaseLine);
  const Campaign c = load_campaign(file);
  EXPECT_EQ(c.file, file);
  EXPECT_EQ(c.name, "my-campaign");
  EXPECT_EQ(c.description, "");
  EXPECT_EQ(c.base, kBase);
  EXPECT_EQ(c.seed, 1u);
  EXPECT_TRUE(c.grid.empty());
  EXPECT_TRUE(c.zip.empty());
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{1}));  // the base's simulation.seed
  EXPECT_EQ(c.monte_carlo.runs, 0u);
  EXPECT_FALSE(c.keep.any());
  EXPECT_DOUBLE_EQ(c.outcome.negligible_position_m, 1.0);
  EXPECT_DOUBLE_EQ(c.outcome.negligible_velocity_mps, 0.1);
  EXPECT_FALSE(c.outcome.safety_distance_m.has_value());
}

TEST(CampaignLoader, TheDefaultSeedIsTheBaseScenarios) {
  TempDir dir;
  dir.write("base.yaml", "base: " + kBase + "\nsimulation: {seed: 42}\n");
  EXPECT_EQ(load_campaign(dir.write("c.yaml", "base: base.yaml\n")).seeds, (std::vector<std::uint64_t>{42}));
}

TEST(CampaignLoader, TheBaseIsResolvedAgainstTheCampaignFilesFolder) {
  TempDir dir;
  fs::create_directory(fs::path(dir.path()) / "sub");
  dir.write("base.yaml", "base: " + kBase + "\n");
  const Campaign c = load_campaign(dir.write("sub/c.yaml", "base: ../base.yaml\n"));
  EXPECT_EQ(c.base, (fs::path(dir.path()) / "base.yaml").string());
}

TEST(CampaignLoader, EveryKeyIsRead) {
  const Campaign c = load(kBaseLine +
                          "name: n\n"
                          "description: d\n"
                          "seed: 7\n"
                          "grid:\n"
                          "  attacks[0].end: [32, 34]\n"
                          "  amets.threshold: [adaptive, fixed]\n"
                          "zip:\n"
                          "  attacks[0].start: [20, 25]\n"
                          "  amets.gamma: [0.1, 0.2]\n"
                          "seeds: [3, 9, 0]\n"
                          "monte_carlo:\n"
                          "  runs: 10\n"
                          "  sample:\n"
                          "    amets.rho_max: {uniform: [0.2, 0.4]}\n"
                          "    attacks[0].target: {choice: [\"radio:1\", \"radio:2\"]}\n"
                          "    amets.rho_min: {normal: [0.05, 0.01]}\n"
                          "outcome: {negligible_position: 2, negligible_velocity: 0.5, safety_distance: 1500}\n"
                          "keep: [timeseries, report]\n");
  EXPECT_EQ(c.name, "n");
  EXPECT_EQ(c.description, "d");
  EXPECT_EQ(c.seed, 7u);
  ASSERT_EQ(c.grid.size(), 2u);
  EXPECT_EQ(c.grid[0].path, "attacks[0].end");
  EXPECT_EQ(c.grid[0].mark.line, 6);
  EXPECT_EQ(c.grid[0].mark.column, 3);
  ASSERT_EQ(c.grid[0].values.size(), 2u);
  EXPECT_EQ(c.grid[0].values[1].scalar, "34");
  EXPECT_EQ(c.grid[0].values[1].mark.line, 6);
  EXPECT_EQ(c.grid[0].values[1].mark.column, 24);
  EXPECT_EQ(c.grid[1].path, "amets.threshold");
  ASSERT_EQ(c.zip.size(), 2u);
  EXPECT_EQ(c.zip[1].path, "amets.gamma");
  EXPECT_EQ(c.seeds, (std::vector<std::uint64_t>{3, 9, 0}));
  EXPECT_EQ(c.monte_carlo.runs, 10u);
  ASSERT_EQ(c.monte_carlo.sample.size(), 3u);
  EXPECT_EQ(c.monte_carlo.sample[0].distribution.kind, Distribution::Kind::uniform);
  EXPECT_DOUBLE_EQ(c.monte_carlo.sample[0].distribution.a, 0.2);
  EXPECT_DOUBLE_EQ(c.monte_carlo.sample[0].distribution.b, 0.4);
  EXPECT_EQ(c.monte_carlo.sample[1].distribution.kind, Distribution::Kind::choice);
  ASSERT_EQ(c.monte_carlo.sample[1].distribution.choices.size(), 2u);
  EXPECT_EQ(c.monte_carlo.sample[1].distribution.choices[1].scalar, "radio:2");
  EXPECT_EQ(c.monte_carlo.sample[2].distribution.kind, Distribution::Kind::normal);
  EXPECT_DOUBLE_EQ(c.monte_carlo.sample[2].distribution.b, 0.01);
  EXPECT_DOUBLE_EQ(c.outcome.negligible_position_m, 2.0);
  EXPECT_DOUBLE_EQ(c.outcome.negligible_velocity_mps, 0.5);
  EXPECT_DOUBLE_EQ(*c.outcome.safety_distance_m, 1500.0);
  EXPECT_TRUE(c.keep.timeseries);
  EXPECT_FALSE(c.keep.packets);
  EXPECT_FALSE(c.keep.events);
  EXPECT_TRUE(c.keep.report);
}

TEST(CampaignLoader, ReplicatesAreSeedsOneToN) {
  EXPECT_EQ(load(kBaseLine + "replicates: 4\n").seeds, (std::vector<std::uint64_t>{1, 2, 3, 4}));
}

TEST(CampaignLoader, KeepAllKeepsEveryFile) {
  const KeepSpec k = load(kBaseLine + "keep: all\n").keep;
  EXPECT_TRUE(k.timeseries && k.packets && k.events && k.report);
}

TEST(CampaignLoader, KeepAllIsAlsoAListItem) {
  for (const char* keep : {"keep: [all]\n", "keep: [report, all]\n"}) {
    const KeepSpec k = load(kBaseLine + keep).keep;
    EXPECT_TRUE(k.timeseries && k.packets && k.events && k.report) << keep;
  }
}

// ---- refusals ---------------------------------------------------------------------------------

TEST(CampaignLoader, AnUnknownTopLevelKeyIsRefusedWithAHint) {
  EXPECT_EQ(error_of(kBaseLine + "replicate: 3\n"),
            "c.yaml:2:1: error: unknown key 'replicate' at the top level; did you mean 'replicates'?");
  EXPECT_EQ(error_of(kBaseLine + "sweep:\n  amets.rho_max: [0.2]\n"),
            "c.yaml:2:1: error: unknown key 'sweep' at the top level; expected one of: name, description, base, seed, "
            "grid, zip, replicates, seeds, monte_carlo, outcome, keep");
}

TEST(CampaignLoader, AMissingBaseKeyIsRefused) {
  EXPECT_EQ(error_of("replicates: 2\n"),
            "c.yaml:1:1: error: missing required key 'base' at the top level; expected the scenario file every run "
            "starts from, e.g. base: ../paper/attack-train3.yaml");
}

TEST(CampaignLoader, AMissingBaseFileIsRefusedWithWhereItLooked) {
  TempDir dir;
  const std::string file = dir.path() + "/c.yaml";
  EXPECT_EQ(error_of("base: nowhere.yaml\n", file),
            file + ":1:7: error: base file 'nowhere.yaml' does not exist (looked for " + dir.path() +
                "/nowhere.yaml); expected a scenario file (.yaml), relative to the campaign file's folder");
}

TEST(CampaignLoader, ABaseThatIsADirectoryIsRefused) {
  TempDir dir;
  fs::create_directory(fs::path(dir.path()) / "folder");
  const std::string file = dir.path() + "/c.yaml";
  EXPECT_EQ(error_of("base: folder\n", file),
            file + ":1:7: error: base 'folder' is a directory (" + dir.path() +
                "/folder); expected a scenario file (.yaml), relative to the campaign file's folder");
}

TEST(CampaignLoader, AnInvalidBaseScenarioIsRefusedWithItsOwnPosition) {
  TempDir dir;
  const std::string base = dir.write("base.yaml", "base: " + kBase + "\namets: {rho_maxx: 0.2}\n");
  EXPECT_EQ(error_of("base: base.yaml\n", dir.path() + "/c.yaml"),
            base + ":2:9: error: unknown key 'rho_maxx' in amets; did you mean 'rho_max'?");
}

TEST(CampaignLoader, AnUnknownKeyPathInTheGridIsRefusedAtTheKey) {
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  amets.rho_maxx: [0.2, 0.3]\n"),
            "c.yaml:3:3: error: unknown key 'rho_maxx' in amets; did you mean 'rho_max'?");
}

TEST(CampaignLoader, AnIndexPastTheEndInTheGridIsRefusedAtTheKey) {
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  attacks[3].end: [40]\n"),
            "c.yaml:3:3: error: attacks[3] does not exist (attacks has 1 entries); expected an index in [0, 0]");
}

TEST(CampaignLoader, ABadKeyPathSyntaxIsRefusedAtTheKey) {
  EXPECT_EQ(error_of(kBaseLine + "zip:\n  attacks[x].end: [40]\n"),
            "c.yaml:3:3: error: '[x' in the key path 'attacks[x].end' is not a list index; expected [i] with i = 0, 1, 2, ...");
}

TEST(CampaignLoader, AnUnknownSampledKeyPathIsRefusedAtTheKey) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n  sample:\n    amets.gama: {uniform: [0.1, 0.2]}\n"),
            "c.yaml:5:5: error: unknown key 'gama' in amets; did you mean 'gamma'?");
}

TEST(CampaignLoader, AValueThatWouldFailValidationDoesNotFailLoading) {
  // rho_max = 5 is out of (0, 1]: that point's runs fail when they run, the campaign loads.
  const Campaign c = load(kBaseLine + "grid:\n  amets.rho_max: [5, 0.2]\n  attacks[0].target: [\"radio:9\"]\n");
  ASSERT_EQ(c.grid.size(), 2u);
  EXPECT_EQ(c.grid[0].values[0].scalar, "5");
  // A drawn number is no different: a normal draw may leave the range.
  EXPECT_NO_THROW(load(kBaseLine + "monte_carlo:\n  runs: 2\n  sample:\n    amets.gamma: {normal: [-5, 0.1]}\n"));
}

TEST(CampaignLoader, AFailingValueDoesNotHideABadKeyPathAfterIt) {
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  amets.rho_max: [5]\n  amets.gama: [0.1]\n"),
            "c.yaml:4:3: error: unknown key 'gama' in amets; did you mean 'gamma'?");
}

TEST(CampaignLoader, MoreRunsThanThePlanCanNumberAreRefused) {
  EXPECT_EQ(error_of(kBaseLine + "replicates: 2\nmonte_carlo:\n  runs: 1000000\n  sample: {amets.gamma: {uniform: [0.1, 0.2]}}\n"),
            "c.yaml:1:1: error: the campaign has more than 1000000 runs; expected fewer grid values, samples or seeds");
}

TEST(CampaignLoader, ADurationOnTheBasesEndIsRefusedAtTheKey) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n  sample:\n    attacks[0].duration: {uniform: [1, 6]}\n"),
            "c.yaml:5:5: error: attacks[0] gives both end and duration; "
            "expected exactly one of end (s, > start) and duration (s, > 0)");
}

TEST(CampaignLoader, ADurationIsAcceptedAfterTheWholeEntryIsReplaced) {
  const Campaign c = load(kBaseLine +
                          "grid:\n  attacks[0]: [{target: \"radio:3\", start: 30, duration: 4}]\n"
                          "monte_carlo:\n  runs: 3\n  sample:\n    attacks[0].duration: {uniform: [1, 6]}\n");
  EXPECT_EQ(c.monte_carlo.sample.size(), 1u);
}

TEST(CampaignLoader, ZipListsOfDifferentLengthsAreRefusedNamingBoth) {
  EXPECT_EQ(error_of(kBaseLine + "zip:\n  attacks[0].start: [20, 25]\n  attacks[0].end: [40, 45, 50]\n"),
            "c.yaml:4:3: error: zip.attacks[0].end has 3 values but zip.attacks[0].start has 2; "
            "expected zip lists of the same length");
}

TEST(CampaignLoader, ReplicatesTogetherWithSeedsIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "replicates: 3\nseeds: [1, 2]\n"),
            "c.yaml:3:1: error: replicates and seeds are both given; "
            "expected one of them (replicates: N runs seeds 1..N; seeds: [...] names them)");
}

TEST(CampaignLoader, ReplicatesMustBeAtLeastOne) {
  EXPECT_EQ(error_of(kBaseLine + "replicates: 0\n"),
            "c.yaml:2:13: error: replicates = 0 is out of range; expected an integer in [1, 1000000]");
}

TEST(CampaignLoader, SeedsMustBeDistinctNonNegativeIntegers) {
  EXPECT_EQ(error_of(kBaseLine + "seeds: [4, 5, 4]\n"),
            "c.yaml:2:15: error: seeds[2] = 4 repeats seeds[0]; expected distinct seeds");
  EXPECT_EQ(error_of(kBaseLine + "seeds: [-1]\n"),
            "c.yaml:2:9: error: seeds[0] = -1 is out of range; expected an integer in [0, 9223372036854775807]");
  EXPECT_EQ(error_of(kBaseLine + "seeds: []\n"),
            "c.yaml:2:8: error: seeds has no values; expected a non-empty list of distinct integers >= 0");
}

TEST(CampaignLoader, AnEmptyGridListIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  amets.rho_max: []\n"),
            "c.yaml:3:18: error: grid.amets.rho_max has no values; expected a non-empty list of values");
}

TEST(CampaignLoader, AGridValueThatIsNotAListIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  amets.rho_max: 0.2\n"),
            "c.yaml:3:18: error: grid.amets.rho_max is a scalar; expected a list of values, e.g. [32, 34] (one value: [32])");
}

TEST(CampaignLoader, AnUnknownDistributionIsRefusedWithAHint) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n  sample:\n    amets.gamma: {uniformm: [0.1, 0.2]}\n"),
            "c.yaml:5:19: error: unknown key 'uniformm' in monte_carlo.sample.amets.gamma; did you mean 'uniform'?");
}

TEST(CampaignLoader, TwoDistributionsForOneKeyAreRefused) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n  sample:\n    amets.gamma: {uniform: [0.1, 0.2], normal: [0.1, 0.01]}\n"),
            "c.yaml:5:40: error: monte_carlo.sample.amets.gamma names both uniform and normal; "
            "expected exactly one of uniform, choice, normal");
}

TEST(CampaignLoader, AnEmptyUniformIntervalIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n  sample:\n    amets.gamma: {uniform: [0.2, 0.2]}\n"),
            "c.yaml:5:28: error: monte_carlo.sample.amets.gamma.uniform = [0.2, 0.2] is an empty interval; "
            "expected [a, b] with a < b");
}

TEST(CampaignLoader, ANonFiniteUniformBoundIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n  sample:\n    amets.gamma: {uniform: [0.1, .inf]}\n"),
            "c.yaml:5:34: error: monte_carlo.sample.amets.gamma.uniform[1] = .inf is not a finite number; "
            "expected a finite number");
}

TEST(CampaignLoader, ANormalWithoutAPositiveDeviationIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n  sample:\n    amets.gamma: {normal: [0.1, 0]}\n"),
            "c.yaml:5:33: error: monte_carlo.sample.amets.gamma.normal[1] = 0 is out of range; "
            "expected a number > 0 (standard deviation)");
}

TEST(CampaignLoader, AnEmptyChoiceIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n  sample:\n    attacks[0].target: {choice: []}\n"),
            "c.yaml:5:33: error: monte_carlo.sample.attacks[0].target.choice has no values; "
            "expected a non-empty list of values");
}

TEST(CampaignLoader, MonteCarloNeedsRunsAndSamples) {
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 0\n  sample: {amets.gamma: {uniform: [0.1, 0.2]}}\n"),
            "c.yaml:3:9: error: monte_carlo.runs = 0 is out of range; expected an integer in [1, 1000000]");
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 3\n"),
            "c.yaml:3:3: error: missing required key 'sample' in monte_carlo; "
            "expected a mapping of key paths to distributions");
}

TEST(CampaignLoader, AKeyPathInBothGridAndSampleIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  amets.gamma: [0.1, 0.2]\n"
                                 "monte_carlo:\n  runs: 3\n  sample:\n    amets.gamma: {uniform: [0.1, 0.2]}\n"),
            "c.yaml:7:5: error: amets.gamma is already in grid (line 3, column 3); "
            "expected each key path in only one of grid, zip and monte_carlo.sample");
}

TEST(CampaignLoader, AKeyPathInBothGridAndZipIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  amets.gamma: [0.1, 0.2]\nzip:\n  amets.gamma: [0.3]\n"),
            "c.yaml:5:3: error: amets.gamma is already in grid (line 3, column 3); "
            "expected each key path in only one of grid, zip and monte_carlo.sample");
}

TEST(CampaignLoader, AKeyThatWouldReplaceAnEarlierOneIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  attacks[0].end: [32, 34]\n"
                                 "monte_carlo:\n  runs: 3\n  sample:\n"
                                 "    attacks[0]: {choice: [{target: \"radio:1\", start: 30, end: 31}]}\n"),
            "c.yaml:7:5: error: monte_carlo.sample key attacks[0] would replace attacks[0].end (grid, line 3, column 3), "
            "which is applied before it; expected the whole entry first and its keys after it "
            "(order: grid, zip, monte_carlo.sample, each in file order)");
}

// A run's seed is the campaign's (runs.seed, from seeds / replicates): a swept simulation.seed
// was read into the scenario and ignored, every run using the same seed.
TEST(CampaignLoader, SweepingTheSimulationSeedIsRefusedPointingToSeeds) {
  const std::string why = " cannot be swept: a campaign gives each run its seed itself (the runs column seed, from "
                          "seeds or replicates), and the scenario's simulation.seed would be ignored; ";
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  amets.gamma: [0.1]\n  simulation.seed: [1, 2, 3]\n"),
            "c.yaml:4:3: error: grid.simulation.seed" + why +
                "expected the seeds as seeds: [1, 2, 3] (or replicates: 3 for seeds 1..3) in place of it");
  EXPECT_EQ(error_of(kBaseLine + "zip:\n  simulation.seed: [1, 2]\n  amets.gamma: [0.1, 0.2]\n"),
            "c.yaml:3:3: error: zip.simulation.seed" + why +
                "expected the seeds as seeds: [1, 2, 3] (or replicates: 3 for seeds 1..3) in place of it");
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 2\n  sample:\n    simulation.seed: {choice: [4, 5]}\n"),
            "c.yaml:5:5: error: monte_carlo.sample.simulation.seed" + why +
                "expected the seeds as seeds: [1, 2, 3] (or replicates: 3 for seeds 1..3) in place of it");
}

TEST(CampaignLoader, ASweptSimulationSectionThatSetsTheSeedIsRefusedAtTheSeed) {
  const std::string why = " cannot be swept: a campaign gives each run its seed itself (the runs column seed, from "
                          "seeds or replicates), and the scenario's simulation.seed would be ignored; "
                          "expected the section without seed, and the seeds as seeds: [1, 2, 3] (or replicates: 3 for "
                          "seeds 1..3)";
  EXPECT_EQ(error_of(kBaseLine + "grid:\n  simulation: [{duration: 60}, {duration: 60, seed: 2}]\n"),
            "c.yaml:3:47: error: seed in a value of grid.simulation" + why);
  EXPECT_EQ(error_of(kBaseLine + "monte_carlo:\n  runs: 2\n  sample:\n    simulation: {choice: [{seed: 2}]}\n"),
            "c.yaml:5:28: error: seed in a value of monte_carlo.sample.simulation.choice" + why);
  // Without a seed a swept section is fine, and so is the seed of something else.
  EXPECT_NO_THROW(load(kBaseLine + "grid:\n  simulation: [{duration: 60}]\n"));
}

TEST(CampaignLoader, AnUnknownKeepWordIsRefused) {
  EXPECT_EQ(error_of(kBaseLine + "keep: [timeseries, report, packet]\n"),
            "c.yaml:2:28: error: keep[2] = 'packet' is not known; did you mean 'packets'?");
  EXPECT_EQ(error_of(kBaseLine + "keep: report\n"),
            "c.yaml:2:7: error: keep is a scalar; expected a list of: timeseries, packets, events, report (or the word all)");
}

TEST(CampaignLoader, OutcomeThresholdsAreChecked) {
  EXPECT_EQ(error_of(kBaseLine + "outcome: {safety_distance: 0}\n"),
            "c.yaml:2:28: error: outcome.safety_distance = 0 is out of range; expected a number > 0 (m)");
  EXPECT_EQ(error_of(kBaseLine + "outcome: {negligible_position: -1}\n"),
            "c.yaml:2:32: error: outcome.negligible_position = -1 is out of range; expected a number >= 0 (m)");
  EXPECT_EQ(error_of(kBaseLine + "outcome: {safety_distanse: 1}\n"),
            "c.yaml:2:11: error: unknown key 'safety_distanse' in outcome; did you mean 'safety_distance'?");
}

TEST(CampaignLoader, AnEmptyCampaignIsRefused) {
  EXPECT_EQ(error_of(""),
            "c.yaml:1:1: error: the campaign is empty; expected a mapping with at least 'base' (keys: name, description, "
            "base, seed, grid, zip, replicates, seeds, monte_carlo, outcome, keep)");
}

TEST(CampaignLoader, AnUnreadableCampaignFileIsRefused) {
  TempDir dir;
  const std::string file = dir.path() + "/absent.yaml";
  try {
    load_campaign(file);
    FAIL() << "no error";
  } catch (const scenarios::ValidationError& e) {
    EXPECT_EQ(std::string(e.what()), file + ":1:1: error: cannot read the file; expected a readable campaign file (.yaml)");
  }
}

// ---- the campaign's hash -------------------------------------------------------------------------

TEST(CampaignLoader, TheHashCoversTheCampaignFileAndTheBaseChain) {
  TempDir dir;
  const std::string base = dir.write("base.yaml", "base: " + kBase + "\namets: {rho_max: 0.3}\n");
  const std::string file = dir.write("c.yaml", "base: base.yaml\nreplicates: 2\n");
  const Campaign c = load_campaign(file);
  EXPECT_EQ(c.sha256, scenarios::sha256_hex(read_bytes(file) + read_bytes(kPaper + "no-attack.yaml") +
                                            read_bytes(kBase) + read_bytes(base)));

  dir.write("c.yaml", "base: base.yaml\nreplicates: 3\n");
  const std::string campaign_changed = load_campaign(file).sha256;
  EXPECT_NE(campaign_changed, c.sha256);

  dir.write("c.yaml", "base: base.yaml\nreplicates: 2\n");
  EXPECT_EQ(load_campaign(file).sha256, c.sha256);
  dir.write("base.yaml", "base: " + kBase + "\namets: {rho_max: 0.25}\n");
  const std::string base_changed = load_campaign(file).sha256;
  EXPECT_NE(base_changed, c.sha256);
  EXPECT_NE(base_changed, campaign_changed);
}

}  // namespace
}  // namespace railcosim::campaigns
