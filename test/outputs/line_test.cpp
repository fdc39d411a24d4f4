// Several platoons on one line (issue 12, point 1): the shipped 200 km what-if, shortened; its
// handovers in events.csv; RBC, section and platoon attacks; the RBC handover's interruption
// with one radio; the loader's errors for the platoons language.
#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "outputs/output_writer.h"
#include "scenarios/platoons.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"
#include "scenarios/validation_error.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;
namespace fs = std::filesystem;

const std::string kWhatIf = (fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios/what-if/line-200km-rbc-attack.yaml").string();

// The shipped what-if shortened to 60 s, the RBC attack moved into it. Not shorter under
// AddressSanitizer (1.3 s there): in 30 s a train at 80 m/s covers 2.4 km, less than a 4 km cell,
// so "every train crosses a cell border" no longer holds (the CI's ASan run counted 50 of 80).
std::vector<std::string> shortened(std::vector<std::string> more = {}) {
  std::vector<std::string> o = {"simulation.duration=60", "attacks=[{target: 'rbc:1', start: 20, end: 40}]"};
  o.insert(o.end(), more.begin(), more.end());
  return o;
}

struct Row {
  double t;
  std::string train, event, value, detail;
};

std::vector<Row> events_of(const Simulation& sim) {
  std::ostringstream out;
  write_events_csv(sim, out);
  std::istringstream in(out.str());
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    while (f.size() < 5) f.emplace_back();
    rows.push_back({std::stod(f[0]), f[1], f[2], f[3], f[4]});
  }
  return rows;
}

std::size_t count(const std::vector<Row>& rows, const std::string& event) {
  std::size_t n = 0;
  for (const Row& r : rows) n += r.event == event;
  return n;
}

TEST(LineWhatIf, TwentyPlatoonsShareOneNetworkWithGlobalTrainIds) {
  const Scenario s = load_scenario(kWhatIf, shortened());
  ASSERT_EQ(s.platoons.size(), 20u);
  EXPECT_EQ(total_trains(s), 80u);
  const std::vector<net::NodeId> offsets = platoon_offsets(s);
  EXPECT_EQ(offsets[1], 4u);
  EXPECT_EQ(offsets[19], 76u);
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  EXPECT_EQ(sim.platoons(), 20u);
  EXPECT_FALSE(sim.summary().diverged);
  ASSERT_EQ(sim.summary().followers.size(), 60u);  // 20 leaders are not followers
  std::set<net::NodeId> ids;
  for (const auto& f : sim.summary().followers) ids.insert(f.train);
  EXPECT_EQ(ids.size(), 60u);
  EXPECT_EQ(ids.count(4), 0u);  // platoon 2's leader
  EXPECT_EQ(ids.count(5), 1u);  // its first follower
  EXPECT_EQ(*ids.rbegin(), 79u);
}

// The platoons of one simulation share one model cache (issue 12, point 2): equal followers of
// different platoons step with the same linear part (one set of matrix exponentials for all
// 10^3 platoons of the scale benchmark, not one per platoon: memory and the CPU cache).
TEST(LineWhatIf, EqualFollowersOfDifferentPlatoonsShareOneLinearPart) {
  const Scenario s = load_scenario(kWhatIf, shortened());
  Simulation sim(s, s.simulation.seed);
  ASSERT_GE(sim.platoons(), 2u);
  const Eigen::MatrixXd& first = sim.fleet(0).model(1).system_matrix();
  const Eigen::MatrixXd& other = sim.fleet(sim.platoons() - 1).model(1).system_matrix();
  ASSERT_EQ(first.rows(), other.rows());
  ASSERT_TRUE(first == other);  // equal inputs (the what-if's platoons are alike)...
  EXPECT_EQ(&first, &other);    // ...so one part, built once
}

TEST(LineWhatIf, HandoversAppearInEventsCsvAndTheRbcAttackCutsOffOnlyItsArea) {
  const Scenario s = load_scenario(kWhatIf, shortened());
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  const std::vector<Row> rows = events_of(sim);
  ASSERT_NE(sim.handovers(), nullptr);
  const net::HandoverCounts& h = *sim.handovers();
  // Every train (80 m/s) crosses at least one 4 km cell border in 60 s (4.8 km).
  EXPECT_GE(h.cell, 80u);
  EXPECT_EQ(count(rows, "cell_handover"), h.cell);
  EXPECT_EQ(count(rows, "rbc_handover"), h.rbc);
  EXPECT_GE(h.rbc, 3u);
  // Two radios, announce 2 km (25 s at 80 m/s) > 8.5 s set-up: the only gaps are the cell handovers'.
  EXPECT_EQ(count(rows, "radio_gap"), h.cell);
  for (const Row& r : rows) {
    if (r.event == "radio_gap") {
      EXPECT_EQ(r.value, "0.3");
      EXPECT_EQ(r.detail, "cause=cell_handover");
    }
  }
  // Each RBC handover follows the session set-up with the accepting RBC, 8.5 s or more before.
  std::map<std::string, double> session;
  for (const Row& r : rows) {
    if (r.event == "rbc_session") session[r.train + "/" + r.value] = r.t;
    if (r.event == "rbc_handover") {
      const auto it = session.find(r.train + "/" + r.value);
      ASSERT_NE(it, session.end()) << "train " << r.train;
      EXPECT_GE(r.t - it->second, 8.5 - 1e-9);
    }
  }
  // The attack on RBC 1 (50-100 km): an interruption; only platoons with a train in that area
  // during the attack are cut off (a chain follower behind a cut-off train is cut off too).
  const auto& attacks = sim.attack_rows();
  ASSERT_EQ(attacks.size(), 1u);
  EXPECT_EQ(attacks[0].classification, net::AttackClass::interruption);
  const std::vector<double> x0 = start_positions(s);
  const double start = attacks[0].start.seconds(), end = attacks[0].end.seconds();
  ASSERT_FALSE(attacks[0].cut_off.empty());
  for (net::NodeId i : attacks[0].cut_off) {
    EXPECT_NE(i % 4, 0u) << "a leader is never cut off";
    bool in_area = false;  // some train of i's platoon in [50, 100) km during [start, end)
    for (net::NodeId j = i - i % 4; j < i - i % 4 + 4; ++j) {
      in_area = in_area || (x0[j] + 80.5 * end >= 50000.0 && x0[j] + 79.5 * start < 100000.0);
    }
    EXPECT_TRUE(in_area) << "train " << i;
  }
  // ... and every follower in the area at the attack's start is.
  for (net::NodeId i = 1; i < 80; ++i) {
    const double x = x0[i] + 80.0 * start;
    if (i % 4 != 0 && x > 50100.0 && x < 99900.0) {
      EXPECT_NE(std::find(attacks[0].cut_off.begin(), attacks[0].cut_off.end(), i), attacks[0].cut_off.end()) << i;
    }
  }
}

