// The run as a value: outputs::RunRecord, summary.json made from it, provenance, warnings, the
// streamed files (same bytes however the run is sliced, tables bounded to one slice) and the
// report rendered from the record (the same page `railcosim report DIR` makes from the files).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "outputs/output_writer.h"
#include "outputs/report.h"
#include "outputs/run.h"
#include "outputs/run_record.h"
#include "outputs/run_streams.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;

namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const fs::path kWork = fs::path(RAILCOSIM_BINARY_DIR) / "test-run-record";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario scenario(const char* rel, double duration = 0.0) {
  Scenario s = load_scenario((kSource / "scenarios" / rel).string());
  if (duration > 0) s.simulation.duration_s = duration;
  return s;
}

RunRecord run_into(const Scenario& s, const std::string& name, RunOptions options = {}) {
  options.out_dir = (kWork / name).string();
  options.force = true;
  return run_scenario(s, options);
}

std::vector<std::string> keys(const nlohmann::ordered_json& j) {
  std::vector<std::string> out;
  for (const auto& [k, v] : j.items()) out.push_back(k);
  return out;
}

TEST(RunRecord, SummaryJsonKeepsEveryOldKeyInItsOrderWithTheNewOnesBesideTheirKin) {
  const RunRecord r = run_into(scenario("paper/attack-train3.yaml", 20), "keys");
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(slurp(fs::path(r.out_dir) / "summary.json"));
  EXPECT_EQ(keys(j), (std::vector<std::string>{
                         "scenario", "scenario_name", "scenario_description", "scenario_sha256", "seed",
                         "railcosim_version", "wall_time_s", "duration_s", "sampling_period_s", "record_period_s",
                         "network", "network_summary", "diverged", "diverged_at_s", "divergence_limit_m", "trains",
                         "attacks", "timeline", "condition31", "outcome", "leader", "link_drops", "packets", "gains",
                         "warnings", "command_line", "files"}));
  EXPECT_EQ(keys(j["gains"]), (std::vector<std::string>{"L", "K", "synthesized", "gains_accepted",
                                                         "data_conditions_hold", "verification"}));
  EXPECT_EQ(j["outcome"], "completed");
  EXPECT_EQ(j["files"], (nlohmann::ordered_json{"timeseries.csv", "packets.csv", "events.csv", "scenario.yaml",
                                                 "report.html", "report.md", "summary.json"}));
  EXPECT_EQ(j["packets"]["balanced"], true);
  EXPECT_EQ(j["gains"]["K"], (nlohmann::ordered_json{5.0, 5.6}));  // scenarios/paper/no-attack.yaml
  EXPECT_EQ(j["gains"]["synthesized"], false);
  EXPECT_TRUE(j["gains"]["gains_accepted"].is_null());
  // The record returned is the one written.
  EXPECT_EQ(to_json(r).dump(), [&] { auto k = j; return k.dump(); }());
}

TEST(RunRecord, ReadingSummaryJsonBackGivesTheSameRecord) {
  const RunRecord r = run_into(scenario("what-if/realistic-gsmr.yaml", 60), "roundtrip");
  const nlohmann::json j = nlohmann::json::parse(slurp(fs::path(r.out_dir) / "summary.json"));
  EXPECT_EQ(to_json(run_record_from_json(j)).dump(), to_json(r).dump());
}

// summary.json is streamed (write_summary_json: JsonStreamWriter), never held whole; its bytes are
// those of the whole document's dump, and the packets section keeps the sorted key order it
// always had (it was first written from an nlohmann::json tree).
TEST(RunRecord, SummaryJsonIsStreamedWithTheBytesOfTheWholeDocument) {
  const RunRecord r = run_into(scenario("paper/attack-train3.yaml", 20), "streamed");
  const std::string text = slurp(fs::path(r.out_dir) / "summary.json");
  EXPECT_EQ(text, to_json(r).dump(2) + "\n");
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  ASSERT_FALSE(j["attacks"].empty());
  const std::vector<std::string> sorted{"balanced", "by_cause",      "by_kind", "by_link",  "by_sender",
                                        "identity", "latency_error", "totals",  "violation"};
  EXPECT_EQ(keys(j["packets"]), sorted);
  EXPECT_EQ(keys(j["packets"]["by_sender"][0]),
            (std::vector<std::string>{"broadcasts", "copies", "delivered", "dropped", "in_flight", "kind", "latency_s",
                                      "samples", "suppressed", "train"}));
  EXPECT_EQ(keys(j["packets"]["totals"]["latency_s"]), (std::vector<std::string>{"count", "max", "mean", "p50", "p90", "p99"}));
  ASSERT_TRUE(r.packets.has_value());
  EXPECT_EQ(j["packets"]["by_sender"].size(), r.packets->by_sender.size());
  EXPECT_EQ(j["packets"]["totals"]["copies"].get<std::uint64_t>(), r.packets->totals.copies);
}

TEST(RunRecord, ATimelineAndAGainsCheckReadBackAreTheSame) {
  const RunRecord r = run_into(scenario("what-if/link-failure-and-gust.yaml", 50), "roundtrip-timeline");
  ASSERT_EQ(r.timeline.size(), 3u);
  ASSERT_TRUE(r.gains.verification.has_value());
  const nlohmann::json j = nlohmann::json::parse(slurp(fs::path(r.out_dir) / "summary.json"));
  const RunRecord back = run_record_from_json(j);
  EXPECT_EQ(to_json(back).dump(), to_json(r).dump());
  EXPECT_EQ(back.provenance.scenario_description, r.provenance.scenario_description);
  EXPECT_EQ(back.network_summary, r.network_summary);
  ASSERT_EQ(back.timeline.size(), 3u);
  EXPECT_EQ(back.timeline[1].at_s, 41.0);
  EXPECT_EQ(back.timeline[1].detail, "train 3, 30000 N for 4 s");
  ASSERT_TRUE(back.gains.verification.has_value());
  EXPECT_EQ(back.gains.verification->checks.size(), r.gains.verification->checks.size());
  EXPECT_EQ(back.gains.verification->summary, r.gains.verification->summary);
}

