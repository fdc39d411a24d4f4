// packets.pcap and results.mat (outputs: {pcap: true, mat: true}): read back with libpcap and
// libmatio and compared with packets.csv, timeseries.csv and summary.json of the same run.
#include <gtest/gtest.h>
#include <matio.h>
#include <pcap/pcap.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "net/message_codec.h"
#include "outputs/buffered_file.h"
#include "outputs/csv_reader.h"
#include "outputs/mat_writer.h"
#include "outputs/pcap_writer.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;
const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const fs::path kWork = fs::path(RAILCOSIM_BINARY_DIR) / "test-exports";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Realistic GSM-R (links, queues, jitter), an attack on train 3's radio from 2 s to 4 s, 8 s long.
scenarios::Scenario exports_scenario(bool pcap = true, bool mat = true) {
  const std::string text = "base: " + (kSource / "scenarios/what-if/realistic-gsmr-compensated.yaml").string() +
                           "\nsimulation: {duration: 8}\nattacks:\n  - {target: \"radio:3\", start: 2, end: 4}\n"
                           "outputs: {pcap: " + (pcap ? "true" : "false") + ", mat: " + (mat ? "true" : "false") + "}\n";
  return scenarios::load_scenario_text(text, (kWork / "exports.yaml").string());
}

fs::path run_once(const std::string& name, const scenarios::Scenario& s = exports_scenario()) {
  scenarios::RunOptions options;
  options.out_dir = (kWork / name).string();
  options.force = true;
  options.write_report = false;
  run_scenario(s, options);
  return kWork / name;
}

// The run of exports_scenario() for the current test, in a folder of its own (ctest runs the tests
// of this file in parallel processes), made on first use.
const fs::path& shared_run() {
  static std::map<std::string, fs::path> runs;
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(test->test_suite_name()) + "." + test->name();
  auto it = runs.find(name);
  if (it == runs.end()) it = runs.emplace(name, run_once("run-" + name)).first;
  return it->second;
}

// "12.345" (exact decimal seconds, as the CSV files write times) -> nanoseconds.
std::int64_t ns_of(const std::string& text) {
  const std::size_t dot = text.find('.');
  std::int64_t ns = std::stoll(text.substr(0, dot)) * 1'000'000'000;
  if (dot != std::string::npos) {
    std::string frac = text.substr(dot + 1);
    EXPECT_LE(frac.size(), 9u) << text;
    frac.resize(9, '0');
    ns += std::stoll(frac);
  }
  return ns;
}

template <class T>
T le(const u_char* p) {
  std::make_unsigned_t<T> v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::make_unsigned_t<T>>(p[i]) << (8 * i);
  return static_cast<T>(v);
}

struct PcapRecord {
  std::int64_t ts_ns;
  std::vector<u_char> data;
};

std::vector<PcapRecord> read_pcap(const fs::path& path, int* linktype = nullptr) {
  char err[PCAP_ERRBUF_SIZE];
  pcap_t* p = pcap_open_offline_with_tstamp_precision(path.c_str(), PCAP_TSTAMP_PRECISION_NANO, err);
  EXPECT_NE(p, nullptr) << err;
  std::vector<PcapRecord> out;
  if (!p) return out;
  if (linktype) *linktype = pcap_datalink(p);
  pcap_pkthdr* h;
  const u_char* data;
  int rc;
  while ((rc = pcap_next_ex(p, &h, &data)) == 1) {
    EXPECT_EQ(h->caplen, h->len);
    out.push_back({static_cast<std::int64_t>(h->ts.tv_sec) * 1'000'000'000 + h->ts.tv_usec,
                   std::vector<u_char>(data, data + h->caplen)});
  }
  EXPECT_EQ(rc, PCAP_ERROR_BREAK) << pcap_geterr(p);  // the end of the file, not an error
  pcap_close(p);
  return out;
}

// ------------------------------------------------------------------ the scenario keys

