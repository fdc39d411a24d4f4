// `railcosim report DIR` on a damaged run folder: a `file:line: error:` naming the damage, never a
// crash, and no report written. One test per kind of damage.
#include <gtest/gtest.h>

#include <functional>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "outputs/csv_reader.h"
#include "outputs/report.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;

namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const fs::path kWork = fs::path(RAILCOSIM_BINARY_DIR) / "test-report-damage";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes; }

// A finished run (without its report) of its own for each test: ctest runs tests in parallel
// processes, so they share no folder.
fs::path fresh_run(const std::string& name) {
  Scenario s = load_scenario((kSource / "scenarios/paper/attack-train3.yaml").string());
  s.simulation.duration_s = 20;
  RunOptions o;
  o.out_dir = (kWork / name).string();
  o.force = true;
  o.write_report = false;
  return fs::path(run_scenario(s, o).out_dir);
}

// The error message of write_report(dir); checks it wrote no report.
std::string report_error(const fs::path& dir) {
  std::string message;
  try {
    write_report(dir.string());
  } catch (const std::exception& e) {
    message = e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  return message;
}

std::string line_of(const std::string& text, std::size_t n) {  // 1-based
  std::istringstream in(text);
  std::string l;
  for (std::size_t i = 0; i < n; ++i) std::getline(in, l);
  return l;
}

TEST(ReportOfAFolder, AnUndamagedFolderGetsItsReport) {
  const fs::path dir = fresh_run("ok");
  write_report(dir.string());
  EXPECT_TRUE(fs::exists(dir / "report.html"));
}

TEST(ReportOfAFolder, ATimeseriesTruncatedMidLineIsAnErrorOnItsLastLine) {
  const fs::path dir = fresh_run("truncated");
  const std::string ts = slurp(dir / "timeseries.csv");
  const std::size_t lines = static_cast<std::size_t>(std::count(ts.begin(), ts.end(), '\n'));
  put(dir / "timeseries.csv", ts.substr(0, ts.size() - 7));
  EXPECT_EQ(report_error(dir), (dir / "timeseries.csv").string() + ":" + std::to_string(lines) +
                                   ": error: the file ends inside a line (truncated?): the last line has no line end");
}

TEST(ReportOfAFolder, AShortRowInEventsIsAnErrorOnThatLine) {
  const fs::path dir = fresh_run("short-row");
  std::string ev = slurp(dir / "events.csv");
  const std::size_t third = ev.find('\n', ev.find('\n', ev.find('\n') + 1) + 1);  // end of line 3
  const std::size_t cut = ev.rfind(',', third);
  ev.erase(cut, third - cut);  // line 3 loses its last field
  put(dir / "events.csv", ev);
  EXPECT_EQ(report_error(dir), (dir / "events.csv").string() + ":3: error: the record has 4 field(s), the header has 5");
}

TEST(ReportOfAFolder, AMissingColumnIsAnErrorOnTheHeader) {
  const fs::path dir = fresh_run("missing-column");
  std::string ts = slurp(dir / "timeseries.csv");
  ts.replace(ts.find("velocity_mps"), 12, "speed");
  put(dir / "timeseries.csv", ts);
  EXPECT_EQ(report_error(dir), (dir / "timeseries.csv").string() + ":1: error: missing column 'velocity_mps' in the header");
}

TEST(ReportOfAFolder, ABadNumberIsAnErrorNamingColumnAndText) {
  const fs::path dir = fresh_run("bad-number");
  std::string ts = slurp(dir / "timeseries.csv");
  const std::string second = line_of(ts, 2);
  std::string damaged = second;
  damaged.replace(0, damaged.find(','), "0.0.1");
  ts.replace(ts.find(second), second.size(), damaged);
  put(dir / "timeseries.csv", ts);
  EXPECT_EQ(report_error(dir), (dir / "timeseries.csv").string() + ":2: error: column 't_s': '0.0.1' is not a number");
}

TEST(ReportOfAFolder, RandomBytesInPacketsAreAnErrorNotACrash) {
  const fs::path dir = fresh_run("random-bytes");
  std::string pk = slurp(dir / "packets.csv");
  std::uint32_t x = 99;
  for (std::size_t i = pk.size() / 2; i < pk.size() / 2 + 300; ++i) {
    x = x * 1664525u + 1013904223u;
    pk[i] = static_cast<char>(x >> 24);
  }
  put(dir / "packets.csv", pk);
  const std::string e = report_error(dir);
  EXPECT_EQ(e.rfind((dir / "packets.csv").string() + ":", 0), 0u) << e;
  EXPECT_NE(e.find(": error: "), std::string::npos) << e;
}

TEST(ReportOfAFolder, ABadSummaryJsonIsAnErrorNamingTheFile) {
  const fs::path dir = fresh_run("bad-summary");
  const std::string s = slurp(dir / "summary.json");
  put(dir / "summary.json", s.substr(0, s.size() / 2));
  const std::string e = report_error(dir);
  // FILE:LINE: the line where the JSON parser stopped (the end of the cut file).
  const std::string at = (dir / "summary.json").string() + ":" +
                         std::to_string(1 + std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2), '\n'));
  EXPECT_EQ(e.rfind(at + ": error: not valid JSON", 0), 0u) << e;
}