TEST(RunRecord, AMarginThatIsNotFiniteIsWrittenAsNullAndReadBackAsNaN) {
  RunRecord r;
  r.duration_s = 10.0;  // as every run has (read back, a zero period is damage)
  r.sampling_period_s = 0.001;
  r.record_period_s = 0.1;
  r.gains.verification = GainsVerification{false, true, "REJECTED: ...",
                                           {{"(29) per mode", false, -std::numeric_limits<double>::infinity()},
                                            {"A - BK", true, std::numeric_limits<double>::quiet_NaN()},
                                            {"(31) attack-rate bound", true, 1.5}}};
  const nlohmann::ordered_json j = to_json(r);
  const nlohmann::ordered_json& checks = j["gains"]["verification"]["checks"];
  EXPECT_TRUE(checks[0]["margin"].is_null());
  EXPECT_TRUE(checks[1]["margin"].is_null());
  EXPECT_EQ(checks[2]["margin"], 1.5);
  const RunRecord back = run_record_from_json(nlohmann::json::parse(j.dump()));
  ASSERT_TRUE(back.gains.verification.has_value());
  EXPECT_TRUE(std::isnan(back.gains.verification->checks[0].margin));
  EXPECT_EQ(back.gains.verification->checks[2].margin, 1.5);
  EXPECT_EQ(to_json(back).dump(), j.dump());
}

// The keys every run has written since run folders carry their marker, with `keys` over them.
nlohmann::json with_required(const nlohmann::json& keys) {
  nlohmann::json j = {{"scenario", "s.yaml"}, {"seed", 1},        {"railcosim_version", "v"}, {"duration_s", 1.0},
                      {"sampling_period_s", 0.1}, {"network", "ideal"}, {"diverged", false}, {"trains", nlohmann::json::array()},
                      {"leader", nlohmann::json::object()}, {"attacks", nlohmann::json::array()},
                      {"condition31", nlohmann::json::object()}, {"gains", nlohmann::json::object()},
                      {"warnings", nlohmann::json::array()}, {"files", nlohmann::json::array()}};
  for (const auto& [key, value] : keys.items()) j[key] = value;
  return j;
}

TEST(RunRecord, AFolderWrittenBeforeTheNewKeysReadsWithTheirDefaults) {
  const RunRecord r = run_record_from_json(with_required({{"scenario_name", "old"}, {"gains", {{"L", {2, 2}}}}}));
  EXPECT_EQ(r.provenance.scenario_description, "");
  EXPECT_EQ(r.network_summary, "");
  EXPECT_TRUE(r.timeline.empty());
  EXPECT_FALSE(r.gains.verification.has_value());
  EXPECT_FALSE(run_record_from_json(with_required({{"gains", {{"verification", nullptr}}}})).gains.verification);
}

