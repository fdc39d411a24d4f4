// One packet accounting in every view: the `packets` section of summary.json, the report
// fragments and packets.csv (written at the end or streamed while the run goes on) agree exactly,
// and every identity holds per sender x kind, per link and in total, on a realistic GSM-R run
// with queue drops, channel losses, an attack and a link failure at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "net/packet_log.h"
#include "outputs/output_writer.h"
#include "outputs/packet_accounting.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;
namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);

// realistic-gsmr (overloaded radio FIFOs, interference, the attack on radio:3 at 30-34 s) plus a
// failure of the relay 2 -> 3 at 10-20 s and jamming of cell 0 at 5-8 s (channel losses: the
// interference periods alone lose no copy in this run), cut to 40 s (the full run diverges at
// 59.47 s).
Scenario mixed_scenario() {
  Scenario s = load_scenario((kSource / "scenarios/what-if/realistic-gsmr.yaml").string());
  s.simulation.duration_s = 40.0;
  AttackSpec failure;
  failure.target = "relay:2->3";
  failure.start_s = 10.0;
  failure.end_s = 20.0;
  s.failures.push_back(failure);
  AttackSpec jamming;
  jamming.target = "cell:0";
  jamming.start_s = 5.0;
  jamming.end_s = 8.0;
  jamming.loss_probability = 0.5;
  s.attacks.push_back(jamming);
  return s;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// "1.25" (core::Time::to_string) -> 1250000000.
std::int64_t parse_ns(const std::string& s) {
  const auto dot = s.find('.');
  std::int64_t ns = std::stoll(s.substr(0, dot)) * 1'000'000'000;
  if (dot != std::string::npos) {
    std::string frac = s.substr(dot + 1);
    frac.resize(9, '0');
    ns += std::stoll(frac);
  }
  return ns;
}

// Counts recomputed from packets.csv rows alone.
struct Recount {
  struct Key {
    std::uint64_t copies = 0, delivered = 0, in_flight = 0;
    std::map<std::string, std::uint64_t> dropped;  // cause -> copies
  };
  std::map<std::pair<std::uint64_t, std::string>, Key> by_sender;  // (train, kind)
  std::map<std::string, std::map<std::string, std::uint64_t>> by_link;  // link -> cause -> copies
  Key total;
  std::vector<std::int64_t> latencies_ns;
};

Recount recount(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> head = split(line);
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  const std::size_t ckind = col("kind"), csrc = col("source"), cout = col("outcome"),
                    clat = col("latency_s"), clink = col("link");
  Recount r;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    for (Recount::Key* k : {&r.by_sender[{std::stoull(f[csrc]), f[ckind]}], &r.total}) {
      ++k->copies;
      if (f[cout] == "delivered") {
        ++k->delivered;
      } else if (f[cout] == "in_flight") {
        ++k->in_flight;
      } else {
        ++k->dropped[f[cout]];
      }
    }
    if (f[cout] == "delivered") r.latencies_ns.push_back(parse_ns(f[clat]));
    if (f[cout] != "delivered" && f[cout] != "in_flight") ++r.by_link[f[clink]][f[cout]];
  }
  return r;
}

std::uint64_t at(const std::map<std::string, std::uint64_t>& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? 0 : it->second;
}

const char* const kCauses[] = {"attack", "loss", "queue", "failure"};

class MixedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new Simulation(mixed_scenario(), 1);
    sim_->run(RunOptions{});
    std::ostringstream csv;
    write_packets_csv(*sim_, csv);
    csv_ = new std::string(csv.str());
    json_ = new nlohmann::json(packet_accounting_json(sim_->packet_log()));
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete csv_;
    delete json_;
  }
  static Simulation* sim_;
  static std::string* csv_;
  static nlohmann::json* json_;
};
Simulation* MixedRun::sim_ = nullptr;
std::string* MixedRun::csv_ = nullptr;
nlohmann::json* MixedRun::json_ = nullptr;

TEST_F(MixedRun, HasQueueDropsChannelLossesAttackDropsAndFailureDropsAtOnce) {
  const auto& c = (*json_)["by_cause"];
  for (const char* cause : kCauses) EXPECT_GT(c[cause].get<std::uint64_t>(), 0u) << cause;
  EXPECT_TRUE((*json_)["balanced"].get<bool>()) << (*json_)["violation"];
}

