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

#include "net/line_layout.h"
#include "outputs/output_writer.h"
#include "scenarios/network_elements.h"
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

std::string error_with(const std::string& yaml, const std::vector<std::string>& overrides) {
  try {
    load_scenario_text(yaml, "bad.yaml", overrides);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "";
}
std::string error_of(const std::string& yaml) { return error_with(yaml, {}); }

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

// network.line checked at validation (docs/scenarios.md "network.line"): what the run needs from
// the layout is refused by the loader (railcosim validate / run: exit 2, nothing written), not by
// the run (exit 1).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// One platoon on explicit cells with a gap [10000, 12000), two RBCs.
const char* kGap = R"(name: gap
simulation: {duration: 10, sampling_period: 0.1}
amets: {attack_period: 0.25}
detector: {period: 0.5}
network: {model: gsmr, line: {cells: [[12000, 20000], [0, 10000]], rbc_borders: [11000]}}
trains:
  spacing: 1000
  leader: {position: 14000, velocity: 80}
  followers:
    - {position: 13000, velocity: 80}
    - {position: 12000, velocity: 80}
)";

TEST(LineValidation, AStartPositionNoCellCoversIsRefusedAtThatTrainWithItsIdAndTheCoveredRange) {
  EXPECT_NO_THROW(make_network_config(load_scenario_text(kTwo, "two.yaml")));
  EXPECT_NO_THROW(make_network_config(load_scenario_text(kGap, "gap.yaml")));
  // Past the line's end: platoon b's second follower is global train 4.
  EXPECT_EQ(error_of(replaced(kTwo, "position: 6000", "position: 60000")),
            "bad.yaml:11:125: error: platoons[1].trains.followers[1].position 60000 m of train 4 is covered by no cell "
            "of network.line; expected every train to start inside the cells, [0, 50000) m (network.line.length, "
            "cell_overlap)");
  // Before 0.
  EXPECT_NE(error_of(replaced(kTwo, "position: 6000", "position: -1")).find("position -1 m of train 4 is covered by no cell"),
            std::string::npos);
  // A line too short for platoon a's leader (train 0).
  EXPECT_EQ(error_of(replaced(kTwo, "length: 50000", "length: 29000")),
            "bad.yaml:8:48: error: platoons[0].trains.leader.position 30000 m of train 0 (the leader) is covered by no "
            "cell of network.line; expected every train to start inside the cells, [0, 29000) m (network.line.length, "
            "cell_overlap)");
  // In the gap between explicit cells, a single-platoon scenario.
  EXPECT_EQ(error_of(replaced(kGap, "position: 12000", "position: 11000")),
            "bad.yaml:11:18: error: trains.followers[1].position 11000 m of train 2 is covered by no cell of "
            "network.line; expected every train to start inside the cells, [0, 10000), [12000, 20000) m "
            "(network.line.cells)");
  // The end of a cell is not in it (cells are [from, to)); an overlap extends the coverage.
  EXPECT_NE(error_of(replaced(kGap, "position: 12000", "position: 10000")).find("train 2 is covered by no cell"),
            std::string::npos);
  EXPECT_NE(error_with(kTwo, {"platoons[1].trains.followers[1].position=50100"}).find("of train 4 is covered by no cell"),
            std::string::npos);
  EXPECT_EQ(error_with(kTwo, {"platoons[1].trains.followers[1].position=50100", "network.line.cell_overlap=400"}), "");
}

