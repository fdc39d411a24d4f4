// Condition (31) with several platoons: each platoon's followers against its own bound
// (ε − σ)/((ε + Λ)ϑ), ϑ its own amets.attack_period. make_run_record judged the largest attempt
// count of all followers against the first platoon's ϑ: a platoon with a longer ϑ (a lower
// bound) could violate its own bound with no warning, and one with a shorter ϑ was warned against
// another platoon's bound.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "outputs/run.h"
#include "outputs/run_record.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;

// Platoon a: leader 0, follower 1, ϑ = 0.05 s (bound 0.0467/0.05 = 0.933 per s). Platoon b:
// leader 2, followers 3 and 4, ϑ = 0.4 s (bound 0.117 per s). Train 3's radio is denied for 4 s
// of 20: it makes one attempt per 0.4 s, 10 in all, 0.5 per s, within a's bound, not b's.
const char* kTwo = R"(name: two-c31
simulation: {duration: 20, sampling_period: 0.05}
amets: {attack_period: 0.05}
detector: {period: 0.5}
outputs: {record_period: 0.5}
network: {model: ideal}
attacks:
  - {target: 'radio:3', start: 5, end: 9}
platoons:
  - name: a
    trains: {spacing: 2000, leader: {position: 30000, velocity: 80}, followers: [{position: 28000, velocity: 80.5}]}
  - name: b
    topology: star
    amets: {attack_period: 0.4}
    trains: {spacing: 2000, leader: {position: 10000, velocity: 80}, followers: [{position: 8000, velocity: 80.5}, {position: 6000, velocity: 79.5}]}
)";

RunRecord record_of(const std::vector<std::string>& overrides = {}) {
  const Scenario s = load_scenario_text(kTwo, "two.yaml", overrides);
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  return make_run_record(sim, std::nullopt, {});
}

const Warning* warning(const RunRecord& r, const std::string& code) {
  for (const Warning& w : r.warnings) {
    if (w.code == code) return &w;
  }
  return nullptr;
}

constexpr double kShare = (0.25 - 0.005) / (0.25 + 5.0);  // (ε − σ)/(ε + Λ), the paper's lmi

TEST(PlatoonCondition31, OnlyTheSecondPlatoonViolatesItsOwnBoundAndIsNamed) {
  const RunRecord r = record_of();
  ASSERT_EQ(r.platoons.size(), 2u);
  ASSERT_TRUE(r.platoons[0].condition31 && r.platoons[1].condition31);
  const Condition31& a = *r.platoons[0].condition31;
  const Condition31& b = *r.platoons[1].condition31;
  EXPECT_EQ(a.max_attempts, 0u);  // a is not attacked
  EXPECT_DOUBLE_EQ(a.bound_per_s, kShare / 0.05);
  EXPECT_TRUE(a.holds);
  EXPECT_EQ(b.max_attempts, 10u);  // 4 s under attack at ϑ = 0.4 s
  EXPECT_DOUBLE_EQ(b.rate_per_s, 0.5);
  EXPECT_DOUBLE_EQ(b.bound_per_s, kShare / 0.4);
  EXPECT_FALSE(b.holds);
  // 0.5 per s is below a's bound (0.933): judged against it, as before, nothing was said.
  EXPECT_LT(b.rate_per_s, a.bound_per_s);
  // The aggregate is the violating platoon's.
  EXPECT_EQ(r.condition31.max_attempts, 10u);
  EXPECT_DOUBLE_EQ(r.condition31.bound_per_s, b.bound_per_s);
  EXPECT_FALSE(r.condition31.holds);
  const Warning* w = warning(r, "condition31_violated");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->message,
            "Condition (31) is violated in platoon 'b': 10 attempts under attack (0.5 per s) exceed its bound of 0.1167 per "
            "s, so Theorem 1 does not guarantee tracking in it.");
}

// The other way round: the attacked platoon b has the short ϑ (0.05 s), the first platoon the
// long one (0.4 s). Train 3's radio denied for 0.3 s of 20 (β = 1 until it is heard again): 9
// attempts, 0.45 per s, within b's own bound (0.933 per s) but not within a's (0.117): the old
// check warned.
TEST(PlatoonCondition31, APlatoonIsNotJudgedAgainstAnotherPlatoonsBound) {
  const RunRecord r = record_of({"amets.attack_period=0.4", "platoons[1].amets.attack_period=0.05",
                                 "attacks=[{target: 'radio:3', start: 5, end: 5.3}]"});
  ASSERT_TRUE(r.platoons[0].condition31 && r.platoons[1].condition31);
  const Condition31& a = *r.platoons[0].condition31;
  const Condition31& b = *r.platoons[1].condition31;
  EXPECT_DOUBLE_EQ(a.bound_per_s, kShare / 0.4);
  EXPECT_DOUBLE_EQ(b.bound_per_s, kShare / 0.05);
  EXPECT_EQ(b.max_attempts, 9u);
  EXPECT_GT(b.rate_per_s, a.bound_per_s);  // what the old check compared
  EXPECT_TRUE(b.holds);
  EXPECT_TRUE(a.holds);
  EXPECT_TRUE(r.condition31.holds);
  EXPECT_EQ(warning(r, "condition31_violated"), nullptr);
}

