// Golden traces (STYLE.md item 11): every scenarios/paper/*.yaml is run with its own seed and the
// SHA-256 of its timeseries.csv, packets.csv and events.csv is compared with
// test/outputs/golden/paper-hashes.txt. Any change of behaviour shows up here. So do summary.json,
// report.md and report.html (whose plots are drawn on two threads) of `railcosim run` (a run
// folder), with what differs between runs or machines set to fixed values first: the wall time,
// the version, the scenario's path, and the gains' verification (CSDP's margins depend on the
// BLAS the machine has).
//
// REGENERATE after an intended change:
//   RAILCOSIM_UPDATE_GOLDEN=1 ./build/<dir>/test/test_outputs --gtest_filter='GoldenTraces.*'
// then commit test/outputs/golden/paper-hashes.txt and explain in the commit message which behaviour
// changed and why (see test/outputs/golden/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "outputs/output_writer.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/sha256.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;

namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const fs::path kGolden = kSource / "test/outputs/golden/paper-hashes.txt";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// "<scenario stem> <file> <sha256>" for every paper scenario, sorted.
std::vector<std::string> current_hashes() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kSource / "scenarios/paper")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::string> lines;
  for (const fs::path& f : files) {
    const Scenario s = load_scenario(f.string());
    Simulation sim(s, s.simulation.seed);
    sim.run(RunOptions{});
    std::ostringstream ts, pk, ev;
    write_timeseries_csv(sim, ts);
    write_packets_csv(sim, pk);
    write_events_csv(sim, ev);
    const std::string stem = f.stem().string();
    lines.push_back(stem + " timeseries.csv " + sha256_hex(ts.str()));
    lines.push_back(stem + " packets.csv " + sha256_hex(pk.str()));
    lines.push_back(stem + " events.csv " + sha256_hex(ev.str()));
    const fs::path dir = fs::path(RAILCOSIM_BINARY_DIR) / "test-golden" / stem;
    RunOptions options;
    options.out_dir = dir.string();
    options.force = true;
    RunHooks hooks;
    hooks.before_commit = [&](const std::string&, RunRecord& r) {
      r.wall_time_s = 0.0;
      r.provenance.railcosim_version = "golden";
      r.provenance.scenario = "scenarios/paper/" + f.filename().string();
      r.gains.verification.reset();
    };
    run_scenario(s, options, hooks);
    lines.push_back(stem + " summary.json " + sha256_hex(slurp(dir / "summary.json")));
    lines.push_back(stem + " report.md " + sha256_hex(slurp(dir / "report.md")));
    lines.push_back(stem + " report.html " + sha256_hex(slurp(dir / "report.html")));  // its plots too
  }
  return lines;
}

std::vector<std::string> stored_hashes() {
  std::ifstream in(kGolden);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

TEST(GoldenTraces, EveryPaperScenarioReproducesItsStoredOutputHashes) {
  const std::vector<std::string> now = current_hashes();
  const char* update = std::getenv("RAILCOSIM_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream out(kGolden, std::ios::trunc);
    out << "# SHA-256 of the CSV outputs, summary.json, report.md and report.html of every scenarios/paper/*.yaml\n"
           "# (test/outputs/golden_test.cpp).\n"
           "# Regenerate: RAILCOSIM_UPDATE_GOLDEN=1 test_outputs --gtest_filter='GoldenTraces.*'; explain the\n"
           "# behaviour change in the commit message.\n";
    for (const std::string& line : now) out << line << '\n';
    GTEST_SKIP() << "rewrote " << kGolden;
  }
  const std::vector<std::string> stored = stored_hashes();
  ASSERT_FALSE(stored.empty()) << kGolden << " is missing; regenerate it (see the top of this file)";
  EXPECT_EQ(now, stored) << "a paper scenario's output changed. If intended, regenerate " << kGolden
                         << " with RAILCOSIM_UPDATE_GOLDEN=1 and explain the change in the commit";
}

}  // namespace
}  // namespace railcosim::outputs
