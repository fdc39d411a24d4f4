// The drain's row budget (RunOptions::slice_rows, scenarios::Simulation::run, SLICES): a run's
// files do not depend on where the slices end, and between two drains the rows held stay within
// the budget plus one sampling period's rows (issue 12, scale: memory bounded however many
// trains run).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/record_table.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;
namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const fs::path kWork = fs::path(RAILCOSIM_BINARY_DIR) / "test-slice-budget";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario scenario(const char* rel, double duration) {
  Scenario s = load_scenario((kSource / "scenarios" / rel).string());
  s.simulation.duration_s = duration;
  return s;
}

// Runs `s` into kWork/name with the given drain settings; returns the folder.
fs::path run_with(const Scenario& s, const std::string& name, double slice_s, std::uint64_t slice_rows) {
  RunOptions o;
  o.out_dir = (kWork / name).string();
  o.force = true;
  o.slice_s = slice_s;
  o.slice_rows = slice_rows;
  run_scenario(s, o);
  return o.out_dir;
}

// Every file of the two folders, byte for byte; summary.json without its wall time (the only
// value that differs between two runs of one scenario).
void expect_same_folders(const fs::path& a, const fs::path& b) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(a)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::vector<std::string> other;
  for (const auto& e : fs::directory_iterator(b)) other.push_back(e.path().filename().string());
  std::sort(other.begin(), other.end());
  ASSERT_EQ(names, other);
  for (const std::string& n : names) {
    SCOPED_TRACE(n);
    if (n == "summary.json") {
      nlohmann::ordered_json x = nlohmann::ordered_json::parse(slurp(a / n));
      nlohmann::ordered_json y = nlohmann::ordered_json::parse(slurp(b / n));
      ASSERT_TRUE(x.contains("wall_time_s"));
      x.erase("wall_time_s");
      y.erase("wall_time_s");
      EXPECT_TRUE(x == y);
    } else {
      EXPECT_TRUE(slurp(a / n) == slurp(b / n));
    }
  }
}

TEST(SliceBudget, ARunsFilesAreByteIdenticalWithATinyRowBudget) {
  // Attacks, a link failure and timeline actions (link-failure-and-gust); 50 trains, an attack
  // that cuts 26 off (fifty-trains); the GSM-R model, whose copies are in flight across drains
  // and dropped on queues and the channel (realistic-gsmr); packets.pcap too, which is written
  // in time order.
  for (const char* rel : {"what-if/link-failure-and-gust.yaml", "what-if/fifty-trains.yaml", "what-if/realistic-gsmr.yaml"}) {
    SCOPED_TRACE(rel);
    Scenario s = scenario(rel, 45);
    s.outputs.pcap = true;
    // slice_rows 1: a drain at every sampling instant; 0: every 1 s only.
    const fs::path fixed = run_with(s, "fixed", 1.0, 0);
    const fs::path tiny = run_with(s, "tiny", 1.0, 1);
    ASSERT_TRUE(fs::exists(fixed / "packets.pcap"));
    expect_same_folders(fixed, tiny);
  }
}

struct Forget : core::RowSink {
  void row(const core::RecordTable&, std::size_t) override {}
};

struct Drains {
  std::vector<core::Time> ends;   // slice_end() at each drain
  std::vector<std::size_t> held;  // rows held then (table rows and packet copies)
  std::size_t most() const { return held.empty() ? 0 : *std::max_element(held.begin(), held.end()); }
};

Drains drain_run(const Scenario& s, double slice_s, std::uint64_t slice_rows) {
  Simulation sim(s, s.simulation.seed);
  RunOptions o;
  o.slice_s = slice_s;
  o.slice_rows = slice_rows;
  Drains d;
  sim.run(o, [&] {
    std::size_t held = sim.packet_log().copies().size();
    Forget forget;
    for (const core::RecordTable& t : sim.recorder().tables()) held += t.rows();
    for (const char* name : {"series", "events"}) {
      if (core::RecordTable* t = sim.recorder().find(name)) t->drain(forget);
    }
    sim.packet_log().drain_resolved([](const net::CopyRow&) {});
    d.ends.push_back(sim.slice_end());
    d.held.push_back(held);
  });
  return d;
}

TEST(SliceBudget, RowsHeldAtADrainAreAtMostTheBudgetPlusOneSamplingPeriods) {
  const Scenario s = scenario("what-if/fifty-trains.yaml", 30);
  const double h = s.simulation.sampling_period_s;
  // The most rows one sampling period makes: a drain after every one.
  const std::size_t one_period = drain_run(s, h, 0).most();
  const Drains fixed = drain_run(s, 1.0, 0);
  const std::uint64_t budget = 200;
  ASSERT_GT(fixed.most(), budget + one_period) << "the scenario must make more rows a second than the test's bound";
  const Drains limited = drain_run(s, 1.0, budget);
  EXPECT_LE(limited.most(), budget + one_period);
  EXPECT_GT(limited.ends.size(), fixed.ends.size());
  // Every drain is at a sampling instant (or the end of the run), and the slices never exceed
  // slice_s.
  const std::int64_t h_ns = core::Time::from_seconds(h).ns();
  core::Time last = core::Time::zero();
  for (const core::Time t : limited.ends) {
    EXPECT_EQ(t.ns() % h_ns, 0) << t.seconds();
    EXPECT_LE((t - last).ns(), core::Time::from_seconds(1.0).ns());
    last = t;
  }
  EXPECT_EQ(limited.ends.back(), core::Time::from_seconds(30));
  // Counted, not timed: the same drains in a second run.
  const Drains again = drain_run(s, 1.0, budget);
  EXPECT_EQ(again.ends, limited.ends);
  EXPECT_EQ(again.held, limited.held);
}

TEST(SliceBudget, WithoutABudgetEverySliceIsSliceS) {
  const Scenario s = scenario("what-if/fifty-trains.yaml", 5);
  const Drains d = drain_run(s, 1.0, 0);
  ASSERT_EQ(d.ends.size(), 5u);
  for (std::size_t i = 0; i < d.ends.size(); ++i) EXPECT_EQ(d.ends[i], core::Time::from_seconds(1.0 + static_cast<double>(i)));
}

}  // namespace
}  // namespace railcosim::outputs