std::string error_reading(const nlohmann::json& j) {
  try {
    run_record_from_json(j);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

// The error reading a complete file with `keys` over it.
std::string error_reading_over(const nlohmann::json& keys) { return error_reading(with_required(keys)); }

TEST(RunRecord, AWrongTypeInSummaryJsonIsAnErrorNamingTheKey) {
  EXPECT_EQ(error_reading_over({{"trains", {{{"id", 1}, {"samples", "many"}}}}}),
            "summary.json: 'trains[0].samples' is not a non-negative integer");
  EXPECT_EQ(error_reading_over({{"scenario_description", 3}}), "summary.json: 'scenario_description' is not a string");
  EXPECT_EQ(error_reading_over({{"network_summary", {1}}}), "summary.json: 'network_summary' is not a string");
  EXPECT_EQ(error_reading_over({{"timeline", "none"}}), "summary.json: 'timeline' is not an array");
  EXPECT_EQ(error_reading_over({{"timeline", {7}}}), "summary.json: 'timeline[0]' is not an object");
  EXPECT_EQ(error_reading_over({{"timeline", {{{"t_s", "31"}}}}}), "summary.json: 'timeline[0].t_s' is not a number");
  EXPECT_EQ(error_reading_over({{"timeline", {{{"t_s", 31}, {"action", "gust"}, {"detail", false}}}}}),
            "summary.json: 'timeline[0].detail' is not a string");
  EXPECT_EQ(error_reading_over({{"gains", {{"verification", "yes"}}}}),
            "summary.json: 'gains.verification' is not an object or null");
  EXPECT_EQ(error_reading_over({{"gains", {{"verification", {{"gains_accepted", 1}}}}}}),
            "summary.json: 'gains.verification.gains_accepted' is not true or false");
  EXPECT_EQ(error_reading_over({{"gains", {{"verification", {{"checks", {{"name", "x"}}}}}}}}),
            "summary.json: 'gains.verification.checks' is not an array");
  EXPECT_EQ(error_reading_over({{"gains", {{"verification", {{"checks", {{{"name", "x"}, {"margin", "big"}}}}}}}}}),
            "summary.json: 'gains.verification.checks[0].margin' is not a number");
  // These read as their defaults before and the report showed "L = []ᵀ", "- ``: ", "- s simulated".
  EXPECT_EQ(error_reading_over({{"gains", "K"}}), "summary.json: 'gains' is not an object");
  EXPECT_EQ(error_reading_over({{"platoons", {{{"name", "a"}, {"gains", "K"}}}}}), "summary.json: 'platoons[0].gains' is not an object");
  EXPECT_EQ(error_reading_over({{"leader", {1, 2}}}), "summary.json: 'leader' is not an object");
  EXPECT_EQ(error_reading_over({{"condition31", 5}}), "summary.json: 'condition31' is not an object");
  EXPECT_EQ(error_reading_over({{"warnings", {1, 2}}}), "summary.json: 'warnings[0]' is not an object");
  EXPECT_EQ(error_reading_over({{"warnings", {{{"message", "m"}}}}}), "summary.json: 'warnings[0].code' is not a warning's code");
  EXPECT_EQ(error_reading_over({{"duration_s", nullptr}}), "summary.json: 'duration_s' is not a number of seconds >= 0");
  EXPECT_EQ(error_reading_over({{"record_period_s", -0.1}}), "summary.json: 'record_period_s' is not a number of seconds >= 0");
  EXPECT_EQ(error_reading_over({{"sampling_period_s", 1e308 * 10.0}}),
            "summary.json: 'sampling_period_s' is not a number of seconds >= 0");
}

// A key every run writes, missing, is damage: the report showed the default as a fact (no
// attack, no warning, 0 followers) with exit 0. Keys added later (timeline, packets, ...) are not.
TEST(RunRecord, AKeyEveryRunWritesIsRequired) {
  EXPECT_EQ(error_reading(with_required({})), "(no error)");
  for (const char* key : {"scenario", "seed", "railcosim_version", "duration_s", "sampling_period_s", "network",
                          "diverged", "trains", "leader", "attacks", "condition31", "gains", "warnings", "files"}) {
    nlohmann::json j = with_required({});
    j.erase(key);
    EXPECT_EQ(error_reading(j), std::string("summary.json: '") + key + "' is missing");
  }
  EXPECT_EQ(error_reading(with_required({{"trains", {{{"samples", 3}}}}})), "summary.json: 'trains[0].id' is missing");
  const RunRecord r = run_into(scenario("paper/attack-train3.yaml", 5), "required-keys");
  nlohmann::json written = nlohmann::json::parse(slurp(fs::path(r.out_dir) / "summary.json"));
  EXPECT_EQ(error_reading(written), "(no error)");
  written.erase("warnings");
  EXPECT_EQ(error_reading(written), "summary.json: 'warnings' is missing");
}

// An attack that starts at the run's last instant cuts train 3 off for no time of the run: no
// detection can be owed. It was counted as a missed detection (campaigns: severe). One that
// starts a sampling period earlier and is not detected by then is still missed.
TEST(RunRecord, ACutOffStartingAtTheLastInstantIsNeitherDetectedNorMissed) {
  const auto run_with_attack_at = [](double start, const std::string& name) {
    const std::string text = "base: " + (kSource / "scenarios/paper/attack-train3.yaml").string() +
                             "\nsimulation: {duration: 10}\nattacks:\n  - {target: \"radio:3\", start: " +
                             std::to_string(start) + ", end: 20}\n";
    RunOptions o;
    o.write_report = false;
    return run_into(load_scenario_text(text, (kWork / (name + ".yaml")).string()), name, o);
  };
  const RunRecord at_end = run_with_attack_at(10.0, "attack-at-end");
  ASSERT_EQ(at_end.attacks.size(), 1u);
  EXPECT_EQ(at_end.attacks[0].cut_off, std::vector<std::uint32_t>{3});
  EXPECT_EQ(at_end.trains[2].detector.missed_detections, 0u);
  EXPECT_TRUE(at_end.trains[2].detector.detection_delays_s.empty());
  const RunRecord before_end = run_with_attack_at(9.999, "attack-before-end");
  EXPECT_EQ(before_end.trains[2].detector.missed_detections, 1u);
}

// What is accepted reads back from its own summary.json (fuzz_run_folder's invariant: a file
// without record_period_s reads as 0 and writes 0, which a first version of the check above refused).
TEST(RunRecord, ARecordReadFromAFileWithoutItsPeriodsReadsBackFromItsOwnJson) {
  const RunRecord r = run_record_from_json(with_required({{"scenario_name", "old"}}));  // no record_period_s
  EXPECT_EQ(r.record_period_s, 0.0);
  EXPECT_EQ(to_json(run_record_from_json(nlohmann::json::parse(to_json(r).dump()))).dump(), to_json(r).dump());
}

// The packets section is read into numbers: what the report's tables show must be there with its
// type, named by its path; the rest keeps its default (older files).
TEST(RunRecord, ADamagedPacketsSectionIsAnErrorNamingTheKey) {
  const RunRecord r = run_into(scenario("paper/attack-train3.yaml", 5), "packets-read");
  const nlohmann::json good = nlohmann::json::parse(slurp(fs::path(r.out_dir) / "summary.json"));
  auto error_after = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j["packets"]);
    return error_reading(j);
  };
  EXPECT_EQ(error_after([](nlohmann::json&) {}), "(no error)");
  EXPECT_EQ(error_after([](nlohmann::json& p) { p.erase("totals"); }), "summary.json: 'packets.totals' is missing");
  EXPECT_EQ(error_after([](nlohmann::json& p) { p = 3; }), "summary.json: 'packets' is not an object");
  EXPECT_EQ(error_after([](nlohmann::json& p) { p["by_sender"] = 3; }), "summary.json: 'packets.by_sender' is not an array");
  EXPECT_EQ(error_after([](nlohmann::json& p) { p["by_sender"][1]["latency_s"].erase("p90"); }),
            "summary.json: 'packets.by_sender[1].latency_s.p90' is missing");
  EXPECT_EQ(error_after([](nlohmann::json& p) { p["by_link"][0]["dropped"]["queue"] = -1; }),
            "summary.json: 'packets.by_link[0].dropped.queue' is not a non-negative integer");
  // A count beyond uint64 reads as a double: damaged, not converted (undefined behaviour).
  EXPECT_EQ(error_after([](nlohmann::json& p) { p["by_sender"][0]["broadcasts"] = 8.02e63; }),
            "summary.json: 'packets.by_sender[0].broadcasts' is not a non-negative integer");
  EXPECT_EQ(error_after([](nlohmann::json& p) { p["violation"] = 1; }),
            "summary.json: 'packets.violation' is not a string or null");
  // A train id beyond 32 bits would wrap to 0 and show as the leader.
  EXPECT_EQ(error_after([](nlohmann::json& p) { p["by_sender"][3]["train"] = 4294967296u; }),
            "summary.json: 'packets.by_sender[3].train' is not an integer up to 4294967295");
  // What no table shows may be missing: a kind's counts.
  EXPECT_EQ(error_after([](nlohmann::json& p) { p["by_kind"][0].erase("copies"); p["by_kind"][1].erase("latency_s"); }),
            "(no error)");
  // Keys the tables do not show may be missing.
  const RunRecord old = run_record_from_json([&] {
    nlohmann::json j = good;
    j["packets"]["totals"].erase("samples");
    j["packets"].erase("by_kind");
    return j;
  }());
  ASSERT_TRUE(old.packets.has_value());
  EXPECT_EQ(old.packets->totals.samples, 0u);
  EXPECT_TRUE(old.packets->by_kind.empty());
  EXPECT_EQ(old.packets->totals.copies, r.packets->totals.copies);
}

