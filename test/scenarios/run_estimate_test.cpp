// The run-size estimate and budget (scenarios/run_estimate.h): exact where the run is determined
// by the scenario (timeseries rows, identification traffic), the oversized runs refused
// up front with the estimate and how to shrink it. Real runs: test/scenarios/run_size_check.sh.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "scenarios/run_estimate.h"
#include "scenarios/run_options.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::scenarios {
namespace {

const std::string kPaper = std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/no-attack.yaml";
const RunBudget kDefaultBudget{kDefaultMaxOutputBytes, kDefaultMaxMemoryBytes};

const FileEstimate& file(const RunEstimate& e, const std::string& name) {
  for (const FileEstimate& f : e.files) {
    if (f.name == name) return f;
  }
  throw std::runtime_error("no " + name);
}

std::string budget_error(const Scenario& s, const RunBudget& budget = kDefaultBudget,
                         std::uint64_t slice_rows = kDefaultSliceRows) {
  try {
    check_run_budget(s, estimate_run(s, 1.0, slice_rows), budget);
  } catch (const RunTooLargeError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(RunEstimate, TimeseriesRowsAndIdentificationTicksAreExact) {
  const Scenario s = load_scenario(kPaper, {"simulation.duration=60"});
  const RunEstimate e = estimate_run(s);
  EXPECT_DOUBLE_EQ(e.sampling_instants, 60001);     // h = 1 ms
  EXPECT_DOUBLE_EQ(e.identification_ticks, 1201);   // τ_I = 50 ms
  EXPECT_DOUBLE_EQ(file(e, "timeseries.csv").rows, 601 * 4);  // record_period 0.1 s, 3 followers + leader
  // The real run (60 s) writes 10 930 packet rows and 1 698 event rows.
  EXPECT_GE(file(e, "packets.csv").rows_bound, 10930);
  EXPECT_GE(file(e, "events.csv").rows_bound, 1698);
  EXPECT_EQ(budget_error(s), "(accepted)");
}

TEST(RunEstimate, OnlyTheSelectedFilesAreEstimated) {
  const Scenario s = load_scenario(kPaper, {"simulation.duration=60", "outputs.files=[timeseries]"});
  const RunEstimate e = estimate_run(s);
  ASSERT_EQ(e.files.size(), 1u);
  EXPECT_EQ(e.files[0].name, "timeseries.csv");
  EXPECT_DOUBLE_EQ(e.output_bytes, e.files[0].bytes);
}

TEST(RunEstimate, TheExportsAreEstimatedAndWritingResultsMatRaisesThePeakMemory) {
  const Scenario plain = load_scenario(kPaper, {"simulation.duration=60"});
  const Scenario exports = load_scenario(kPaper, {"simulation.duration=60", "outputs.pcap=true", "outputs.mat=true"});
  const RunEstimate a = estimate_run(plain), b = estimate_run(exports);
  ASSERT_EQ(a.files.size(), 3u);
  ASSERT_EQ(b.files.size(), 5u);
  const FileEstimate& pcap = file(b, "packets.pcap");
  EXPECT_DOUBLE_EQ(pcap.rows, file(b, "packets.csv").rows);  // one record per copy
  EXPECT_DOUBLE_EQ(pcap.bytes, kPcapFileHeaderBytes + pcap.rows * kPcapRecordBytes);
  const FileEstimate& mat = file(b, "results.mat");
  EXPECT_DOUBLE_EQ(mat.rows, file(b, "timeseries.csv").rows + file(b, "packets.csv").rows + file(b, "events.csv").rows);
  EXPECT_GT(b.output_bytes, a.output_bytes + pcap.bytes);
  // The packets columns (8 numbers, 3 text fields) are the largest held while results.mat is
  // written, with the summary's tree (4 trains).
  EXPECT_DOUBLE_EQ(a.fleet_memory_bytes, b.fleet_memory_bytes);
  EXPECT_DOUBLE_EQ(b.memory_bytes, std::max(a.memory_bytes - a.fleet_memory_bytes,
                                            24.0 * 1024 * 1024 + pcap.rows * kMatPacketsRowMemory +
                                                4 * kSummaryTreeBytesPerTrain) +
                                       b.fleet_memory_bytes);
  // Without packets.csv there is no packets variable to hold.
  const Scenario no_packets = load_scenario(kPaper, {"simulation.duration=60", "outputs.mat=true", "outputs.files=[timeseries, events]"});
  EXPECT_DOUBLE_EQ(file(estimate_run(no_packets), "results.mat").rows,
                   file(b, "timeseries.csv").rows + file(b, "events.csv").rows);
}

// kTriggerRate is the broadcast rate of what-if/realistic-gsmr.yaml (scenarios/run_estimate.h):
// the expected broadcasts per follower are within 5 % of a real run's. At the former 18 per s
// they were 25 % below (the scenario now makes 24.5 per s).
TEST(RunEstimate, TheExpectedBroadcastsPerFollowerAreThoseMeasuredOnRealisticGsmr) {
  const Scenario s = load_scenario(std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/what-if/realistic-gsmr.yaml",
                                   {"simulation.duration=59"});  // it diverges at 59.47 s
  Simulation sim(s, s.simulation.seed);
  sim.run(RunOptions{});
  ASSERT_FALSE(sim.summary().diverged);
  double sent = 0.0;
  for (const trains::FollowerSummary& f : sim.summary().followers) sent += static_cast<double>(f.sent);
  const double measured = sent / static_cast<double>(s.followers.size());
  const double expected = estimate_run(s).broadcasts / static_cast<double>(s.followers.size() + 1);  // + the leader
  EXPECT_NEAR(expected / measured, 1.0, 0.05) << expected << " expected, " << measured << " measured";
}

TEST(RunEstimate, ALongRunAtTinyRecordPeriodIsRefusedWithTheEstimateAndHowToShrinkIt) {
  // The issue: a legal 10^5-s run at h = 10^-4 s recording every h would write ~760 GB.
  const Scenario s = load_scenario(kPaper, {"simulation.duration=1e5", "simulation.sampling_period=1e-4",
                                            "outputs.record_period=1e-4"});
  EXPECT_NEAR(file(estimate_run(s), "timeseries.csv").bytes, 760e9, 10e9);
  EXPECT_EQ(budget_error(s),
            kPaper + ": error: the run is too large: its output is estimated at 762 GB (over --max-output-size 4.29 GB), "
                     "most of it timeseries.csv (4e+09 rows, 760 GB); expected a smaller run: a larger "
                     "outputs.record_period, fewer outputs.files, a shorter simulation.duration, a larger "
                     "simulation.sampling_period or detector.period, or raise the limit (--max-output-size, --max-memory)");
}

TEST(RunEstimate, ATinyIdentificationPeriodIsEstimatedRight) {
  // The issue: τ_I = 2 µs, h = 1 µs for 2 s wrote a 306 MB packets.csv (measured: 306 392 599 bytes,
  // peak RSS 157 MB with 1 s slices; 18.8 MB under the default row budget, RunOptions::slice_rows).
  // Measured again on 2026-12-25 with the CSV formatting on a writer thread (outputs/run_streams.h,
  // hand-over batching included): 113 MB and 18.7-18.9 MB (111 MB and 14.3 MB without it).
  const Scenario s = load_scenario(kPaper, {"simulation.duration=2", "simulation.sampling_period=1e-6",
                                            "detector.period=2e-6", "amets.attack_period=1e-6"});
  const RunEstimate e = estimate_run(s);
  EXPECT_GT(file(e, "packets.csv").bytes, 306392599 / 2);
  EXPECT_LT(file(e, "packets.csv").bytes, 306392599 * 2);
  EXPECT_GE(file(e, "packets.csv").bytes_bound, 306392599);
  EXPECT_GT(e.memory_bytes, 18.8e6 / 2);
  EXPECT_LT(e.memory_bytes, 18.8e6 * 2);
  const RunEstimate fixed = estimate_run(s, 1.0, 0);  // every slice 1 s long
  EXPECT_GT(fixed.memory_bytes, 157e6 / 2);
  EXPECT_LT(fixed.memory_bytes, 157e6 * 2);
  // Refused by a 100 MB budget, accepted by the default.
  EXPECT_EQ(budget_error(s), "(accepted)");
  EXPECT_NE(budget_error(s, RunBudget{100'000'000, kDefaultMaxMemoryBytes}).find("most of it packets.csv"), std::string::npos);
}

TEST(RunEstimate, AMemoryBudgetRefusesARunWhoseSliceIsTooLarge) {
  const Scenario s = load_scenario(kPaper, {"simulation.duration=2", "simulation.sampling_period=1e-6",
                                            "detector.period=2e-6", "amets.attack_period=1e-6"});
  // With 1 s slices and no row budget (RunOptions::slice_rows = 0) a slice is 185 MB of rows, and
  // 2^15 packet rows handed to the writer's thread twice (scenarios::kMostHandedPacketRows, 56 B
  // each) 3.7 MB more.
  const std::string e = budget_error(s, RunBudget{kDefaultMaxOutputBytes, 50'000'000}, 0);
  EXPECT_NE(e.find("the run is too large: its memory is estimated at 189 MB (over --max-memory 50 MB)"), std::string::npos) << e;
  // Under the default row budget a slice ends past 2^15 rows: 27.3 MB + the same 3.7 MB, accepted.
  EXPECT_EQ(budget_error(s, RunBudget{kDefaultMaxOutputBytes, 50'000'000}), "(accepted)");
  EXPECT_NE(estimate_run(s).to_text().find("memory ~31 MB"), std::string::npos) << estimate_run(s).to_text();
}

// `platoons` platoons of 10 trains as tools/bench/scale_benchmark writes them (--write-platoons),
// h = 0.1 s, record period 10 s, timeseries.csv only.
Scenario scale_platoons(int platoons, double duration) {
  std::string y = "name: platoons\nsimulation: {duration: " + std::to_string(duration) +
                  ", sampling_period: 0.1, seed: 1}\namets: {attack_period: 0.25}\ndetector: {period: 0.5}\n"
                  "network: {model: ideal}\ncontroller: {estimate_prediction: nominal}\n"
                  "outputs: {record_period: 10, files: [timeseries]}\nplatoons:\n";
  for (int p = 0; p < platoons; ++p) {
    const double lead = 28000.0 * (platoons - 1 - p) + 19000.0;
    y += "  - name: p" + std::to_string(p) + "\n    trains:\n      spacing: 2000\n      leader: {position: " +
         std::to_string(lead) + ", velocity: 80}\n      followers:\n";
    for (int i = 1; i < 10; ++i) y += "        - {position: " + std::to_string(lead - 2000.0 * i) + ", velocity: 80}\n";
  }
  return load_scenario_text(y, "platoons.yaml");
}

// The memory a run holds per train, beyond the slice's rows: measured peak RSS of `railcosim run`
// of the benchmark's platoons for 1 h (timeseries.csv only): 48.4 MiB at 1000 trains and 79.1 MiB
// at 2000 with the report (31 KiB per train: its plots are at their cap of 2 x 64 points), 22.7
// and 28.3 MiB with --no-report (~6 KiB per train: kTrainMemoryBytes).
TEST(RunEstimate, EachTrainAddsItsSimulationRecordAndWithAReportItsPlots) {
  const Scenario s1000 = scale_platoons(100, 3600), s2000 = scale_platoons(200, 3600);
  const double MiB = 1024.0 * 1024.0;
  const RunEstimate with = estimate_run(s1000), without = estimate_run(s1000, 1.0, kDefaultSliceRows, false);
  EXPECT_DOUBLE_EQ(without.fleet_memory_bytes, 1000 * kTrainMemoryBytes);
  // Per train 128 points of 22 numbers, per follower 128 inter-event points of 2 (the caps at
  // 1000 trains).
  EXPECT_EQ(report_series_cap(1000), 64u);
  EXPECT_DOUBLE_EQ(with.fleet_memory_bytes - without.fleet_memory_bytes, 1000 * 128 * 22 * 8.0 + 900 * 128 * 2 * 8.0);
  EXPECT_GT(with.memory_bytes, 48.4 * MiB / 1.5);
  EXPECT_LT(with.memory_bytes, 48.4 * MiB * 1.5);
  EXPECT_GT(without.memory_bytes, 22.7 * MiB / 1.5);
  EXPECT_LT(without.memory_bytes, 22.7 * MiB * 1.5);
  // The growth per train, which the base does not hide: 30.7 MiB per 1000 trains measured with
  // the report, 5.6 without.
  const double growth = estimate_run(s2000).memory_bytes - with.memory_bytes;
  EXPECT_GT(growth, 30.7 * MiB / 1.5);
  EXPECT_LT(growth, 30.7 * MiB * 1.5);
  const double growth_without = estimate_run(s2000, 1.0, kDefaultSliceRows, false).memory_bytes - without.memory_bytes;
  EXPECT_GT(growth_without, 5.6 * MiB / 1.5);
  EXPECT_LT(growth_without, 5.6 * MiB * 1.5);
  // A short run keeps fewer points than the cap: 61 record instants in 600 s, in vectors of 64.
  const RunEstimate short_run = estimate_run(scale_platoons(100, 600));
  EXPECT_DOUBLE_EQ(short_run.fleet_memory_bytes, 1000 * (kTrainMemoryBytes + 64 * 22 * 8.0) + 900 * 128 * 2 * 8.0);
}

// The cells of a network.line layout are held for the whole run (~400-480 B each measured: 406 MB
// of peak RSS at 10^6 cells on the shipped line what-if, 466 MB on a 5-train line; 50 MB at
// 10^5): the estimate counts them, so --max-memory refuses a layout of too many cells.
TEST(RunEstimate, TheCellsOfALineLayoutCountInTheMemory) {
  const std::string what_if = std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/what-if/line-200km-rbc-attack.yaml";
  const std::vector<std::string> short_run = {"simulation.duration=2", "attacks=[]", "network.line.cell_overlap=0"};
  auto with_spacing = [&](const char* spacing) {
    std::vector<std::string> o = short_run;
    o.push_back(std::string("network.line.cell_spacing=") + spacing);
    return load_scenario(what_if, o);
  };
  const Scenario few = with_spacing("4000"), many = with_spacing("0.2");  // 50 and 10^6 cells
  const double MB = 1e6;
  const double growth = estimate_run(many).memory_bytes - estimate_run(few).memory_bytes;
  EXPECT_GT(growth, 406 * MB - 16 * MB);  // the measured peaks less the 50-cell run's
  EXPECT_LT(growth, 466 * MB * 1.5);
  const RunBudget budget{kDefaultMaxOutputBytes, std::uint64_t{256} << 20};
  EXPECT_EQ(budget_error(few, budget), "(accepted)");
  const std::string refused = budget_error(many, budget);
  EXPECT_NE(refused.find("its memory is estimated at 5"), std::string::npos) << refused;
  EXPECT_NE(refused.find("fewer network.line cells (a larger cell_spacing)"), std::string::npos) << refused;
}

TEST(RunEstimate, ByteSizesAcceptSuffixes) {
  EXPECT_EQ(parse_byte_size("4294967296"), 4294967296u);
  EXPECT_EQ(parse_byte_size("500M"), 500u << 20);
  EXPECT_EQ(parse_byte_size("2G"), std::uint64_t{2} << 30);
  EXPECT_EQ(parse_byte_size("2GiB"), std::uint64_t{2} << 30);
  EXPECT_EQ(parse_byte_size("1.5g"), std::uint64_t{3} << 29);
  EXPECT_EQ(parse_byte_size("64kB"), 65536u);
  EXPECT_EQ(parse_byte_size("0"), std::nullopt);
  EXPECT_EQ(parse_byte_size("-1G"), std::nullopt);
  EXPECT_EQ(parse_byte_size("12Q"), std::nullopt);
  EXPECT_EQ(parse_byte_size("G"), std::nullopt);
  EXPECT_EQ(parse_byte_size("1e30"), std::nullopt);
}

}  // namespace
}  // namespace railcosim::scenarios