// Found by fuzz_run_folder in CI: the JSON parser throws out_of_range (not parse_error) for a
// number beyond double; it is a damaged file like any other.
TEST(ReportOfAFolder, ANumberBeyondDoubleInSummaryJsonIsADamagedFile) {
  const fs::path dir = fresh_run("number-overflow");
  std::string s = slurp(dir / "summary.json");
  const std::string key = "\"wall_time_s\": ";
  const std::size_t at = s.find(key);
  ASSERT_NE(at, std::string::npos);
  s.insert(at + key.size(), "0.82754471e57066083, \"x\": ");
  put(dir / "summary.json", s);
  const std::string e = report_error(dir);
  EXPECT_EQ(e.rfind((dir / "summary.json").string() + ": error: not valid JSON", 0), 0u) << e;
}

TEST(ReportOfAFolder, ADamagedPacketsSectionIsAnErrorNamingTheFileNotACrash) {
  const fs::path dir = fresh_run("bad-packets");
  const nlohmann::ordered_json good = nlohmann::ordered_json::parse(slurp(dir / "summary.json"));
  auto damaged = [&](const std::function<void(nlohmann::ordered_json&)>& edit) {
    nlohmann::ordered_json j = good;
    edit(j["packets"]);
    put(dir / "summary.json", j.dump(2));
    return report_error(dir);
  };
  for (const std::string& e :
       {damaged([](nlohmann::ordered_json& p) { p.erase("totals"); }),
        damaged([](nlohmann::ordered_json& p) { p = {{"by_cause", nlohmann::ordered_json::object()}}; }),
        damaged([](nlohmann::ordered_json& p) { p["by_sender"] = 3; }),
        damaged([](nlohmann::ordered_json& p) { p["by_link"][0]["dropped"] = "x"; }),
        damaged([](nlohmann::ordered_json& p) { p["by_cause"]["attack"] = "many"; })}) {
    EXPECT_EQ(e.rfind((dir / "summary.json").string() + ": error: ", 0), 0u) << e;
    EXPECT_NE(e.find("packets"), std::string::npos) << e;
  }
  EXPECT_FALSE(fs::exists(dir / "report.html.tmp"));
}

// Found by a 1 h run of fuzz_run_folder (test/fuzz/regressions/fuzz_run_folder/huge-float-count.json):
// a count beyond uint64 is read as a double, and value("broadcasts", 0) converted it to int —
// undefined behaviour (UBSan aborted the asan suite here before the fix). The section is now read
// into integer counts, so such a count is a damaged file, named, like any count of trains[].
TEST(ReportOfAFolder, ACountBeyondIntegerRangeInPacketsIsADamagedFileNotAConversion) {
  const fs::path dir = fresh_run("huge-count");
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(slurp(dir / "summary.json"));
  ASSERT_FALSE(j["packets"]["by_sender"].empty());
  std::string s = j.dump(2);
  const std::string key = "\"broadcasts\": " + j["packets"]["by_sender"][0]["broadcasts"].dump();
  const std::size_t at = s.find(key);
  ASSERT_NE(at, std::string::npos);
  s.replace(at, key.size(), "\"broadcasts\": 802222222222222222222222222222222222222222222222222222222222222222");
  put(dir / "summary.json", s);
  const std::string e = report_error(dir);
  EXPECT_NE(e.find("'packets.by_sender[0].broadcasts' is not a non-negative integer"), std::string::npos) << e;
}

TEST(ReportOfAFolder, ANullNumberInSummaryJsonIsShownAsMissingNotACrash) {
  const fs::path dir = fresh_run("null-number");
  std::string s = slurp(dir / "summary.json");
  const std::size_t at = s.find("\"min_spacing_m\": ");
  s.replace(at, s.find(',', at) - at, "\"min_spacing_m\": null");
  put(dir / "summary.json", s);
  write_report(dir.string());
  EXPECT_TRUE(fs::exists(dir / "report.html"));
}

// report.html and report.md replace files of those names: only in a folder railcosim wrote. A
// summary.json of the user's ({} or anything else) in a folder without the marker made `report`
// overwrite the user's report.html (exit 0).
TEST(ReportOfAFolder, AFolderWithoutTheRunMarkerIsNotWrittenInto) {
  const fs::path dir = kWork / "not-ours";
  fs::remove_all(dir);
  fs::create_directories(dir);
  put(dir / "summary.json", slurp(fresh_run("not-ours-source") / "summary.json"));
  put(dir / "report.html", "MINE");
  try {
    write_report(dir.string());
    FAIL() << "no error";
  } catch (const OutputExistsError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a folder railcosim run wrote (no .railcosim-run in it)"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(slurp(dir / "report.html"), "MINE");
  EXPECT_FALSE(fs::exists(dir / "report.md"));
  // Through a symbolic link to it, the same.
  const fs::path link = kWork / "not-ours-link";
  fs::remove(link);
  fs::create_directory_symlink(dir, link);
  EXPECT_THROW(write_report(link.string()), OutputExistsError);
  EXPECT_EQ(slurp(dir / "report.html"), "MINE");
}

// live.json listed in `files` but not there: "missing", as for the CSVs (it said "not valid JSON
// ... line 1, column 1").
TEST(ReportOfAFolder, ALiveJsonListedButAbsentIsMissing) {
  const fs::path dir = fresh_run("live-json-missing");
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(slurp(dir / "summary.json"));
  j["files"].push_back("live.json");
  put(dir / "summary.json", j.dump(2));
  const std::string e = report_error(dir);
  EXPECT_EQ(e, (dir / "live.json").string() + ": error: missing (summary.json lists it in `files`)");
}

}  // namespace
}  // namespace railcosim::outputs