TEST(Provenance, TheVersionIsTheBuildsGitDescriptionNotAFixedString) {
  const std::string v = railcosim_version();
  EXPECT_FALSE(v.empty());
  if (fs::exists(kSource / ".git")) {
    EXPECT_NE(v, "0.1.0") << "the source tree is a git checkout: git describe names the commit";
  }
}

TEST(Provenance, TheCommandLineSeedAndScenarioHashAreRecorded) {
  RunOptions o;
  o.command_line = {"railcosim", "run", "x.yaml", "--seed", "7"};
  Scenario s = scenario("paper/no-attack.yaml", 2);
  s.simulation.seed = 7;  // what --seed 7 does (the override simulation.seed=7)
  const RunRecord r = run_into(s, "provenance", o);
  const nlohmann::json j = nlohmann::json::parse(slurp(fs::path(r.out_dir) / "summary.json"));
  EXPECT_EQ(j["command_line"], nlohmann::json(o.command_line));
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["scenario_sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(j["railcosim_version"], railcosim_version());
}

TEST(Provenance, TheResolvedScenarioIsWrittenAsScenarioYamlWhenKnown) {
  Scenario s = scenario("paper/no-attack.yaml", 2);
  EXPECT_FALSE(s.resolved_yaml.empty());  // the loader fills it
  s.resolved_yaml.clear();                // a Scenario built by hand has none
  const RunRecord without = run_into(s, "no-resolved");
  EXPECT_FALSE(fs::exists(fs::path(without.out_dir) / "scenario.yaml"));
  s.resolved_yaml = "name: no-attack\nsimulation: {duration: 2}\n";
  const RunRecord with = run_into(s, "resolved");
  EXPECT_EQ(slurp(fs::path(with.out_dir) / "scenario.yaml"), s.resolved_yaml);
  EXPECT_NE(std::find(with.files.begin(), with.files.end(), "scenario.yaml"), with.files.end());
}

TEST(Provenance, SynthesisedGainsAreRecordedWithTheirCheck) {
  Scenario s = scenario("paper/no-attack.yaml", 1);
  s.gains.synthesize = true;
  GainCache cache;
  Simulation sim(s, 1, &cache);
  sim.run(RunOptions{});
  const RunRecord r = make_run_record(sim, {}, &cache);
  EXPECT_TRUE(r.gains.synthesized);
  ASSERT_TRUE(r.gains.gains_accepted.has_value());
  EXPECT_TRUE(*r.gains.gains_accepted);
  EXPECT_EQ(r.gains.K, (std::vector<double>{sim.fleet_config().gains.k[0], sim.fleet_config().gains.k[1]}));
  // The synthesis' own check, not a second verification.
  ASSERT_TRUE(r.gains.verification.has_value());
  EXPECT_EQ(r.gains.verification->summary, sim.synthesis()->verification.summary);
  EXPECT_TRUE(r.gains.verification->gains_accepted);
  EXPECT_EQ(cache.verified(), 0u);
}

// `gains: synthesize` searches within the scenario's bounds (lmi.accel_max, lmi.pole_max).
TEST(Provenance, SynthesisedGainsRespectTheScenariosAccelerationBound) {
  Scenario s = scenario("paper/no-attack.yaml", 1);
  s.gains.synthesize = true;
  s.lmi.accel_max_mps2 = 40.0;
  Simulation sim(s, 1);
  const auto& k = sim.fleet_config().gains.k;
  ASSERT_TRUE(sim.synthesis().has_value());
  EXPECT_TRUE(sim.synthesis()->feasible);
  EXPECT_LE(std::abs(k[0]) * sim.synthesis()->options.position_ref + std::abs(k[1]) * sim.synthesis()->options.velocity_ref,
            40.0 * (1 + 1e-9));
  EXPECT_EQ(sim.synthesis()->options, make_synthesis_options(s));
}

// The record of a short run of `rel` (a record's words and gains check do not depend on the length).
RunRecord record_of(const Scenario& s, GainCache* cache = nullptr) {
  Simulation sim(s, 1, cache);
  sim.run(RunOptions{});
  return make_run_record(sim, {}, cache);
}

const GainCheck* check_named(const GainsVerification& v, const std::string& name) {
  for (const GainCheck& c : v.checks) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

TEST(RunRecord, ThePaperAttackRecordHasItsDescriptionNetworkAndTheRejectedGainsCheck) {
  const RunRecord r = record_of(scenario("paper/attack-train3.yaml", 1));
  EXPECT_EQ(r.provenance.scenario_description,
            "Paper section 4, communication interruption attack on train 3 (figs. 8-10, 13)");
  EXPECT_EQ(r.network_summary, "ideal: every copy delivered at once, no loss (attacks still deny elements)");
  EXPECT_TRUE(r.timeline.empty());  // its attack is in `attacks`, not in a timeline
  // As `railcosim gains scenarios/paper/attack-train3.yaml` prints it: REJECTED, (28) fails.
  ASSERT_TRUE(r.gains.verification.has_value());
  const GainsVerification& v = *r.gains.verification;
  EXPECT_FALSE(v.gains_accepted);
  EXPECT_FALSE(v.data_conditions_hold);
  EXPECT_EQ(v.summary.rfind("REJECTED: corrected (29)+(30) not certified", 0), 0u) << v.summary;
  EXPECT_EQ(v.checks.size(), 3u + 5u + 9u);  // data, gain and eigenvalue checks
  EXPECT_EQ(v.checks.front().name, "(27) G*Lbar + Lbar'*G >= lambda_min*I");
  const GainCheck* joint = check_named(v, "(29)+(30) per mode, common P1, P2");
  ASSERT_NE(joint, nullptr);
  EXPECT_FALSE(joint->holds);
  EXPECT_NEAR(joint->margin, -43.467, 0.01);  // for the gains of paper/no-attack.yaml, K = [5.0 5.6]
  const GainCheck* d28 = check_named(v, "(28) mu > 0 (then zeta >= 1 + H2*lmax(F'F)/lmin(mu))");
  ASSERT_NE(d28, nullptr);
  EXPECT_FALSE(d28->holds);
  const GainCheck* closed_loop = check_named(v, "A - BK");
  ASSERT_NE(closed_loop, nullptr);
  EXPECT_TRUE(closed_loop->holds);
  EXPECT_TRUE(std::isnan(closed_loop->margin));  // an eigenvalue check has no margin
  // Informational: not Hurwitz, but it holds.
  const GainCheck* predictor = check_named(v, "open-loop predictor A (cut-off observer without correction)");
  ASSERT_NE(predictor, nullptr);
  EXPECT_TRUE(predictor->holds);
  // Given gains: the synthesis fields stay unknown.
  EXPECT_FALSE(r.gains.gains_accepted.has_value());
}

TEST(RunRecord, EveryTimelineActionIsAnEntryInWords) {
  const RunRecord failure = record_of(scenario("what-if/link-failure-and-gust.yaml", 1));
  ASSERT_EQ(failure.timeline.size(), 3u);
  EXPECT_EQ(failure.timeline[0].at_s, 40.0);
  EXPECT_EQ(failure.timeline[0].action, "link_fail");
  EXPECT_EQ(failure.timeline[0].detail, "relay:2->3");
  EXPECT_EQ(failure.timeline[1].action, "gust");
  EXPECT_EQ(failure.timeline[1].detail, "train 3, 30000 N for 4 s");
  EXPECT_EQ(failure.timeline[2].at_s, 45.0);
  EXPECT_EQ(failure.timeline[2].action, "link_recover");
  EXPECT_EQ(failure.timeline[2].detail, "relay:2->3");
  const RunRecord brake = record_of(scenario("what-if/emergency-brake-under-attack.yaml", 1));
  ASSERT_EQ(brake.timeline.size(), 1u);
  EXPECT_EQ(brake.timeline[0].at_s, 31.0);
  EXPECT_EQ(brake.timeline[0].action, "leader_brake");
  EXPECT_EQ(brake.timeline[0].detail, "to 30 m/s at 0.9 m/s^2");
  EXPECT_EQ(brake.provenance.scenario_description,
            "Leader emergency braking (0.9 m/s^2 to 30 m/s) during the attack on train 3");
}

TEST(RunRecord, TimelineSetsAndAttacksAreEntriesToo) {
  const Scenario s = load_scenario((kSource / "scenarios/paper/no-attack.yaml").string(),
                                   {"simulation.duration=2",
                                    "timeline=[{at: 0.5, action: attack_start, target: \"radio:3\"}, "
                                    "{at: 1, action: set, parameter: amets.rho_max, value: 0.9}, "
                                    "{at: 1.5, action: attack_end, target: \"radio:3\"}]"});
  const RunRecord r = record_of(s);
  ASSERT_EQ(r.timeline.size(), 3u);
  EXPECT_EQ(r.timeline[0].action, "attack_start");
  EXPECT_EQ(r.timeline[0].detail, "radio:3");
  EXPECT_EQ(r.timeline[1].action, "set");
  EXPECT_EQ(r.timeline[1].detail, "amets.rho_max = 0.9");
  EXPECT_EQ(r.timeline[2].at_s, 1.5);
  EXPECT_EQ(r.timeline[2].action, "attack_end");
}

TEST(RunRecord, RunsSharingAGainCacheVerifyTheirGainsOnce) {
  GainCache cache;
  const Scenario s = scenario("paper/attack-train3.yaml", 1);
  const RunRecord first = record_of(s, &cache);
  const RunRecord second = record_of(s, &cache);
  EXPECT_EQ(cache.verified(), 1u);
  ASSERT_TRUE(second.gains.verification.has_value());
  EXPECT_EQ(to_json(second)["gains"].dump(), to_json(first)["gains"].dump());
  Scenario other = s;
  other.gains.k = {0.5, 1.0};
  record_of(other, &cache);
  EXPECT_EQ(cache.verified(), 2u);
}

TEST(RunRecord, AFleetTooLargeToVerifyCheaplyHasNoVerification) {
  Scenario s = scenario("paper/attack-train3.yaml", 0.05);
  const std::size_t n = kMaxFollowersVerified + 1;
  const TrainSpec follower = s.followers.front();
  s.followers.assign(n, follower);
  for (std::size_t i = 0; i < n; ++i) s.followers[i].position_m = static_cast<double>(n - 1 - i) * s.spacing_m;
  s.leader.position_m = static_cast<double>(n) * s.spacing_m;
  GainCache cache;
  const RunRecord r = record_of(s, &cache);
  EXPECT_EQ(r.trains.size(), n);
  EXPECT_FALSE(r.gains.verification.has_value());
  EXPECT_EQ(cache.verified(), 0u);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(RunRecord, AGainsCheckThatThrowsLeavesTheVerificationEmptyAndTheRunFine) {
  // A directed chain (each follower hears only its predecessor): L-bar is not symmetric, which
  // Theorem 1's analysis (and so synthesis::verify) refuses; the run itself is fine.
  Scenario s = scenario("paper/attack-train3.yaml", 1);
  s.topology.kind = TopologySpec::Kind::explicit_adjacency;
  s.topology.adjacency = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}};
  const RunRecord r = record_of(s);
  EXPECT_FALSE(r.gains.verification.has_value());
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(to_json(r)["gains"]["verification"].is_null());
}

TEST(Warnings, ADivergedOverloadedRunThatBreaksCondition31SaysSoButSucceeds) {
  const RunRecord r = run_into(scenario("what-if/realistic-gsmr.yaml"), "warnings");
  std::vector<std::string> codes;
  for (const Warning& w : r.warnings) codes.push_back(w.code);
  EXPECT_EQ(codes, (std::vector<std::string>{"diverged", "condition31_violated", "queue_drops"}));
  const nlohmann::json j = nlohmann::json::parse(slurp(fs::path(r.out_dir) / "summary.json"));
  EXPECT_EQ(j["outcome"], "diverged");
  ASSERT_EQ(j["warnings"].size(), 3u);
  EXPECT_EQ(j["warnings"][0]["message"], "The run diverged at t = 59.47 s: a position error exceeded the divergence limit "
                                         "of 4000 m and the fleet stopped.");
  EXPECT_FALSE(j.contains("non_finite_train"));  // by the limit: summary.json as before
  const std::string html = slurp(fs::path(r.out_dir) / "report.html");
  EXPECT_NE(html.find("id=\"warnings\""), std::string::npos);
  EXPECT_NE(html.find("condition31_violated"), std::string::npos);
  EXPECT_NE(slurp(fs::path(r.out_dir) / "report.md").find("## Warnings"), std::string::npos);
}

TEST(Warnings, ARunThatDivergesAtOnceStillGetsItsSummaryAndReport) {
  // Its min_spacing_m etc. are never measured (null in summary.json): the old report crashed.
  Scenario s = scenario("paper/no-attack.yaml", 5);
  s.leader.position_m += 9000;
  const RunRecord r = run_into(s, "diverged-at-once");
  EXPECT_TRUE(r.diverged());
  EXPECT_EQ(r.diverged_at_s, 0.0);
  EXPECT_TRUE(fs::exists(fs::path(r.out_dir) / "report.html"));
  write_report(r.out_dir);  // and read back from the folder
}

// A gain beyond double range makes train 1's state infinite in the first step. The warning, the
// report and summary.json said "a position error exceeded the divergence limit" (the check
// stops on either); they now say which happened, also in a report read back from the folder.
TEST(Warnings, ARunWhoseStateBecomesNonFiniteSaysSoRatherThanThatItPassedTheLimit) {
  Scenario s = scenario("paper/no-attack.yaml", 1);
  s.gains.k = {1e308, 1e308};
  const RunRecord r = run_into(s, "non-finite");
  ASSERT_TRUE(r.diverged());
  EXPECT_EQ(r.non_finite_train, std::optional<std::uint32_t>(1));
  const std::string sentence = "The run diverged at t = 0.001 s: the state of train 1 became non-finite (NaN or infinite: "
                               "a numerical blow-up) and the fleet stopped";
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_EQ(r.warnings[0].code, "diverged");
  EXPECT_EQ(r.warnings[0].message, sentence + ".");
  const nlohmann::json j = nlohmann::json::parse(slurp(fs::path(r.out_dir) / "summary.json"));
  EXPECT_EQ(j["non_finite_train"], 1);
  EXPECT_EQ(j["warnings"][0]["message"], sentence + ".");
  const std::string report = "**" + sentence + " (the plots end there).**";
  EXPECT_NE(slurp(fs::path(r.out_dir) / "report.md").find(report), std::string::npos);
  fs::remove(fs::path(r.out_dir) / "report.md");
  write_report(r.out_dir);  // from summary.json
  EXPECT_NE(slurp(fs::path(r.out_dir) / "report.md").find(report), std::string::npos);
  EXPECT_EQ(run_record_from_json(j).non_finite_train, std::optional<std::uint32_t>(1));
}

// With platoons the train is named by its global id: platoon b's first follower is train 3.
TEST(Warnings, WithPlatoonsTheNonFiniteTrainIsNamedByItsGlobalId) {
  const Scenario s = load_scenario_text(R"(simulation: {duration: 1}
platoons:
  - name: a
    trains: {spacing: 8000, leader: {position: 100000, velocity: 60}, followers: [{position: 92000, velocity: 60}]}
  - name: b
    gains: {K: [1e308, 1e308], L: [40.5, 27.0]}
    trains: {spacing: 8000, leader: {position: 24000, velocity: 60}, followers: [{position: 16000, velocity: 55}, {position: 8000, velocity: 65}]}
)",
                                        "p.yaml");
  const RunRecord r = record_of(s);
  ASSERT_TRUE(r.diverged());
  EXPECT_EQ(r.non_finite_train, std::optional<std::uint32_t>(3));
  EXPECT_NE(r.warnings[0].message.find("the state of train 3 became non-finite"), std::string::npos);
}