TEST(LineValidation, ASectionTargetMustMeetTheCellsHaveFiniteEndsAndALine) {
  EXPECT_EQ(error_of(std::string(kTwo) + "attacks: [{target: 'section:60000-70000', start: 1, end: 2}]\n"),
            "bad.yaml:12:20: error: attacks[0].target 'section:60000-70000' covers no cell of network.line; expected a "
            "stretch that meets the cells, [0, 50000) m");
  // The gap between explicit cells is no cell; a metre of cell 1 is.
  EXPECT_NE(error_of(std::string(kGap) + "attacks: [{target: 'section:10000-12000', start: 1, end: 2}]\n")
                .find("'section:10000-12000' covers no cell of network.line"),
            std::string::npos);
  const Scenario ok = load_scenario_text(std::string(kGap) + "attacks: [{target: 'section:9999-12000', start: 1, end: 2}]\n", "ok.yaml");
  ASSERT_EQ(make_intervals(ok).size(), 1u);
  EXPECT_EQ(net::to_string(make_intervals(ok)[0].window.target), "cell:1");
  // Timeline targets too.
  EXPECT_NE(error_of(std::string(kGap) + "timeline: [{at: 1, action: attack_start, target: 'section:-500-0'}]\n")
                .find("timeline[0].target 'section:-500-0' covers no cell of network.line"),
            std::string::npos);
  // Non-finite numbers are refused, as everywhere in a scenario.
  for (const char* t : {"section:1e3-inf", "section:nan-5", "section:-inf-5"}) {
    EXPECT_NE(error_of(std::string(kTwo) + "attacks: [{target: '" + t + "', start: 1, end: 2}]\n").find("is no line section"),
              std::string::npos)
        << t;
  }
  // gsmr without network.line has RBCs but no line: refused as under model: ideal.
  std::string no_line = replaced(kGap, "network: {model: gsmr, line: {cells: [[12000, 20000], [0, 10000]], rbc_borders: [11000]}}",
                                 "network: {model: gsmr}");
  EXPECT_NO_THROW(load_scenario_text(no_line, "no_line.yaml"));
  EXPECT_NE(error_of(no_line + "attacks: [{target: 'section:0-100', start: 1, end: 2}]\n")
                .find("'section:0-100' is no line section of this scenario"),
            std::string::npos);
}

TEST(LineValidation, RbcBordersMayBeEmptyForOneRbcAndMustLieInsideTheLine) {
  const Scenario one = load_scenario_text(replaced(kTwo, "rbc_borders: [25000]", "rbc_borders: []"), "one.yaml");
  EXPECT_TRUE(one.network.line.rbc_borders_m.empty());
  EXPECT_EQ(make_network_config(one).rbc_count, 1u);
  EXPECT_EQ(make_network_config(one).rbc_of, (std::vector<std::uint32_t>{0, 0, 0, 0, 0}));
  EXPECT_EQ(error_of(replaced(kTwo, "rbc_borders: [25000]", "rbc_borders: [50000, 60000, 70000]")),
            "bad.yaml:5:61: error: network.line.rbc_borders[0] = 50000 m is outside the line; expected a border inside "
            "the line, in (0, length) = (0, 50000) m");
  EXPECT_NE(error_of(replaced(kTwo, "rbc_borders: [25000]", "rbc_borders: [0]")).find("rbc_borders[0] = 0 m is outside the line"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kTwo, "rbc_borders: [25000]", "rbc_borders: [25000, 51000]"))
                .find("rbc_borders[1] = 51000 m is outside the line"),
            std::string::npos);
  // Explicit cells: inside their extent.
  EXPECT_NE(error_of(replaced(kGap, "rbc_borders: [11000]", "rbc_borders: [25000]"))
                .find("expected a border inside the line, in (0, 20000) m, from the first cell's start to the last cell's end"),
            std::string::npos);
}

TEST(LineValidation, TheCellCountIsBoundedBeforeAnyCellIsBuilt) {
  const std::vector<std::string> huge = {"network.line.cell_spacing=10", "network.line.length=1e8"};
  EXPECT_EQ(error_with(kTwo, huge),
            "--set 'network.line.length=1e8': error: network.line.length / cell_spacing gives 1e+07 cells (1e+08 m / 10 "
            "m); expected 1 to 1000000 cells: a larger cell_spacing or a shorter length");
  // A length that rounds to no cell at all (it was `railcosim: failed: line: need 1 to 1000000
  // cells`, exit 1, no position).
  EXPECT_NE(error_with(kTwo, {"network.line.length=1e-320", "network.line.cell_spacing=1e6"})
                .find("--set 'network.line.length=1e-320': error: network.line.length / cell_spacing gives 0 cells"),
            std::string::npos);
  // A spacing so small that the count overflows any integer (validate died of std::bad_alloc).
  EXPECT_NE(error_with(kTwo, {"network.line.cell_spacing=1e-300"}).find("gives 5e+304 cells"), std::string::npos);
  // At the bound: accepted, its cells named.
  const Scenario at = load_scenario_text(kTwo, "at.yaml", {"network.line.cell_spacing=0.0625", "network.line.length=62500"});
  EXPECT_EQ(line_cell_count(at.network.line), 1'000'000u);
  EXPECT_NE(error_with(kTwo, {"network.line.cell_spacing=0.0625", "network.line.length=62500.0625"}).find("gives 1e+06 cells"),
            std::string::npos);  // 1 000 001
  EXPECT_EQ(net::LineLayout::regular_cells(62500.0, 0.0625, 0.0).size(), 1'000'000u);
  EXPECT_THROW(net::LineLayout::regular_cells(62500.0625, 0.0625, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace railcosim::outputs