TEST_F(MixedRun, TheIdentityHoldsPerSenderAndKindPerLinkAndInTotal) {
  const auto balanced = [](const nlohmann::ordered_json& o, const char* entered, const char* passed) {
    std::uint64_t by_cause = 0;
    for (const char* cause : kCauses) by_cause += o["dropped"][cause].get<std::uint64_t>();
    EXPECT_EQ(by_cause, o["dropped"]["total"].get<std::uint64_t>());
    EXPECT_EQ(o[entered].get<std::uint64_t>(),
              o[passed].get<std::uint64_t>() + by_cause + o["in_flight"].get<std::uint64_t>())
        << o.dump();
  };
  for (const auto& s : (*json_)["by_sender"]) balanced(s, "copies", "delivered");
  for (const auto& k : (*json_)["by_kind"]) balanced(k, "copies", "delivered");
  for (const auto& l : (*json_)["by_link"]) balanced(l, "entered", "passed");
  balanced((*json_)["totals"], "copies", "delivered");
  EXPECT_EQ(sim_->packet_log().check(), "");
}

TEST_F(MixedRun, TheLeaderIsASenderLikeEveryFollower) {
  const auto& leader = (*json_)["by_sender"][0];
  EXPECT_EQ(leader["train"].get<int>(), 0);
  EXPECT_EQ(leader["kind"].get<std::string>(), "state_sample");
  EXPECT_GT(leader["broadcasts"].get<std::uint64_t>(), 0u);
  EXPECT_GT(leader["copies"].get<std::uint64_t>(), 0u);
  std::uint64_t copies = 0;
  for (const auto& s : (*json_)["by_sender"]) copies += s["copies"].get<std::uint64_t>();
  EXPECT_EQ(copies, (*json_)["totals"]["copies"].get<std::uint64_t>());
}

TEST_F(MixedRun, EveryJsonCountEqualsTheCountRecomputedFromPacketsCsv) {
  const Recount r = recount(*csv_);
  const auto& j = *json_;
  // Totals and causes: by cause == summed over links == rows with that outcome.
  EXPECT_EQ(j["totals"]["copies"].get<std::uint64_t>(), r.total.copies);
  EXPECT_EQ(j["totals"]["delivered"].get<std::uint64_t>(), r.total.delivered);
  EXPECT_EQ(j["totals"]["in_flight"].get<std::uint64_t>(), r.total.in_flight);
  for (const char* cause : kCauses) {
    std::uint64_t over_links = 0;
    for (const auto& l : j["by_link"]) over_links += l["dropped"][cause].get<std::uint64_t>();
    EXPECT_EQ(j["by_cause"][cause].get<std::uint64_t>(), at(r.total.dropped, cause)) << cause;
    EXPECT_EQ(j["totals"]["dropped"][cause].get<std::uint64_t>(), at(r.total.dropped, cause)) << cause;
    EXPECT_EQ(over_links, at(r.total.dropped, cause)) << cause;
  }
  // Per sender x kind.
  for (const auto& s : j["by_sender"]) {
    const auto it = r.by_sender.find({s["train"].get<std::uint64_t>(), s["kind"].get<std::string>()});
    const Recount::Key k = it == r.by_sender.end() ? Recount::Key{} : it->second;
    EXPECT_EQ(s["copies"].get<std::uint64_t>(), k.copies) << s.dump();
    EXPECT_EQ(s["delivered"].get<std::uint64_t>(), k.delivered) << s.dump();
    EXPECT_EQ(s["in_flight"].get<std::uint64_t>(), k.in_flight) << s.dump();
    for (const char* cause : kCauses) {
      EXPECT_EQ(s["dropped"][cause].get<std::uint64_t>(), at(k.dropped, cause)) << s.dump();
    }
  }
  // Per link (drops; entered/passed are not in packets.csv).
  for (const auto& l : j["by_link"]) {
    const auto it = r.by_link.find(l["link"].get<std::string>());
    for (const char* cause : kCauses) {
      const std::uint64_t rows = it == r.by_link.end() ? 0 : at(it->second, cause);
      EXPECT_EQ(l["dropped"][cause].get<std::uint64_t>(), rows) << l.dump();
    }
  }
  // Latency: percentiles within the documented error of an exact sort, max exact.
  std::vector<std::int64_t> v = r.latencies_ns;
  std::sort(v.begin(), v.end());
  ASSERT_FALSE(v.empty());
  const auto& lat = j["totals"]["latency_s"];
  EXPECT_EQ(lat["count"].get<std::size_t>(), v.size());
  EXPECT_EQ(lat["max"].get<double>(), std::stod(core::Time::from_ns(v.back()).to_string()));
  for (unsigned p : {50u, 90u, 99u}) {
    const double exact = static_cast<double>(v[std::max<std::size_t>(1, (p * v.size() + 99) / 100) - 1]) * 1e-9;
    const double got = lat["p" + std::to_string(p)].get<double>();
    EXPECT_LE(std::abs(got - exact), j["latency_error"].get<double>() * exact + 1e-9) << p;
  }
}