TEST(Warnings, ACleanRunHasNone) {
  EXPECT_TRUE(run_into(scenario("paper/attack-train3.yaml", 20), "clean").warnings.empty());
}

// Platoon a: leader 0, follower 1; platoon b: leader 2, followers 3 and 4. copies_queue[id]: the
// copies of train id's messages and how many were dropped at full queues, recorded as
// make_run_record does: the followers in trains[], every sender in packets.by_sender (split over
// two kinds; the leaders' own numbers are only there), the leaders summed in `leader`.
RunRecord two_platoons(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& copies_queue) {
  RunRecord r;
  r.platoons = {{"a", 0, 1, {}, {}, false, {}}, {"b", 2, 2, {}, {}, false, {}}};
  PacketAccounting p;
  for (std::uint32_t id = 0; id < copies_queue.size(); ++id) {
    const auto [copies, queue] = copies_queue[id];
    SenderCounts half{id, "state_sample", {}};
    half.counts.copies = copies / 2;
    half.counts.dropped.queue = queue / 2;
    SenderCounts rest{id, "identification", {}};
    rest.counts.copies = copies - copies / 2;
    rest.counts.dropped.queue = queue - queue / 2;
    p.by_sender.push_back(half);
    p.by_sender.push_back(rest);
    if (id == 0 || id == 2) {
      r.leader.packets_copies += copies;
      r.leader.packets_dropped.queue += queue;
    } else {
      TrainNumbers t;
      t.id = id;
      t.packets_copies = copies;
      t.packets_dropped.queue = queue;
      r.trains.push_back(t);
    }
  }
  r.packets = p;
  return r;
}