TEST(ExportKeys, PcapAndMatAreOffByDefault) {
  const scenarios::Scenario s = scenarios::load_scenario((kSource / "scenarios/paper/attack-train3.yaml").string());
  EXPECT_FALSE(s.outputs.pcap);
  EXPECT_FALSE(s.outputs.mat);
  const scenarios::Scenario e = exports_scenario();
  EXPECT_TRUE(e.outputs.pcap);
  EXPECT_TRUE(e.outputs.mat);
}

TEST(ExportKeys, AMisspelledOrNonBooleanKeyIsAnErrorNamingIt) {
  const std::string base = "base: " + (kSource / "scenarios/paper/no-attack.yaml").string() + "\n";
  try {
    scenarios::load_scenario_text(base + "outputs: {pcapp: true}\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("pcapp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml:2:"), std::string::npos) << e.what();
  }
  try {
    scenarios::load_scenario_text(base + "outputs: {mat: 3}\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("outputs.mat"), std::string::npos) << e.what();
  }
}

TEST(ExportKeys, WithoutTheKeysNoPcapOrMatIsWritten) {
  const fs::path dir = run_once("off", exports_scenario(false, false));
  EXPECT_FALSE(fs::exists(dir / "packets.pcap"));
  EXPECT_FALSE(fs::exists(dir / "results.mat"));
  const auto files = nlohmann::json::parse(slurp(dir / "summary.json")).at("files");
  for (const auto& f : files) EXPECT_TRUE(f != "packets.pcap" && f != "results.mat") << f;
}

// ------------------------------------------------------------------ packets.pcap

TEST(PcapExport, EveryResolvedCopyOfPacketsCsvIsOneRecordAtItsTimeInTimeOrder) {
  const fs::path dir = shared_run();
  int linktype = 0;
  const std::vector<PcapRecord> records = read_pcap(dir / "packets.pcap", &linktype);
  EXPECT_EQ(linktype, DLT_USER0);
  EXPECT_EQ(linktype, kPcapLinkType);

  // packets.csv: (message id, destination) -> (outcome, resolved ns, sent ns, link, attack, source),
  // and the row's place in the file (the order the network opened the copies).
  using Key = std::pair<std::uint64_t, std::uint32_t>;
  std::map<Key, std::size_t> open_index;
  std::map<Key, std::tuple<std::string, std::int64_t, std::int64_t, std::string, std::string, std::uint32_t>> csv_rows;
  CsvReader csv((dir / "packets.csv").string());
  std::size_t in_flight = 0;
  while (csv.next()) {
    const std::string outcome = csv.field(csv.column("outcome"));
    if (outcome == "in_flight") {
      ++in_flight;
      continue;
    }
    const Key k{static_cast<std::uint64_t>(csv.integer(csv.column("message_id"))),
                static_cast<std::uint32_t>(csv.integer(csv.column("destination")))};
    open_index[k] = open_index.size();
    ASSERT_TRUE(csv_rows
                    .emplace(k, std::tuple{outcome, ns_of(csv.field(csv.column("resolved_s"))),
                                           ns_of(csv.field(csv.column("t_s"))), csv.field(csv.column("link")),
                                           csv.field(csv.column("attack")),
                                           static_cast<std::uint32_t>(csv.integer(csv.column("source")))})
                    .second);
  }
  ASSERT_EQ(records.size(), csv_rows.size()) << in_flight << " in flight";

  std::map<std::string, std::size_t> outcomes;
  std::map<int, std::size_t> bodies;
  std::int64_t previous = 0;
  std::size_t previous_index = 0, reordered = 0;
  for (const PcapRecord& r : records) {
    SCOPED_TRACE(r.ts_ns);
    ASSERT_GE(r.data.size(), kPcapFixedHeaderBytes);
    const u_char* d = r.data.data();
    EXPECT_EQ(d[0], kPcapHeaderVersion);
    const std::uint16_t header_length = le<std::uint16_t>(d + 4);
    const std::uint16_t link_length = le<std::uint16_t>(d + 48);
    ASSERT_EQ(header_length, kPcapFixedHeaderBytes + link_length);
    ASSERT_LE(header_length, r.data.size());
    const Key k{le<std::uint64_t>(d + 16), le<std::uint32_t>(d + 12)};
    auto it = csv_rows.find(k);
    ASSERT_NE(it, csv_rows.end()) << "message " << k.first << " to " << k.second << " is not in packets.csv";
    const auto& [outcome, resolved, sent, link, attack, source] = it->second;
    EXPECT_GE(r.ts_ns, previous) << "not in time order";
    previous = r.ts_ns;
    EXPECT_EQ(r.ts_ns, resolved);
    EXPECT_EQ(le<std::int64_t>(d + 32), resolved);
    EXPECT_EQ(le<std::int64_t>(d + 24), sent);
    EXPECT_EQ(le<std::uint32_t>(d + 8), source);
    EXPECT_EQ(d[1], outcome == "delivered" ? kPcapDelivered : kPcapDropped);
    const char* causes[] = {"delivered", "attack", "loss", "queue", "failure"};
    ASSERT_LT(d[2], 5);
    EXPECT_EQ(causes[d[2]], outcome);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(d + 50), link_length), link);
    EXPECT_EQ(le<std::int32_t>(d + 44), attack.empty() ? -1 : std::stoi(attack));
    ++outcomes[outcome];
    reordered += open_index.at(k) < previous_index;
    previous_index = open_index.at(k);
    // The codec's bytes decode to this copy's message.
    const net::DecodeResult m = net::decode(std::span<const std::uint8_t>(d + header_length, r.data.size() - header_length));
    ASSERT_TRUE(m.ok()) << net::to_string(m.error);
    EXPECT_EQ(m.message.id, k.first);
    EXPECT_EQ(m.message.destination, k.second);
    EXPECT_EQ(m.message.source, source);
    EXPECT_EQ(m.message.sent_at.ns(), sent);
    EXPECT_EQ(static_cast<std::uint8_t>(m.message.kind), d[3]);
    ++bodies[static_cast<int>(m.message.body.index())];
    csv_rows.erase(it);
  }
  EXPECT_GT(outcomes["delivered"], 50u);
  EXPECT_GT(outcomes["attack"], 0u);  // the attack on radio:3
  EXPECT_GT(reordered, 0u) << "no copy resolved out of open order: time order not exercised";
  EXPECT_EQ(bodies.size(), 4u) << "state samples, leader states, estimates and identification values";
}