TEST(PlatoonCondition31, EveryViolatingPlatoonIsNamed) {
  // Both attacked long enough to exceed their own bounds: train 1 for 10 s at ϑ = 0.05.
  const RunRecord r = record_of({"attacks=[{target: 'radio:3', start: 5, end: 9}, {target: 'radio:1', start: 5, end: 15}]"});
  ASSERT_TRUE(r.platoons[0].condition31 && r.platoons[1].condition31);
  EXPECT_FALSE(r.platoons[0].condition31->holds);
  EXPECT_FALSE(r.platoons[1].condition31->holds);
  const Warning* w = warning(r, "condition31_violated");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->message.rfind("Condition (31) is violated in 2 of 2 platoons, each against its own bound (attempts under "
                             "attack, their rate > the bound): 'a' ",
                             0),
            0u)
      << w->message;
  EXPECT_NE(w->message.find(" per s), 'b' 10 attempts (0.5 > 0.1167 per s), so Theorem 1 does not guarantee tracking in them."),
            std::string::npos)
      << w->message;
  // The aggregate: the platoon whose rate is the larger share of its bound.
  const Condition31& a = *r.platoons[0].condition31;
  const Condition31& b = *r.platoons[1].condition31;
  const Condition31& worst = a.rate_per_s / a.bound_per_s >= b.rate_per_s / b.bound_per_s ? a : b;
  EXPECT_EQ(r.condition31.max_attempts, worst.max_attempts);
  EXPECT_EQ(r.condition31.bound_per_s, worst.bound_per_s);
}

TEST(PlatoonCondition31, EachPlatoonsConditionIsWrittenAndReadBackStrictly) {
  const RunRecord r = record_of();
  const nlohmann::ordered_json j = to_json(r);
  ASSERT_TRUE(j.at("platoons").at(1).contains("condition31"));
  EXPECT_EQ(j.at("platoons").at(1).at("condition31").dump(),
            R"({"max_attempts":10,"rate_per_s":0.5,"bound_per_s":0.11666666666666665,"holds":false})");
  const RunRecord back = run_record_from_json(nlohmann::json::parse(j.dump()));
  ASSERT_EQ(back.platoons.size(), 2u);
  ASSERT_TRUE(back.platoons[1].condition31);
  EXPECT_EQ(back.platoons[1].condition31->max_attempts, 10u);
  EXPECT_FALSE(back.platoons[1].condition31->holds);
  EXPECT_EQ(to_json(back).dump(), j.dump());
  // `change` applied to platoons[1].condition31 of the file.
  auto error_of = [&](auto change) {
    nlohmann::json bad = nlohmann::json::parse(j.dump());
    change(bad["platoons"][1]["condition31"]);
    try {
      run_record_from_json(bad);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  EXPECT_EQ(error_of([](nlohmann::json& c) { c = 5; }), "summary.json: 'platoons[1].condition31' is not an object");
  EXPECT_EQ(error_of([](nlohmann::json& c) { c["holds"] = "no"; }),
            "summary.json: 'platoons[1].condition31.holds' is not true or false");
  EXPECT_EQ(error_of([](nlohmann::json& c) { c["max_attempts"] = -1; }),
            "summary.json: 'platoons[1].condition31.max_attempts' is not a non-negative integer");
  EXPECT_EQ(error_of([](nlohmann::json& c) { c.erase("bound_per_s"); }),
            "summary.json: 'platoons[1].condition31.bound_per_s' is missing");
  // A folder written before it existed: no per-platoon condition, the aggregate only.
  nlohmann::json old = nlohmann::json::parse(j.dump());
  for (auto& p : old["platoons"]) p.erase("condition31");
  const RunRecord older = run_record_from_json(old);
  EXPECT_FALSE(older.platoons[1].condition31);
  EXPECT_FALSE(older.condition31.holds);
  EXPECT_FALSE(to_json(older).at("platoons").at(1).contains("condition31"));
}

TEST(PlatoonCondition31, TheReportHasARowPerPlatoon) {
  const Scenario s = load_scenario_text(kTwo, "two.yaml");
  RunOptions o;
  o.out_dir = (std::filesystem::path(RAILCOSIM_BINARY_DIR) / "test-platoon-condition31" / "report").string();
  o.force = true;
  run_scenario(s, o);
  std::ifstream in(std::filesystem::path(o.out_dir) / "report.md");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string md = text.str();
  EXPECT_NE(md.find("Furthest from its bound (platoon 'b'): 10 attempts, i.e. 0.5 per second against 0.1167 per second: "
                    "violated."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| a | 0–1 | 0 | 0 | 0.9333 | yes |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | 2–4 | 10 | 0.5 | 0.1167 | no |"), std::string::npos) << md;
}

// One platoon (no `platoons`): the record's condition (31) and its warning are as they were.
TEST(PlatoonCondition31, WithoutPlatoonsTheConditionAndItsWarningAreUnchanged) {
  const Scenario s = load_scenario(std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/attack-train3.yaml",
                                   {"simulation.duration=20", "attacks=[{target: 'radio:3', start: 5, end: 9}]"});
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  const RunRecord r = make_run_record(sim, std::nullopt, {});
  EXPECT_TRUE(r.platoons.empty());
  EXPECT_FALSE(to_json(r).contains("platoons"));
  std::uint64_t attempts = 0;
  for (const TrainNumbers& t : r.trains) attempts = std::max(attempts, t.attempts_under_attack);
  EXPECT_EQ(r.condition31.max_attempts, attempts);
  EXPECT_DOUBLE_EQ(r.condition31.bound_per_s, kShare / s.amets.attack_period_s);
  ASSERT_FALSE(r.condition31.holds);  // 4 s of 20 under attack: 20 % > 4.67 %
  const Warning* w = warning(r, "condition31_violated");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->message.rfind("Condition (31) is violated: " + std::to_string(attempts) + " attempts under attack (", 0), 0u)
      << w->message;
}

}  // namespace
}  // namespace railcosim::outputs