std::vector<std::string> messages(const RunRecord& r) {
  std::vector<std::string> out;
  for (const Warning& w : warnings_of(r)) out.push_back(w.code + ": " + w.message);
  return out;
}

// With platoons each leader is judged on its own copies, under its train id: the leaders were
// judged summed, as "leader" (train 0), so one overloaded leader among fine ones went unnoticed
// and an overloaded second leader was reported as the first at the summed share.
TEST(Warnings, WithPlatoonsEachLeaderIsJudgedOnItsOwnCopies) {
  // Leader 2 lost 70 % of its copies, leader 0 10 %: 40 % summed.
  EXPECT_EQ(messages(two_platoons({{100, 10}, {100, 0}, {100, 70}, {100, 0}, {100, 0}})),
            (std::vector<std::string>{"queue_drops: More than half of the packet copies were dropped at full queues "
                                      "(train 2 (leader of platoon 'b') 70 %): the network is overloaded."}));
  // Leader 2 95 %, leader 0 10 % (52.5 % summed), follower 3 60 %: in train id order.
  EXPECT_EQ(messages(two_platoons({{100, 10}, {100, 0}, {100, 95}, {100, 60}, {100, 0}})),
            (std::vector<std::string>{"queue_drops: More than half of the packet copies were dropped at full queues "
                                      "(train 2 (leader of platoon 'b') 95 %, train 3 60 %): the network is "
                                      "overloaded."}));
  EXPECT_EQ(messages(two_platoons({{100, 60}, {100, 0}, {100, 10}, {100, 0}, {100, 51}})),
            (std::vector<std::string>{"queue_drops: More than half of the packet copies were dropped at full queues "
                                      "(train 0 (leader of platoon 'a') 60 %, train 4 51 %): the network is "
                                      "overloaded."}));
  // Exactly half is not more than half.
  EXPECT_TRUE(messages(two_platoons({{100, 50}, {100, 50}, {100, 50}, {100, 50}, {100, 50}})).empty());
}