TEST(LineWhatIf, OneRadioInterruptsForTheSessionSetUpAtEveryRbcBorder) {
  const Scenario s = load_scenario(kWhatIf, shortened({"network.line.radios=1", "attacks=[]"}));
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  const std::vector<Row> rows = events_of(sim);
  const std::size_t handovers = count(rows, "rbc_handover");
  ASSERT_GE(handovers, 3u);
  std::size_t rbc_gaps = 0;
  for (const Row& r : rows) {
    if (r.event == "radio_gap" && r.detail == "cause=rbc_handover") {
      ++rbc_gaps;
      EXPECT_EQ(r.value, "8.5");
    }
  }
  EXPECT_EQ(rbc_gaps, handovers);
  EXPECT_EQ(sim.handovers()->gaps, sim.handovers()->cell + handovers);
}

TEST(LineAttacks, ASectionDeniesEveryCellCoveringItAndAPlatoonEveryRadioOfIt) {
  const Scenario s = load_scenario(
      kWhatIf, shortened({"attacks=[{target: 'section:60000-70000', start: 5, end: 10}, {target: 'platoon:p3', start: 5, end: 10}]"}));
  const std::vector<Interval> in = make_intervals(s);
  std::vector<std::string> names;
  for (const Interval& i : in) names.push_back(net::to_string(i.window.target));
  // Cells of 4 km with 400 m overlap: cell k covers [4000k - 200, 4000k + 4200).
  EXPECT_EQ(names, (std::vector<std::string>{"cell:14", "cell:15", "cell:16", "cell:17", "radio:8", "radio:9",
                                              "radio:10", "radio:11"}));
  for (const Interval& i : in) EXPECT_TRUE(i.target == "section:60000-70000" || i.target == "platoon:p3");
}

std::string error_of(const std::string& yaml) {
  try {
    load_scenario_text(yaml, "bad.yaml");
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}

const char* kTwo = R"(name: two
simulation: {duration: 10, sampling_period: 0.1}
amets: {attack_period: 0.25}
detector: {period: 0.5}
network: {model: ideal, line: {length: 50000, rbc_borders: [25000]}}
platoons:
  - name: a
    trains: {spacing: 2000, leader: {position: 30000, velocity: 80}, followers: [{position: 28000, velocity: 80}]}
  - name: b
    topology: star
    trains: {spacing: 2000, leader: {position: 10000, velocity: 80}, followers: [{position: 8000, velocity: 80}, {position: 6000, velocity: 80}]}
)";

TEST(PlatoonsLanguage, TwoPlatoonsLoadWithTheirOwnTopologyAndTheLineLayout) {
  const Scenario s = load_scenario_text(kTwo, "two.yaml");
  ASSERT_EQ(s.platoons.size(), 2u);
  EXPECT_EQ(s.platoons[1].topology.kind, TopologySpec::Kind::star);
  EXPECT_EQ(total_trains(s), 5u);
  EXPECT_TRUE(s.network.line.enabled);
  const net::GsmrConfig c = make_network_config(s);
  EXPECT_EQ(c.leaders, (std::vector<net::NodeId>{0, 2}));
  EXPECT_EQ(c.rbc_of, (std::vector<std::uint32_t>{1, 1, 0, 0, 0}));
  EXPECT_EQ(line_topology(s).edges(), 1u + 2u);
}

TEST(PlatoonsLanguage, ErrorsNameTheKey) {
  EXPECT_NE(error_of(std::string(kTwo) + "trains: {spacing: 1}\n").find("trains is given with platoons"), std::string::npos);
  std::string dup = kTwo;
  dup.replace(dup.find("name: b"), 7, "name: a");
  EXPECT_NE(error_of(dup).find("platoons[1].name 'a' is used twice"), std::string::npos);
  EXPECT_NE(error_of(std::string(kTwo) + "attacks: [{target: 'section:9-3', start: 1, end: 2}]\n").find("is no line section"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kTwo) + "attacks: [{target: 'platoon:zz', start: 1, end: 2}]\n").find("does not exist"),
            std::string::npos);
}

}  // namespace
}  // namespace railcosim::outputs
