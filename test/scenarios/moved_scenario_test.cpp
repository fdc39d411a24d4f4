// Simulation(Scenario&&) (issue 12, scale: the run keeps the caller's scenario instead of a
// copy) runs bit-identically to Simulation(const Scenario&) and keeps the same scenario.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>

#include "core/record_table.h"
#include "core/row_sink.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::scenarios {
namespace {

namespace fs = std::filesystem;

// Every cell of every drained table row (bits of reals, not text), every packet copy and the
// summary: what two runs must agree on byte for byte.
struct Trace {
  std::ostringstream out;
  struct Sink : core::RowSink {
    std::ostringstream* out = nullptr;
    void row(const core::RecordTable& t, std::size_t r) override {
      *out << t.name();
      for (std::size_t c = 0; c < t.columns().size(); ++c) *out << ' ' << t.at(r, c).integer;
      *out << '\n';
    }
  } sink;
};

std::string run_trace(Simulation& sim) {
  Trace trace;
  trace.sink.out = &trace.out;
  const std::string prefix = sim.fleet_config().table_prefix;
  auto drain = [&] {
    for (const char* t : {"series", "events"}) {
      if (core::RecordTable* table = sim.recorder().find(prefix + t)) table->drain(trace.sink);
    }
    sim.packet_log().drain_resolved([&](const net::CopyRow& c) {
      trace.out << "copy " << c.message_id << ' ' << c.sent_at.ns() << ' ' << c.resolved_at.ns() << ' ' << c.source
                << ' ' << c.destination << ' ' << c.delivered << ' ' << static_cast<int>(c.cause) << ' ' << c.link
                << ' ' << c.attack << '\n';
    });
  };
  RunOptions options;
  sim.run(options, drain);
  drain();
  const trains::FleetSummary& s = sim.summary();
  trace.out << "summary " << s.leader_sent << ' ' << s.identification_sent << ' ' << s.diverged << ' ' << s.end_time
            << ' ' << s.followers.size() << '\n';
  for (const trains::FollowerSummary& f : s.followers) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &f.peak_abs_position_error, sizeof bits);
    trace.out << f.train << ' ' << f.sent << ' ' << f.suppressed << ' ' << f.beta_changes << ' ' << bits << '\n';
  }
  return trace.out.str();
}

TEST(MovedScenario, RunsBitIdenticallyToACopiedOneAndKeepsTheSameScenario) {
  // One fleet with an attack; platoons on a line with handovers and an RBC attack.
  const std::pair<const char*, const char*> cases[] = {{"scenarios/paper/attack-train3.yaml", "simulation.duration=40"},
                                                       {"scenarios/what-if/line-200km-rbc-attack.yaml", "simulation.duration=220"}};
  for (const auto& [rel, duration] : cases) {
    const Scenario loaded = load_scenario((fs::path(RAILCOSIM_SOURCE_DIR) / rel).string(), {duration});
    Simulation copied(loaded, loaded.simulation.seed);
    Scenario given = loaded;
    Simulation moved(std::move(given), loaded.simulation.seed);
    EXPECT_TRUE(moved.scenario() == copied.scenario()) << rel;
    EXPECT_TRUE(moved.scenario().resolved_yaml.empty()) << rel;
    const std::string a = run_trace(copied);
    const std::string b = run_trace(moved);
    EXPECT_GT(a.size(), 10000u) << rel;  // the runs did produce rows
    EXPECT_EQ(a, b) << rel;
  }
}

}  // namespace
}  // namespace railcosim::scenarios