TEST(Warnings, WithoutPlatoonsTheLeaderIsTrainZeroAsBefore) {
  RunRecord r = two_platoons({{100, 60}, {100, 0}, {100, 0}, {100, 70}, {100, 0}});
  r.platoons.clear();
  r.leader.packets_copies = 100;  // train 0 alone
  r.leader.packets_dropped.queue = 60;
  EXPECT_EQ(messages(r), (std::vector<std::string>{"queue_drops: More than half of the packet copies were dropped "
                                                   "at full queues (leader 60 %, train 3 70 %): the network is "
                                                   "overloaded."}));
}

// A record without the per-sender numbers (no `packets`) has only the leaders' sum to judge.
TEST(Warnings, WithoutPerSenderNumbersTheLeadersAreJudgedTogether) {
  RunRecord r = two_platoons({{100, 10}, {100, 0}, {100, 95}, {100, 0}, {100, 0}});
  r.packets.reset();
  EXPECT_EQ(messages(r), (std::vector<std::string>{"queue_drops: More than half of the packet copies were dropped "
                                                   "at full queues (the leaders together 52.5 %): the network is "
                                                   "overloaded."}));
}

// In memory (no slices) and streamed in many small slices: the same bytes.
void expect_streamed_equals_in_memory(const char* rel, double slice_s) {
  SCOPED_TRACE(rel);
  const Scenario s = scenario(rel);
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  std::ostringstream ts, pk, ev;
  write_timeseries_csv(sim, ts);
  write_packets_csv(sim, pk);
  write_events_csv(sim, ev);
  RunOptions o;
  o.slice_s = slice_s;
  const RunRecord r = run_into(s, "sliced", o);
  EXPECT_TRUE(slurp(fs::path(r.out_dir) / "timeseries.csv") == ts.str());
  EXPECT_TRUE(slurp(fs::path(r.out_dir) / "packets.csv") == pk.str());
  EXPECT_TRUE(slurp(fs::path(r.out_dir) / "events.csv") == ev.str());
}

TEST(Streaming, FilesStreamedInSmallSlicesAreByteIdenticalToTheInMemoryOnes) {
  // Attacks and failures (attack_start waits for the interval's end), timeline actions.
  expect_streamed_equals_in_memory("what-if/link-failure-and-gust.yaml", 0.013);
  expect_streamed_equals_in_memory("what-if/emergency-brake-under-attack.yaml", 0.5);
  expect_streamed_equals_in_memory("paper/attack-continuous.yaml", 0.001);
}