// Without an attack (radio loss only) the network registers its links during the run (at the first broadcast), not
// when the writer is made: a dropped copy's record still names its link, and packets.pcap is the
// same whether or not packets.csv is written (the writer once read a name list taken at the
// start, which only packets.csv's own reads kept up to date).
TEST(PcapExport, ADroppedCopyNamesItsLinkWithoutAnAttackAndWithoutPacketsCsv) {
  const std::string base = "base: " + (kSource / "scenarios/what-if/realistic-gsmr-compensated.yaml").string() +
                           "\nsimulation: {duration: 8}\nattacks: []\nnetwork: {model: gsmr, loss: 0.05}\n";
  const auto run = [&](const std::string& name, const std::string& outputs) {
    return run_once(name, scenarios::load_scenario_text(base + outputs, (kWork / (name + ".yaml")).string()));
  };
  const fs::path with_csv = run("no-attack-csv", "outputs: {pcap: true}\n");
  const fs::path without_csv = run("no-attack-no-csv", "outputs: {pcap: true, files: [timeseries, events]}\n");
  ASSERT_FALSE(fs::exists(without_csv / "packets.csv"));
  EXPECT_EQ(slurp(with_csv / "packets.pcap"), slurp(without_csv / "packets.pcap"));
  std::size_t dropped = 0;
  for (const PcapRecord& r : read_pcap(without_csv / "packets.pcap")) {
    ASSERT_GE(r.data.size(), kPcapFixedHeaderBytes);
    if (r.data[1] != kPcapDropped) continue;
    ++dropped;
    const std::uint16_t link_length = le<std::uint16_t>(r.data.data() + 48);
    const std::string link(reinterpret_cast<const char*>(r.data.data() + 50), link_length);
    EXPECT_FALSE(link.empty()) << "a dropped copy at " << r.ts_ns << " ns names no link";
  }
  EXPECT_GT(dropped, 0u) << "no copy was lost: the test sees nothing";
}

