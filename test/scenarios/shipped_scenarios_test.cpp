// Every shipped scenario loads to the values recorded in golden/shipped-values.txt (declared
// parameters of every section, the trains, attacks, failures and timeline). The golden file was
// written when the reader moved onto the parameter declarations, after checking that every
// shipped scenario's CSV outputs were byte-identical to the reader before. Regenerate with
// RAILCOSIM_UPDATE_GOLDEN=1 only for a deliberate change, and say why in the commit.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "scenarios/scenario_loader.h"
#include "scenarios/scenario_parameters.h"
#include "scenarios/simulation.h"

namespace railcosim::scenarios {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

class DumpArchive {
 public:
  DumpArchive(std::ostream& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  void operator()(const core::ParamInfo& i, const double& v) { line(i, num(v)); }
  void operator()(const core::ParamInfo& i, const std::optional<double>& v) { line(i, v ? num(*v) : "unset"); }
  void operator()(const core::ParamInfo& i, const std::uint64_t& v) { line(i, std::to_string(v)); }
  void operator()(const core::ParamInfo& i, const std::uint32_t& v) { line(i, std::to_string(v)); }
  void operator()(const core::ParamInfo& i, const std::optional<std::uint32_t>& v) { line(i, v ? std::to_string(*v) : "unset"); }
  void operator()(const core::ParamInfo& i, const bool& v) { line(i, v ? "true" : "false"); }
  void operator()(const core::ParamInfo& i, const std::string& v) { line(i, v); }
  void operator()(const core::ParamInfo& i, const std::vector<double>& v) {
    std::string t;
    for (double x : v) {
      if (!t.empty()) t += ' ';
      t += num(x);
    }
    line(i, t);
  }
  template <class F>
  void group(std::string_view key, F&& f) {
    DumpArchive inner(out_, prefix_ + std::string(key) + ".");
    f(inner);
  }

 private:
  void line(const core::ParamInfo& i, const std::string& v) { out_ << prefix_ << i.key << " = " << v << "\n"; }
  std::ostream& out_;
  std::string prefix_;
};

std::string dump(Scenario s) {
  std::ostringstream out;
  auto section = [&](const std::string& name, auto&& f) {
    DumpArchive a(out, name + ".");
    f(a);
  };
  section("simulation", [&](auto& a) { describe(a, s.simulation); });
  section("trains", [&](auto& a) { describe_trains(a, s); });
  section("controller", [&](auto& a) { describe(a, s.controller); });
  section("amets", [&](auto& a) { describe(a, s.amets); });
  section("lmi", [&](auto& a) { describe(a, s.lmi); });
  section("detector", [&](auto& a) { describe(a, s.detector); });
  section("network", [&](auto& a) { describe(a, s.network); });
  section("outputs", [&](auto& a) { describe(a, s.outputs); });
  std::vector<TrainSpec> trains{s.leader};
  trains.insert(trains.end(), s.followers.begin(), s.followers.end());
  for (TrainSpec& t : trains) {
    out << t.name << " " << num(t.position_m) << " " << num(t.velocity_mps) << "\n";
    section(t.name + ".vehicle", [&](auto& a) { describe(a, t.vehicle); });
  }
  for (const LineSection& l : s.line) out << "line " << num(l.from_m) << " " << num(l.to_m) << " " << num(l.gradient_permille) << " " << num(l.curve_radius_m) << " " << num(l.tunnel_length_m) << "\n";
  for (const LeaderPhase& p : s.leader_profile.phases) out << "phase " << static_cast<int>(p.kind) << " " << num(p.duration_s) << " " << num(p.accel_mps2) << "\n";
  for (const Gust& g : s.gusts) out << "gust " << g.train << " " << static_cast<int>(g.model) << " " << num(g.frequency_rad_s) << " " << num(g.initial_state.at(0)) << " " << num(g.initial_state.at(1)) << " " << num(g.amplitude_n) << " " << num(g.start_s) << " " << num(g.end_s) << "\n";
  out << "topology " << static_cast<int>(s.topology.kind) << " rows " << s.topology.adjacency.size() << "\n";
  out << "controller.C,F " << num(s.controller.c[0]) << " " << num(s.controller.c[1]) << " " << num(s.controller.f[0]) << " " << num(s.controller.f[1]) << "\n";
  out << "gains " << (s.gains.synthesize ? "synthesize" : "given") << " K " << num(s.gains.k[0]) << " " << num(s.gains.k[1]) << " L " << num(s.gains.l[0]) << " " << num(s.gains.l[1]) << "\n";
  out << "network.layout " << s.network.cell_layout << " cells " << s.network.cells.size() << " core_links " << s.network.core_links.size() << " rbc_of " << s.network.rbc_of.size() << "\n";
  for (const AttackSpec& a : s.attacks) out << "attack " << a.target << " " << num(a.start_s) << " " << num(a.end_s) << " " << num(a.loss_probability) << "\n";
  for (const AttackSpec& a : s.failures) out << "failure " << a.target << " " << num(a.start_s) << " " << num(a.end_s) << "\n";
  for (const TimelineAction& a : s.timeline) out << "timeline " << static_cast<int>(a.kind) << " " << num(a.at_s) << " " << a.target << " " << a.parameter << " " << a.value_text << "\n";
  out << "outputs.files " << s.outputs.timeseries << s.outputs.packets << s.outputs.events << "\n";
  return out.str();
}

TEST(ShippedScenarioValues, EveryShippedScenarioLoadsToTheRecordedValues) {
  std::vector<fs::path> files;
  for (const char* dir : {"paper", "what-if"}) {
    for (const auto& e : fs::directory_iterator(fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios" / dir)) {
      if (e.path().extension() == ".yaml") files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  std::string all;
  for (const fs::path& f : files) {
    all += "== " + f.parent_path().filename().string() + "/" + f.filename().string() + "\n" + dump(load_scenario(f.string()));
  }
  const fs::path golden = fs::path(RAILCOSIM_SOURCE_DIR) / "test/scenarios/golden/shipped-values.txt";
  if (std::getenv("RAILCOSIM_UPDATE_GOLDEN")) std::ofstream(golden, std::ios::binary) << all;
  std::ifstream in(golden, std::ios::binary);
  std::ostringstream expected;
  expected << in.rdbuf();
  EXPECT_EQ(all, expected.str());
}

TEST(ShippedScenarioValues, NewlyExposedKeysReachTheModels) {
  const fs::path f = fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios/what-if/realistic-gsmr.yaml";
  const Scenario s = load_scenario(f.string(), {"network.rbc_service=0.002", "network.rbc_interconnect_latency=0.02",
                                                "network.framing_overhead=8", "network.sizes.header_bits=80",
                                                "controller.leader_heartbeat=2", "controller.leader_position_tolerance=0.5",
                                                "controller.leader_velocity_tolerance=0.05", "simulation.max_substep=0.001"});
  const net::GsmrConfig n = make_network_config(s);
  EXPECT_EQ(n.rbc_service, core::milliseconds(2));
  EXPECT_EQ(n.rbc_interconnect_latency, core::milliseconds(20));
  EXPECT_EQ(n.framing_overhead_bytes, 8u);
  EXPECT_EQ(n.sizes.header_bits, 80u);
  EXPECT_EQ(n.sizes.safety_bytes, net::MessageSizes{}.safety_bytes);
  const trains::FleetConfig c = make_fleet_config(s);
  EXPECT_EQ(c.leader_heartbeat, core::whole_seconds(2));
  EXPECT_DOUBLE_EQ(c.leader_position_tolerance, 0.5);
  EXPECT_DOUBLE_EQ(c.leader_velocity_tolerance, 0.05);
  EXPECT_DOUBLE_EQ(c.max_substep, 0.001);
}

TEST(ShippedScenarioValues, UnsetNewKeysLeaveTheModelDefaults) {
  const fs::path f = fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios/what-if/realistic-gsmr.yaml";
  const Scenario s = load_scenario(f.string());
  const net::GsmrConfig n = make_network_config(s);
  const net::GsmrConfig realistic = net::GsmrConfig::realistic();
  EXPECT_EQ(n.rbc_service, realistic.rbc_service);
  EXPECT_EQ(n.framing_overhead_bytes, realistic.framing_overhead_bytes);
  EXPECT_EQ(n.sizes.header_bits, realistic.sizes.header_bits);
  const trains::FleetConfig c = make_fleet_config(s);
  EXPECT_EQ(c.leader_heartbeat, trains::FleetConfig{}.leader_heartbeat);
  EXPECT_DOUBLE_EQ(c.max_substep, trains::FleetConfig{}.max_substep);
  EXPECT_EQ(c.identification.tau_i, core::milliseconds(50));
}

std::string many_followers(std::size_t n) {
  std::string text = "simulation: {duration: 1}\ntrains:\n  leader: {position: " + std::to_string(8000 * n) +
                     ", velocity: 60}\n  followers:\n";
  for (std::size_t i = 1; i <= n; ++i) text += "    - {position: " + std::to_string(8000 * (n - i)) + ", velocity: 60}\n";
  return text;
}

TEST(ShippedScenarioValues, MoreThan64FollowersAndManyRbcsAreAccepted) {
  const std::size_t n = 200;
  std::string text = many_followers(n) + "network:\n  model: gsmr\n  rbc_of: [";
  for (std::size_t i = 0; i <= n; ++i) text += (i ? ", " : "") + std::to_string(i / 4);  // 51 RBCs
  text += "]\n";
  const Scenario s = load_scenario_text(text, "big.yaml");
  EXPECT_EQ(s.followers.size(), n);
  EXPECT_EQ(s.network.rbc_of.back(), 50u);
}

TEST(ShippedScenarioValues, AnRbcIndexAboveTheTrainCountIsRejected) {
  try {
    load_scenario_text(many_followers(20) + "network:\n  model: gsmr\n  rbc_of: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 21]\n",
                       "rbc.yaml");
    FAIL() << "accepted";
  } catch (const ValidationError& e) {
    EXPECT_STREQ(e.what(), "rbc.yaml:27:72: error: network.rbc_of[20] = 21 is out of range; expected an integer in [0, 20]");
  }
}

}  // namespace
}  // namespace railcosim::scenarios