// One slice with more packet copies than the writer's thread is handed
// (scenarios::kMostHandedPacketRows): τ_I = 2 µs, h = 1 µs, the whole run one slice without a row
// budget. The first 2^15 copies are written after the writer's previous job, the rest on the
// run's thread after them: packets.csv is still the in-memory writer's, byte for byte.
TEST(Streaming, ASliceWithMoreCopiesThanTheWriterIsHandedKeepsPacketsCsvInOrder) {
  const Scenario s = load_scenario((kSource / "scenarios/paper/no-attack.yaml").string(),
                                   {"simulation.duration=0.05", "simulation.sampling_period=1e-6",
                                    "detector.period=2e-6", "amets.attack_period=1e-6"});
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  std::ostringstream ts, pk;
  write_timeseries_csv(sim, ts);
  write_packets_csv(sim, pk);
  const std::string packets = pk.str();
  ASSERT_GT(static_cast<std::uint64_t>(std::count(packets.begin(), packets.end(), '\n')), 2 * kMostHandedPacketRows);
  RunOptions o;
  o.slice_s = 1.0;
  o.slice_rows = 0;
  const RunRecord r = run_into(s, "many-copies", o);
  EXPECT_TRUE(slurp(fs::path(r.out_dir) / "packets.csv") == packets);
  EXPECT_TRUE(slurp(fs::path(r.out_dir) / "timeseries.csv") == ts.str());
}

struct Forget : core::RowSink {
  void row(const core::RecordTable&, std::size_t) override {}
};

TEST(Streaming, BetweenSlicesTheTablesHoldOnlyOneSlicesRows) {
  const Scenario s = scenario("paper/no-attack.yaml", 30);
  Simulation sim(s, 1);
  RunOptions o;
  o.slice_s = 1.0;
  std::size_t most = 0;
  std::uint64_t total = 0;
  core::RecordTable* series = sim.recorder().find("series");
  core::RecordTable* events = sim.recorder().find("events");
  ASSERT_NE(series, nullptr);
  ASSERT_NE(events, nullptr);
  sim.run(o, [&] {
    most = std::max(most, series->rows());
    Forget forget;
    series->drain(forget);
    events->drain(forget);
    total = series->appended();
  });
  // 4 trains every 0.1 s: 40 rows a slice (41 in the first, which holds t = 0 and t = 1).
  EXPECT_LE(most, 44u);
  EXPECT_EQ(total, 4u * 301u);
  EXPECT_EQ(series->rows(), 0u);
}

// Without a report, the streams keep no plots: up to 24 KiB per train at 10^3 trains and more over 1 h.
TEST(Streaming, TheReportsPlotsAreKeptOnlyWhenAReportIsWritten) {
  const Scenario s = scenario("paper/no-attack.yaml", 5);
  for (bool report : {true, false}) {
    Simulation sim(s, 1);
    const fs::path dir = kWork / (report ? "streams-plots" : "streams-no-plots");
    fs::remove_all(dir);
    fs::create_directories(dir);
    RunStreams streams(sim, dir.string(), report);
    sim.run(RunOptions{}, [&streams] { streams.drain(); });
    streams.finish();
    EXPECT_EQ(streams.report_series().series().size(), report ? 4u : 0u);
    EXPECT_EQ(streams.report_series().inter_event().empty(), !report);
    EXPECT_GT(fs::file_size(dir / "timeseries.csv"), 0u);  // the files are written either way
  }
}

TEST(Report, TheReportOfARunEqualsTheReportReadBackFromItsFolder) {
  // A line too: its plots are sized by every train, a leader per platoon, while summary.json's
  // trains[] lists the followers (the read-back report thinned them differently before).
  for (const char* name : {"what-if/link-failure-and-gust.yaml", "what-if/line-200km-rbc-attack.yaml"}) {
    const RunRecord r = run_into(scenario(name), "report-same");
    const std::string html = slurp(fs::path(r.out_dir) / "report.html");
    const std::string md = slurp(fs::path(r.out_dir) / "report.md");
    fs::remove(fs::path(r.out_dir) / "report.html");
    write_report(r.out_dir);
    EXPECT_TRUE(slurp(fs::path(r.out_dir) / "report.html") == html) << name;
    EXPECT_EQ(slurp(fs::path(r.out_dir) / "report.md"), md) << name;
  }
}

TEST(Report, LongSeriesAreThinnedToABoundedNumberOfPoints) {
  ReportSeries series(4);
  core::RecordTable t("series", {{"t", core::ColumnKind::time}, {"train", core::ColumnKind::integer},
                                 {"position_error", core::ColumnKind::real}, {"velocity_error", core::ColumnKind::real},
                                 {"position", core::ColumnKind::real}, {"velocity", core::ColumnKind::real},
                                 {"accel_demand", core::ColumnKind::real}, {"beta", core::ColumnKind::integer},
                                 {"threshold", core::ColumnKind::real}});
  using core::Cell;
  for (int i = 0; i < 100000; ++i) {
    t.append({Cell::of_time(core::milliseconds(i)), Cell::of_int(1), Cell::of_real(i), Cell::of_real(0), Cell::of_real(0),
              Cell::of_real(0), Cell::of_real(0), Cell::of_int(0), Cell::of_real(0)});
    if (t.rows() == 1000) t.drain(series.series_sink());
  }
  const ThinnedSeries& s = series.series().at(1);
  EXPECT_GE(s.t.size(), series.series_cap());
  EXPECT_LT(s.t.size(), 2 * series.series_cap());
  // Evenly spaced, starting at the first point.
  EXPECT_EQ(s.y[0][0], 0.0);
  EXPECT_EQ(s.y[0][1] - s.y[0][0], static_cast<double>(s.stride));
}

}  // namespace
}  // namespace railcosim::outputs