TEST(PcapExport, TheSameRunGivesTheSameBytes) {
  const fs::path again = run_once("again");
  EXPECT_TRUE(slurp(again / "packets.pcap") == slurp(shared_run() / "packets.pcap"));
  // results.mat holds summary.json, whose wall_time_s differs between runs: the writer itself must
  // give the same bytes for the same folder and summary (no date in the header).
  const auto summary = nlohmann::ordered_json::parse(slurp(again / "summary.json"));
  const std::string first = slurp(again / "results.mat");
  write_results_mat(again.string(), summary);
  EXPECT_TRUE(slurp(again / "results.mat") == first);
  EXPECT_FALSE(fs::exists(again / "results.mat.tmp"));
}

TEST(PcapExport, TheWiresharkDissectorNamesTheFields) {
  // Registered only when tshark is installed (test/outputs/extra.cmake passes its path).
#ifndef RAILCOSIM_TSHARK
  GTEST_SKIP() << "tshark not found at configure time";
#else
  const fs::path out = kWork / "tshark.txt";
  const std::string cmd = std::string(RAILCOSIM_TSHARK) + " -X lua_script:" +
                          (kSource / "tools/wireshark/railcosim.lua").string() + " -r " +
                          (shared_run() / "packets.pcap").string() +
                          " -T fields -E separator=, -e railcosim.event -e railcosim.source -e railcosim.destination"
                          " -e railcosim.message_id -e railcosim.resolved_at_ns -e railcosim.link"
                          " -e railcosim.wire.kind -e railcosim.wire.id -e railcosim.state.position"
                          " -e railcosim.leader.velocity -e railcosim.estimate.correction_input"
                          " -e railcosim.identification.value > " + out.string() + " 2> " + out.string() + ".err";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(out.string() + ".err");
  const std::vector<PcapRecord> records = read_pcap(shared_run() / "packets.pcap");
  std::istringstream lines(slurp(out));
  std::string line;
  std::size_t n = 0, with_body = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(n, records.size()) << line;
    const u_char* d = records[n].data.data();
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    f.resize(12);
    EXPECT_EQ(f[0], std::to_string(d[1])) << line;
    EXPECT_EQ(f[1], std::to_string(le<std::uint32_t>(d + 8))) << line;
    EXPECT_EQ(f[2], std::to_string(le<std::uint32_t>(d + 12))) << line;
    EXPECT_EQ(f[3], std::to_string(le<std::uint64_t>(d + 16))) << line;
    EXPECT_EQ(f[4], std::to_string(records[n].ts_ns)) << line;
    EXPECT_EQ(f[5], std::string(reinterpret_cast<const char*>(d + 50), le<std::uint16_t>(d + 48))) << line;
    const std::size_t o = le<std::uint16_t>(d + 4);
    EXPECT_EQ(f[6], std::to_string(d[o + 1])) << line;
    EXPECT_EQ(f[7], f[3]) << line;
    with_body += !f[8].empty() || !f[9].empty() || !f[10].empty() || !f[11].empty();
    ++n;
  }
  EXPECT_EQ(n, records.size());
  EXPECT_EQ(with_body, records.size());
#endif
}