TEST_F(MixedRun, StreamingPacketsCsvBetweenSlicesGivesTheSameBytesInBoundedMemory) {
  Simulation sim(mixed_scenario(), 1);
  // The log object is not const (the simulation owns it); the writer-side API is read-only.
  auto& log = const_cast<net::PacketLog&>(sim.packet_log());
  std::ostringstream out;
  write_packets_csv_header(out);
  const auto sink = [&](const net::CopyRow& r) { write_packets_csv_row(out, r, log.links()); };
  std::size_t peak_held = 0;
  RunOptions options;
  options.progress_interval_s = 0.5;
  options.progress = [&](double, double) {
    peak_held = std::max(peak_held, log.copies().size());
    log.drain_resolved(sink);
  };
  sim.run(options);
  log.drain_all(sink);
  EXPECT_EQ(out.str(), *csv_);
  EXPECT_EQ(packet_accounting_json(log), *json_);  // the counters do not depend on draining
  const std::uint64_t copies = (*json_)["totals"]["copies"].get<std::uint64_t>();
  // Held rows span about the longest latency (seconds here), not the run: a fraction of 40 s.
  EXPECT_LT(peak_held * 4, copies) << "rows held at once: " << peak_held << " of " << copies;
}

TEST_F(MixedRun, TheReportFragmentsShowTheSameNumbers) {
  const PacketAccounting packets = packet_accounting(sim_->packet_log());
  const std::string html = packet_accounting_html(packets);
  const std::string md = packet_accounting_markdown(packets);
  const auto& t = (*json_)["totals"];
  const std::string identity = "copies = delivered + dropped + in flight: " + t["copies"].dump() + " = " +
                               t["delivered"].dump() + " + " + t["dropped"]["total"].dump() + " + " +
                               t["in_flight"].dump() + " (holds";
  EXPECT_NE(html.find(identity), std::string::npos) << html.substr(0, 600);
  EXPECT_NE(md.find(identity), std::string::npos);
  EXPECT_NE(html.find("<td>queue</td><td>" + (*json_)["by_cause"]["queue"].dump() + "</td>"), std::string::npos);
  EXPECT_NE(md.find("| failure | " + (*json_)["by_cause"]["failure"].dump() + " |"), std::string::npos);
  EXPECT_NE(html.find("relay:2-&gt;3"), std::string::npos);  // link names are escaped
  EXPECT_NE(html.find("0 (leader)"), std::string::npos);
}

TEST(PacketAccounting, AnIdealRunHasNoDropsAndZeroLatency) {
  Scenario s = load_scenario((kSource / "scenarios/paper/no-attack.yaml").string());
  s.simulation.duration_s = 5.0;
  Simulation sim(s, 1);
  sim.run(RunOptions{});
  const nlohmann::json j = packet_accounting_json(sim.packet_log());
  EXPECT_TRUE(j["balanced"].get<bool>());
  EXPECT_EQ(j["totals"]["dropped"]["total"].get<std::uint64_t>(), 0u);
  EXPECT_GT(j["totals"]["delivered"].get<std::uint64_t>(), 0u);
  EXPECT_EQ(j["totals"]["latency_s"]["max"].get<double>(), 0.0);
  EXPECT_EQ(j["totals"]["in_flight"].get<std::uint64_t>(), 0u);
}

TEST(PacketAccounting, RequireBalancedThrowsWithTheViolatedIdentity) {
  net::PacketLog log(1);
  const std::uint32_t link = log.add_link("cell:0");
  net::Message m;
  m.source = 1;
  log.drop(log.open_copy(m, 0), core::whole_seconds(1), net::DropCause::attack, static_cast<std::int32_t>(link));
  try {
    require_balanced_packets(log);
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "packet accounting: link cell:0: a copy passed or was dropped without entering it");
  }
  EXPECT_FALSE(packet_accounting_json(log)["balanced"].get<bool>());
}

}  // namespace
}  // namespace railcosim::outputs