TEST(PcapExport, AWriteErrorIsAWriteErrorNamingTheFileAndLeavesNothing) {
  fs::create_directories(kWork);
  const fs::path path = kWork / "full.pcap";
  fs::remove(path.string() + ".tmp");
  fs::create_symlink("/dev/full", path.string() + ".tmp");
  const net::PacketLog log;
  net::CopyRow row;
  row.resolved = row.delivered = true;
  row.resolved_at = core::milliseconds(5);
  row.body = net::Identification{1.5};
  try {
    PcapWriter w(path.string(), log);
    for (int i = 0; i < 20000; ++i) w.add(row);
    w.commit();
    FAIL() << "no error";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ".tmp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(path.string() + ".tmp")));
  EXPECT_FALSE(fs::exists(path));
}

// ------------------------------------------------------------------ results.mat

struct MatFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatVar = std::unique_ptr<matvar_t, MatFree>;

std::u16string chars_of(const matvar_t* v, std::size_t row = 0) {
  std::u16string out;
  if (v->rank != 2 || v->dims[0] == 0) return out;
  EXPECT_EQ(v->class_type, MAT_C_CHAR);
  const std::size_t rows = v->dims[0];
  for (std::size_t c = 0; c < v->dims[1]; ++c) {
    // matio reads a UTF-16 char array as uint16 (it may report it as UTF-8 for ASCII text).
    out.push_back(v->data_type == MAT_T_UINT16 ? static_cast<const char16_t*>(v->data)[c * rows + row]
                                               : static_cast<const unsigned char*>(v->data)[c * rows + row]);
  }
  return out;
}

std::u16string ascii16(const std::string& s) { return std::u16string(s.begin(), s.end()); }

// A summary.json value against its MAT form (the mapping of outputs/mat_writer.h).
void expect_same(const nlohmann::json& j, const matvar_t* v, const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_NE(v, nullptr);
  if (j.is_object()) {
    ASSERT_EQ(v->class_type, MAT_C_STRUCT);
    ASSERT_EQ(Mat_VarGetNumberOfFields(const_cast<matvar_t*>(v)), j.size());
    for (const auto& [key, value] : j.items()) {
      expect_same(value,
                  Mat_VarGetStructFieldByName(const_cast<matvar_t*>(v), mat_field_name(key).c_str(), 0),
                  where + "." + key);
    }
  } else if (j.is_array() && j.empty()) {
    EXPECT_EQ(v->class_type, MAT_C_DOUBLE);
    EXPECT_EQ(v->dims[0] * v->dims[1], 0u);
  } else if (j.is_array() && std::all_of(j.begin(), j.end(), [](const auto& e) { return e.is_number(); })) {
    ASSERT_EQ(v->class_type, MAT_C_DOUBLE);
    ASSERT_EQ(v->dims[1], j.size());
    for (std::size_t i = 0; i < j.size(); ++i) EXPECT_EQ(static_cast<const double*>(v->data)[i], j[i].get<double>());
  } else if (j.is_array()) {
    ASSERT_EQ(v->class_type, MAT_C_CELL);
    ASSERT_EQ(v->dims[1], j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
      expect_same(j[i], Mat_VarGetCell(const_cast<matvar_t*>(v), static_cast<int>(i)), where + "[" + std::to_string(i) + "]");
    }
  } else if (j.is_string()) {
    EXPECT_EQ(chars_of(v), ascii16(j.get<std::string>()));
  } else if (j.is_boolean()) {
    EXPECT_TRUE(v->isLogical);
    EXPECT_EQ(*static_cast<const std::uint8_t*>(v->data), j.get<bool>() ? 1 : 0);
  } else if (j.is_number()) {
    ASSERT_EQ(v->class_type, MAT_C_DOUBLE);
    EXPECT_EQ(*static_cast<const double*>(v->data), j.get<double>());
  } else {  // null
    EXPECT_EQ(v->class_type, MAT_C_DOUBLE);
    EXPECT_EQ(v->dims[0] * v->dims[1], 0u);
  }
}

TEST(MatExport, TheSummaryIsSummaryJsonAsAStruct) {
  mat_t* mat = Mat_Open((shared_run() / "results.mat").c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  EXPECT_EQ(Mat_GetVersion(mat), MAT_FT_MAT5);
  EXPECT_EQ(std::string(Mat_GetHeader(mat)).rfind("MATLAB 5.0 MAT-file, Created by: railcosim ", 0), 0u);
  const MatVar summary(Mat_VarRead(mat, "summary"));
  Mat_Close(mat);
  const nlohmann::json j = nlohmann::json::parse(slurp(shared_run() / "summary.json"));
  ASSERT_TRUE(j.contains("trains") && j.contains("packets"));
  expect_same(j, summary.get(), "summary");
}

// Every column of a CSV file against its field in `name` (numbers exact, empty = NaN).
void expect_csv_struct(const fs::path& file, const char* name, std::size_t* rows_out = nullptr) {
  mat_t* mat = Mat_Open((shared_run() / "results.mat").c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  const MatVar s(Mat_VarRead(mat, name));
  Mat_Close(mat);
  ASSERT_NE(s, nullptr) << name;
  ASSERT_EQ(s->class_type, MAT_C_STRUCT);
  CsvReader csv(file.string());
  std::vector<const matvar_t*> fields;
  for (const std::string& column : csv.header()) {
    fields.push_back(Mat_VarGetStructFieldByName(s.get(), column.c_str(), 0));
    ASSERT_NE(fields.back(), nullptr) << column;
  }
  EXPECT_EQ(Mat_VarGetNumberOfFields(s.get()), csv.header().size());
  std::size_t row = 0;
  while (csv.next()) {
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const matvar_t* f = fields[c];
      ASSERT_GT(f->dims[0], row);
      if (f->class_type == MAT_C_DOUBLE) {
        const double v = static_cast<const double*>(f->data)[row];
        if (csv.field(c).empty()) {
          EXPECT_TRUE(std::isnan(v)) << csv.header()[c] << " row " << row;
        } else {
          EXPECT_EQ(v, csv.number(c)) << csv.header()[c] << " row " << row;
        }
      } else {
        std::u16string text = chars_of(f, row);
        while (!text.empty() && text.back() == u' ') text.pop_back();
        EXPECT_EQ(text, ascii16(csv.field(c))) << csv.header()[c] << " row " << row;
      }
    }
    ++row;
  }
  for (const matvar_t* f : fields) EXPECT_EQ(f->dims[0], row);
  if (rows_out) *rows_out = row;
}

TEST(MatExport, TheTimeSeriesAreTheColumnsOfTimeseriesCsv) {
  std::size_t rows = 0;
  expect_csv_struct(shared_run() / "timeseries.csv", "timeseries", &rows);
  EXPECT_EQ(rows, 41u * 4u);  // 0 .. 8 s every 0.2 s (the scenario's record_period), 4 trains
}

TEST(MatExport, EventsAndPacketsAreTheColumnsOfTheirCsvFiles) {
  std::size_t events = 0, packets = 0;
  expect_csv_struct(shared_run() / "events.csv", "events", &events);
  expect_csv_struct(shared_run() / "packets.csv", "packets", &packets);
  EXPECT_GT(events, 10u);
  EXPECT_GT(packets, 100u);
}

TEST(MatExport, ATextColumnWithEveryFieldEmptyHasARowPerRecord) {
  // The ideal network names no link: packets.link is empty in every row. It was stored 0x0, so
  // that packets.link(mask, :) failed in MATLAB where the other columns have a row per copy.
  const std::string text = "base: " + (kSource / "scenarios/paper/no-attack.yaml").string() +
                           "\nsimulation: {duration: 2}\noutputs: {mat: true}\n";
  const fs::path dir = run_once("mat-empty-text", scenarios::load_scenario_text(text, (kWork / "ideal.yaml").string()));
  CsvReader csv((dir / "packets.csv").string());
  std::size_t rows = 0;
  while (csv.next()) {
    ASSERT_EQ(csv.field(csv.column("link")), "") << "the case needs a link column without text";
    ++rows;
  }
  ASSERT_GT(rows, 10u);
  mat_t* mat = Mat_Open((dir / "results.mat").c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(mat, nullptr);
  const MatVar packets(Mat_VarRead(mat, "packets"));
  Mat_Close(mat);
  ASSERT_NE(packets, nullptr);
  const matvar_t* link = Mat_VarGetStructFieldByName(packets.get(), "link", 0);
  ASSERT_NE(link, nullptr);
  EXPECT_EQ(link->class_type, MAT_C_CHAR);
  EXPECT_EQ(link->dims[0], rows);
  EXPECT_EQ(link->dims[1], 0u);
}

TEST(MatExport, AWriteErrorIsAWriteErrorNamingTheFileAndLeavesNothing) {
  const fs::path dir = kWork / "mat-full";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(shared_run() / "timeseries.csv", dir / "timeseries.csv");
  fs::create_symlink("/dev/full", dir / "results.mat.tmp");
  try {
    write_results_mat(dir.string(), nlohmann::ordered_json::parse(slurp(shared_run() / "summary.json")));
    FAIL() << "no error";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "results.mat").string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir / "results.mat.tmp")));
  EXPECT_FALSE(fs::exists(dir / "results.mat"));
}

// Every variable of a .mat file read in full (inflated), with matio's complaints while reading.
struct MatReadBack {
  int variables = 0;
  std::string complaints;
};
thread_local std::string* mat_complaints = nullptr;
MatReadBack read_mat_fully(const fs::path& path) {
  MatReadBack r;
  Mat_LogInitFunc("exports_test", [](int level, char* message) {
    if (mat_complaints != nullptr && level <= MATIO_LOG_LEVEL_WARNING) *mat_complaints += std::string(message) + "\n";
  });
  mat_complaints = &r.complaints;
  if (mat_t* mat = Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {
    while (matvar_t* v = Mat_VarReadNext(mat)) {
      Mat_VarFree(v);
      ++r.variables;
    }
    Mat_Close(mat);
  } else {
    r.complaints += "cannot open\n";
  }
  mat_complaints = nullptr;
  return r;
}

// A file size limit anywhere in the file: the write fails (exit 1, nothing left) or results.mat is
// whole. matio does not check every write: with the limit inside its last compressed variable, a
// 4096-byte file whose element size was never filled in was committed with exit 0 (the check read
// only the variables' headers).
TEST(MatExport, AFileSizeLimitAnywhereGivesAnErrorOrAWholeFile) {
  const fs::path dir = kWork / "mat-fsize";
  const nlohmann::ordered_json summary = nlohmann::ordered_json::parse(slurp(shared_run() / "summary.json"));
  std::uintmax_t whole = 0;
  {
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_results_mat(dir.string(), summary);
    whole = fs::file_size(dir / "results.mat");
  }
  ASSERT_GT(whole, 4096u);
  int failed = 0;
  for (std::uintmax_t limit = 512; limit <= whole + 512; limit += 256) {
    SCOPED_TRACE("limit " + std::to_string(limit) + " of " + std::to_string(whole) + " bytes");
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit l{limit, limit};
      int code = ::setrlimit(RLIMIT_FSIZE, &l) == 0 ? 0 : 3;
      try {
        if (code == 0) write_results_mat(dir.string(), summary);
      } catch (const WriteError& e) {
        std::ofstream(dir / "message") << e.what();
        code = 1;
      } catch (...) {
        code = 2;
      }
      ::_exit(code);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << status;
    if (WEXITSTATUS(status) == 1) {
      ++failed;
      EXPECT_NE(slurp(dir / "message").find((dir / "results.mat").string()), std::string::npos);
      EXPECT_FALSE(fs::exists(dir / "results.mat"));
      EXPECT_FALSE(fs::exists(dir / "results.mat.tmp"));
      continue;
    }
    ASSERT_EQ(WEXITSTATUS(status), 0);
    const MatReadBack back = read_mat_fully(dir / "results.mat");
    EXPECT_EQ(back.variables, 1);
    EXPECT_EQ(back.complaints, "");
    EXPECT_EQ(fs::file_size(dir / "results.mat"), whole);
  }
  EXPECT_GT(failed, 0);
}

TEST(MatExport, KeysThatAreNotMatlabNamesAreMadeOne) {
  EXPECT_EQ(mat_field_name("final_abs_position_error_m"), "final_abs_position_error_m");
  EXPECT_EQ(mat_field_name("0"), "x0");
  EXPECT_EQ(mat_field_name("radio_up:3"), "radio_up_3");
  EXPECT_EQ(mat_field_name("_a"), "x_a");
  EXPECT_EQ(mat_field_name(std::string(80, 'a')).size(), 63u);
}

}  // namespace
}  // namespace railcosim::outputs
