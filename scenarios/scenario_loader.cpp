#include "scenarios/scenario_loader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "core/time.h"
#include "net/line_layout.h"
#include "net/topology.h"
#include "scenarios/network_elements.h"
#include "scenarios/platoons.h"
#include "scenarios/overrides.h"
#include "scenarios/parameter_archives.h"
#include "scenarios/scenario_parameters.h"
#include "scenarios/sha256.h"
#include "scenarios/yaml_emitter.h"
#include "scenarios/yaml_reader.h"
#include "trains/leader_profile.h"

namespace railcosim::scenarios {
namespace {

namespace fs = std::filesystem;

// Simulated time is whole nanoseconds in an int64 (core/time.h, about +-292 years). Every time a
// file gives (s) must fit with room for sums (start + duration): at most kMaxTime_s (about 31.7
// years; 2e9 s = 2e18 ns still fits), and a positive time must be at least 1 ns.
constexpr double kMaxTime_s = 1e9;
constexpr Range kTime = Range::closed(0.0, kMaxTime_s);               // [0, 1e9] s
constexpr Range kPositiveTime = Range::open_closed(0.0, kMaxTime_s);  // (0, 1e9] s
constexpr double kMaxLeaderSpeed = 150.0;                             // m/s, as trains.leader.velocity

std::int64_t ns_of(double seconds) { return core::Time::from_seconds(seconds).ns(); }

std::string short_text(double v) {  // for messages: 6 significant digits
  std::ostringstream out;
  out << v;
  return out.str();
}

// A positive time that rounds to 0 ns would be a zero period or window in the run.
void require_nanosecond(const YamlNode& node, const std::string& path, double seconds) {
  if (ns_of(seconds) <= 0) {
    fail(node.mark, path + " = " + node.scalar + " s rounds to 0 ns (simulated time is whole nanoseconds)",
         "expected a time >= 1e-9 s");
  }
}

std::string read_bytes(const std::string& path) {
  return read_yaml_file(path, SourceMark{path, 1, 1}, "'" + path + "'");
}

// Resolves `base:` recursively. `stack` holds the files being read (cycle detection).
YamlNode resolve(YamlNode tree, const std::string& file, std::vector<std::string>& stack,
                 std::vector<std::string>* sources, std::string* bytes) {
  if (tree.kind == YamlNode::Kind::null) {
    fail(SourceMark{file, 1, 1}, "the scenario is empty", "expected a mapping with at least 'simulation' and 'trains'");
  }
  YamlNode merged;
  bool has_base = false;
  if (tree.kind == YamlNode::Kind::map) {
    if (const YamlNode* base = tree.find("base")) {
      has_base = true;
      const std::string rel = read_string(*base, "base");
      fs::path base_path = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(file).parent_path() / rel;
      base_path = base_path.lexically_normal();
      std::error_code ec;
      const std::string canonical = fs::weakly_canonical(base_path, ec).string();
      if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
        fail(base->mark, "base '" + rel + "' leads back to a file already being read (a cycle)",
             "expected a chain of base files that ends");
      }
      if (!fs::exists(base_path, ec)) {
        fail(base->mark, "base file '" + rel + "' does not exist (looked for " + base_path.string() + ")",
             "expected a path relative to this file's folder");
      }
      stack.push_back(canonical);
      // Only a regular file of bounded size: a directory, device, FIFO or socket is refused by name.
      YamlNode base_tree = parse_yaml(
          read_yaml_file(base_path.string(), base->mark, "base file '" + rel + "'", " (looked for " + base_path.string() + ")"),
          base_path.string());
      merged = resolve(std::move(base_tree), base_path.string(), stack, sources, bytes);
      stack.pop_back();
    }
  }
  if (sources) sources->push_back(file);
  if (bytes) *bytes += read_bytes(file);
  if (!has_base) return tree;
  tree.erase("base");
  return merge_yaml(std::move(merged), tree);
}

// ---- sections ---------------------------------------------------------------------------------
// The readers of the sections a platoons[] entry may hold take `in`, the mapping the section is a
// key of (the top level, or the entry), and name every key through it: in.path_of("trains") is
// "trains" at the top level and "platoons[3].trains" in the fourth platoon, so a message says
// which platoon it is about (the file:line:col alone did not tell 20 platoons apart).

// For a message that names no key: " in platoons[p].<section>" in a platoon, nothing at the top
// level (whose messages read as they always did).
std::string in_platoon(const Fields& in, std::string_view section) {
  return in.path().empty() ? std::string() : " in " + in.path_of(section);
}

VehicleParams read_vehicle(const YamlNode& node, const std::string& path, VehicleParams v) {
  read_declared(node, path, v);
  return v;
}

TrainSpec read_train(const YamlNode& node, const std::string& path, const std::string& name,
                     const VehicleParams& common) {
  Fields f(node, path, {"position", "velocity", "vehicle"});
  TrainSpec t;
  t.name = name;
  t.position_m = f.required_number("position", Range::any(), "m");
  t.velocity_mps = f.required_number("velocity", Range::closed(0.0, 150.0), "m/s");
  t.vehicle = f.has("vehicle") ? read_vehicle(*f.get("vehicle"), f.path_of("vehicle"), common) : common;
  return t;
}

void read_trains(const YamlNode& node, const Fields& in, Scenario& s) {
  KeysArchive keys;
  describe_trains(keys, s);
  keys.keys.insert(keys.keys.end(), {"vehicle", "leader", "followers"});
  Fields f(node, in.path_of("trains"), keys.keys);
  ReadArchive read(f);
  describe_trains(read, s);
  VehicleParams common;
  if (const YamlNode* v = f.get("vehicle")) common = read_vehicle(*v, f.path_of("vehicle"), common);
  s.leader = read_train(f.require("leader", "a mapping with position and velocity"), f.path_of("leader"), "leader", common);
  const YamlNode& followers = f.require("followers", "a list of followers, each with position and velocity");
  const std::string list = f.path_of("followers");
  const auto& items = read_list(followers, list);
  if (items.empty()) fail(followers.mark, list + " has 0 entries", "expected at least one follower");
  for (std::size_t i = 0; i < items.size(); ++i) {
    s.followers.push_back(read_train(items[i], list + "[" + std::to_string(i) + "]",
                                     node_name(static_cast<std::uint32_t>(i + 1)), common));
  }
}

void read_simulation(const YamlNode& node, Scenario& s) {
  const Fields f = read_declared(node, "simulation", s.simulation);
  const SourceMark& at = f.has("sampling_period") ? f.get("sampling_period")->mark : node.mark;
  if (s.simulation.sampling_period_s > s.simulation.duration_s) {
    if (!f.has("sampling_period")) {  // the default does not fit: say so at the mapping that lacks the key
      fail(at, "the default simulation.sampling_period " + short_text(s.simulation.sampling_period_s) +
                   " s is longer than simulation.duration (" + short_text(s.simulation.duration_s) + " s)",
           "give simulation.sampling_period (s, >= 1e-6 and <= duration)");
    }
    fail(at, "simulation.sampling_period is longer than the run", "expected a sampling period <= simulation.duration");
  }
  if (s.simulation.sampling_period_s < 1e-6) {
    fail(at, "simulation.sampling_period is below 1 microsecond", "expected a sampling period >= 1e-6 s");
  }
}

void read_line(const YamlNode& node, Scenario& s) {
  const auto& items = read_list(node, "line");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = "line[" + std::to_string(i) + "]";
    Fields e(items[i], path, {"from", "to", "gradient", "curve_radius", "tunnel_length"});
    LineSection sec;
    sec.from_m = e.required_number("from", Range::any(), "m");
    sec.to_m = e.required_number("to", Range::any(), "m");
    if (!(sec.to_m > sec.from_m)) fail(e.get("to")->mark, path + ".to is not after .from", "expected to > from (m)");
    if (!s.line.empty() && sec.from_m < s.line.back().to_m) {
      fail(e.get("from")->mark, path + " overlaps the previous section",
           "expected sections sorted by position and not overlapping (from >= previous to)");
    }
    sec.gradient_permille = e.number("gradient", Range::closed(-50.0, 50.0), "per mille, positive uphill", 0.0);
    sec.curve_radius_m = e.number("curve_radius", Range::closed(0.0, 1e6), "m, 0 = straight", 0.0);
    if (sec.curve_radius_m > 0.0 && sec.curve_radius_m < 100.0) {
      fail(e.get("curve_radius")->mark, path + ".curve_radius is below 100 m", "expected 0 (straight) or a radius >= 100 m");
    }
    sec.tunnel_length_m = e.number("tunnel_length", Range::closed(0.0, 1e5), "m, 0 = open air", 0.0);
    s.line.push_back(sec);
  }
}

void read_leader_profile(const YamlNode& node, const Fields& in, Scenario& s) {
  Fields f(node, in.path_of("leader_profile"), {"phases", "speed_table"});
  if (f.has("phases") && f.has("speed_table")) {
    fail(f.key_mark("speed_table"), f.path() + " has both phases and speed_table",
         "expected exactly one of them");
  }
  if (const YamlNode* phases = f.get("phases")) {
    const auto& items = read_list(*phases, f.path_of("phases"));
    double v = s.leader.velocity_mps;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string path = f.path_of("phases") + "[" + std::to_string(i) + "]";
      const YamlNode* kind_node = items[i].kind == YamlNode::Kind::map ? items[i].find("phase") : nullptr;
      const std::string kind =
          kind_node ? read_choice(*kind_node, path + ".phase", {"cruise", "traction", "coast", "braking"}) : "";
      std::vector<std::string> allowed{"phase", "duration"};
      if (kind != "cruise") allowed.push_back("accel");
      Fields e(items[i], path, allowed);
      e.require("phase", "one of: cruise, traction, coast, braking");
      LeaderPhase p;
      p.duration_s = e.required_number("duration", kPositiveTime, "s");
      require_nanosecond(*e.get("duration"), path + ".duration", p.duration_s);
      if (kind == "cruise") p.kind = LeaderPhase::Kind::cruise;
      if (kind == "traction") {
        p.kind = LeaderPhase::Kind::traction;
        p.accel_mps2 = e.required_number("accel", Range::open_closed(0.0, 2.0), "m/s^2");
      }
      if (kind == "coast") {
        p.kind = LeaderPhase::Kind::coast;
        p.accel_mps2 = e.required_number("accel", Range::closed(-0.5, 0.0), "m/s^2");
      }
      if (kind == "braking") {
        p.kind = LeaderPhase::Kind::braking;
        p.accel_mps2 = e.required_number("accel", Range{-2.0, 0.0, false, true}, "m/s^2");
      }
      v += p.accel_mps2 * p.duration_s;
      if (v < -1e-9) {
        fail(items[i].mark, path + " would make the leader's speed negative (" + std::to_string(v) + " m/s)",
             "expected a shorter phase or a smaller deceleration");
      }
      s.leader_profile.phases.push_back(p);
    }
  }
  if (const YamlNode* table = f.get("speed_table")) {
    const auto& rows = read_list(*table, f.path_of("speed_table"));
    double t_prev = 0.0;
    double v_prev = s.leader.velocity_mps;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const std::string path = f.path_of("speed_table") + "[" + std::to_string(i) + "]";
      const auto tv = read_numbers(rows[i], path, 2, kTime, "[t s, v m/s]");
      if (i == 0 && (tv[0] != 0.0 || std::abs(tv[1] - s.leader.velocity_mps) > 1e-9)) {
        fail(rows[i].mark, path + " is not [0, " + in.path_of("trains") + ".leader.velocity]",
             "expected the table to start at t = 0 with the leader's initial velocity");
      }
      if (i == 0) continue;
      if (!(tv[0] > t_prev)) fail(rows[i].mark, path + " does not come after the previous row", "expected strictly increasing times");
      LeaderPhase p;
      p.duration_s = tv[0] - t_prev;
      p.accel_mps2 = (tv[1] - v_prev) / p.duration_s;
      p.kind = p.accel_mps2 > 0 ? LeaderPhase::Kind::traction
               : p.accel_mps2 < 0 ? LeaderPhase::Kind::braking
                                  : LeaderPhase::Kind::cruise;
      s.leader_profile.phases.push_back(p);
      t_prev = tv[0];
      v_prev = tv[1];
    }
  }
}

std::uint32_t read_train_index(const YamlNode& node, const std::string& path, const Scenario& s) {
  return static_cast<std::uint32_t>(read_integer(node, path, 1, static_cast<std::int64_t>(s.followers.size())));
}

void read_gusts(const YamlNode& node, const Fields& in, Scenario& s) {
  const auto& items = read_list(node, in.path_of("gusts"));
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = in.path_of("gusts") + "[" + std::to_string(i) + "]";
    const YamlNode* model_node = items[i].kind == YamlNode::Kind::map ? items[i].find("model") : nullptr;
    const std::string model = model_node ? read_choice(*model_node, path + ".model", {"harmonic", "one_minus_cos"}) : "harmonic";
    Fields e(items[i], path,
             model == "harmonic" ? std::vector<std::string>{"train", "model", "frequency", "state"}
                                 : std::vector<std::string>{"train", "model", "amplitude", "start", "end"});
    Gust g;
    g.train = read_train_index(e.require("train", "a follower index 1..N"), path + ".train", s);
    if (model == "harmonic") {
      for (const Gust& other : s.gusts) {
        if (other.model == Gust::Model::harmonic && other.train == g.train) {
          fail(e.get("train")->mark,
               "train " + std::to_string(g.train) + " already has a harmonic gust" + in_platoon(in, "gusts"),
               "expected at most one harmonic gust per train (its disturbance observer is built for one frequency)");
        }
      }
      g.model = Gust::Model::harmonic;
      g.frequency_rad_s = e.required_number("frequency", Range::positive(), "rad/s");
      g.initial_state = read_numbers(e.require("state", "the initial disturbance state d(0), two numbers"),
                                     path + ".state", 2, Range::any());
    } else {
      g.model = Gust::Model::one_minus_cos;
      g.amplitude_n = e.required_number("amplitude", Range::closed(-1e7, 1e7), "N");
      g.start_s = e.required_number("start", kTime, "s");
      g.end_s = e.required_number("end", kTime, "s");
      if (!(g.end_s > g.start_s)) fail(e.get("end")->mark, path + ".end is not after .start", "expected end > start (s)");
    }
    s.gusts.push_back(g);
  }
}

void read_topology(const YamlNode& node, const Fields& in, Scenario& s) {
  if (node.kind == YamlNode::Kind::scalar) {
    const std::string kind = read_choice(node, in.path_of("topology"), {"chain", "star", "all-listen-to-leader"});
    s.topology.kind = kind == "chain" ? TopologySpec::Kind::chain : TopologySpec::Kind::star;
    return;
  }
  Fields f(node, in.path_of("topology"), {"adjacency"});
  const std::size_t n = s.followers.size();
  const YamlNode& adj = f.require("adjacency", "N rows of N+1 entries 0/1 (column 0 = the leader)");
  const auto& rows = read_list(adj, f.path_of("adjacency"));
  if (rows.size() != n) {
    fail(adj.mark, f.path_of("adjacency") + " has " + std::to_string(rows.size()) + " rows",
         "expected one row per follower (" + std::to_string(n) + ")");
  }
  s.topology.kind = TopologySpec::Kind::explicit_adjacency;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string path = f.path_of("adjacency") + "[" + std::to_string(i) + "]";
    const auto& cells = read_list(rows[i], path);
    if (cells.size() != n + 1) {
      fail(rows[i].mark, path + " has " + std::to_string(cells.size()) + " entries",
           "expected " + std::to_string(n + 1) + " entries (leader column, then followers 1.." + std::to_string(n) + ")");
    }
    std::vector<int> row;
    for (std::size_t j = 0; j < cells.size(); ++j) {
      row.push_back(static_cast<int>(read_integer(cells[j], path + "[" + std::to_string(j) + "]", 0, 1)));
    }
    if (row[i + 1] != 0) {
      fail(cells[i + 1].mark, "follower " + std::to_string(i + 1) + " listens to itself" + in_platoon(in, "topology"),
           "expected 0 on the diagonal");
    }
    s.topology.adjacency.push_back(row);
  }
  const std::string unreachable = net::Topology(s.topology.adjacency).unreachable_followers();
  if (!unreachable.empty()) {
    const std::string topology = in.path().empty() ? std::string("this topology") : f.path();
    fail(adj.mark, "in " + topology + " the leader cannot reach follower(s) " + unreachable,
         "expected every follower to have a path from the leader (a 1 in column 0 or in the column of a reachable follower)");
  }
}

void read_controller(const YamlNode& node, const Fields& in, Scenario& s) {
  auto& c = s.controller;
  const Fields f = read_declared(node, in.path_of("controller"), c, {"C", "D", "E", "F"});
  // Only a key given in this section: one inherited from the top level was checked there.
  const auto nanoseconds = [&](const char* key, double seconds) {
    if (const YamlNode* v = f.get(key)) require_nanosecond(*v, f.path_of(key), seconds);
  };
  if (c.leader_heartbeat_s) nanoseconds("leader_heartbeat", *c.leader_heartbeat_s);
  // 0 switches these two off; a positive value must be at least 1 ns.
  if (c.max_sample_age_s && *c.max_sample_age_s > 0) nanoseconds("max_sample_age", *c.max_sample_age_s);
  if (c.follower_heartbeat_s && *c.follower_heartbeat_s > 0) nanoseconds("follower_heartbeat", *c.follower_heartbeat_s);
  if (const YamlNode* v = f.get("C")) c.c = read_numbers(*v, f.path_of("C"), 2, Range::any());
  if (const YamlNode* v = f.get("D")) c.d = read_matrix(*v, f.path_of("D"), 2, 2);
  if (const YamlNode* v = f.get("E")) c.e = read_matrix(*v, f.path_of("E"), 2, 2);
  if (const YamlNode* v = f.get("F")) c.f = read_numbers(*v, f.path_of("F"), 2, Range::any());
}

void read_amets(const YamlNode& node, const Fields& in, Scenario& s) {
  auto& a = s.amets;
  const Fields f = read_declared(node, in.path_of("amets"), a);
  if (const YamlNode* w = f.get("weights")) {
    double sum = 0.0;
    for (double x : a.weights) sum += x;
    if (std::abs(sum - 1.0) > 1e-9) {
      fail(w->mark, f.path_of("weights") + " sum to " + std::to_string(sum), "expected positive weights that sum to 1");
    }
    if (a.weights.size() > 16) fail(w->mark, f.path_of("weights") + " has more than 16 entries", "expected a memory of 1 to 16 samples");
  }
  if (a.rho_min > a.rho_max) {
    fail(f.has("rho_min") ? f.get("rho_min")->mark : f.get("rho_max")->mark,
         f.path_of("rho_min") + " is above " + f.path_of("rho_max"),
         "expected 0 < rho_min <= rho_max <= 1");
  }
}

void read_lmi(const YamlNode& node, Scenario& s) {
  const Fields f = read_declared(node, "lmi", s.lmi);
  if (!(s.lmi.sigma < s.lmi.epsilon)) {
    fail(f.has("sigma") ? f.get("sigma")->mark : node.mark, "lmi.sigma is not below lmi.epsilon",
         "expected 0 < sigma < epsilon (condition (31))");
  }
}

void read_gains(const YamlNode& node, const Fields& in, Scenario& s) {
  if (node.kind == YamlNode::Kind::scalar) {
    read_choice(node, in.path_of("gains"), {"synthesize"});
    s.gains.synthesize = true;
    return;
  }
  Fields f(node, in.path_of("gains"), {"L", "K"});
  s.gains.synthesize = false;
  s.gains.l = read_numbers(f.require("L", "the observer gain L, two numbers"), f.path_of("L"), 2, Range::any());
  s.gains.k = read_numbers(f.require("K", "the controller gain K, two numbers"), f.path_of("K"), 2, Range::any());
}

void read_detector(const YamlNode& node, Scenario& s) {
  auto& d = s.detector;
  d.guard_s = s.simulation.sampling_period_s;  // the default: one sampling period
  const Fields f = read_declared(node, "detector", d);
  for (const char* key : {"period", "guard"}) {  // declared in net/ as > 0 and >= 0: bound them to simulated time
    if (const YamlNode* v = f.get(key)) {
      read_number(*v, f.path_of(key), std::string(key) == "period" ? kPositiveTime : kTime, "s");
    }
  }
  if (ns_of(d.guard_s) < ns_of(s.simulation.sampling_period_s)) {
    fail(f.get("guard")->mark, "detector.guard is shorter than simulation.sampling_period",
         "expected guard >= sampling_period (a value delivered at t is seen at the next sampling instant)");
  }
}

// Where the cells of a network.line layout are (its length or cells read, and within kMaxCells).
net::LineCoverage line_coverage(const LineLayoutSpec& l) {
  if (l.cells.empty()) return net::LineCoverage::regular(l.length_m, l.cell_spacing_m, l.cell_overlap_m);
  std::vector<net::LineLayout::Cell> cells;
  for (const auto& c : l.cells) cells.push_back({c.at(0), c.at(1)});
  return net::LineCoverage::explicit_cells(std::move(cells));
}

// network.line: cells and RBC areas by kilometre posts (net/line_layout.h).
void read_network_line(const YamlNode& node, Scenario& s) {
  const std::string path = "network.line";
  Fields f(node, path, {"length", "cell_spacing", "cell_overlap", "cells", "rbc_borders", "rbc_announce",
                        "session_setup", "cell_handover_gap", "radios", "check_period"});
  LineLayoutSpec& l = s.network.line;
  l.enabled = true;
  l.cell_spacing_m = f.number("cell_spacing", Range::open_closed(0.0, 1e6), "m", l.cell_spacing_m);
  l.cell_overlap_m = f.number("cell_overlap", Range::closed(0.0, 1e6), "m", l.cell_overlap_m);
  if (!(l.cell_overlap_m < l.cell_spacing_m)) {
    fail(f.get("cell_overlap")->mark, path + ".cell_overlap is not below cell_spacing", "expected 0 <= cell_overlap < cell_spacing (m)");
  }
  constexpr std::size_t kMaxCells = net::LineLayout::kMaxCells;
  if (const YamlNode* c = f.get("cells")) {
    const auto& items = read_list(*c, path + ".cells");
    if (items.empty()) fail(c->mark, path + ".cells has 0 entries", "expected [from, to] per cell (m)");
    if (items.size() > kMaxCells) {
      fail(c->mark, path + ".cells has " + std::to_string(items.size()) + " entries",
           "expected at most " + std::to_string(kMaxCells) + " cells (net::LineLayout::kMaxCells)");
    }
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string p = path + ".cells[" + std::to_string(i) + "]";
      std::vector<double> ft = read_numbers(items[i], p, 2, Range::any(), "m");
      if (!(ft[1] > ft[0])) fail(items[i].mark, p + " ends before it starts", "expected [from, to] with to > from (m)");
      l.cells.push_back(ft);
    }
    if (f.has("length")) fail(f.get("length")->mark, path + " gives both length and cells", "expected one of length (regular cells) and cells");
  } else {
    l.length_m = f.required_number("length", Range::open_closed(0.0, 1e8), "m");
    // Counted before anything is built per cell (network_elements() names each one).
    const double cells = net::LineLayout::regular_count(l.length_m, l.cell_spacing_m);
    if (!(cells >= 1.0 && cells <= static_cast<double>(kMaxCells))) {  // 0: a length of 1e-320 m
      fail(f.get("length")->mark,
           path + ".length / cell_spacing gives " + short_text(cells) + " cells (" + short_text(l.length_m) + " m / " +
               short_text(l.cell_spacing_m) + " m)",
           "expected 1 to " + std::to_string(kMaxCells) + " cells: a larger cell_spacing or a shorter length");
    }
  }
  // Borders inside the line: one outside it would make an RBC area no cell reaches (or none at all).
  const net::LineCoverage cover = line_coverage(l);
  const double start = cover.ranges().front().from_m, end = cover.ranges().back().to_m;
  const double border_lo = l.cells.empty() ? 0.0 : start, border_hi = l.cells.empty() ? l.length_m : end;
  const std::string inside = l.cells.empty() ? "(0, length) = (0, " + short_text(border_hi) + ") m"
                                             : "(" + short_text(border_lo) + ", " + short_text(border_hi) + ") m, from the first cell's start to the last cell's end";
  if (const YamlNode* b = f.get("rbc_borders")) {
    const std::string bp = path + ".rbc_borders";
    const auto& items = read_list(*b, bp);  // [] = no border: one RBC
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string p = bp + "[" + std::to_string(i) + "]";
      l.rbc_borders_m.push_back(read_number(items[i], p, Range::any(), "m"));
      if (!(l.rbc_borders_m[i] > border_lo && l.rbc_borders_m[i] < border_hi)) {
        fail(items[i].mark, p + " = " + short_text(l.rbc_borders_m[i]) + " m is outside the line",
             "expected a border inside the line, in " + inside);
      }
      if (i > 0 && !(l.rbc_borders_m[i] > l.rbc_borders_m[i - 1])) {
        fail(items[i].mark, bp + " is not ascending", "expected borders in increasing order (m)");
      }
    }
  }
  l.rbc_announce_m = f.number("rbc_announce", Range::closed(0.0, 1e6), "m", l.rbc_announce_m);
  l.session_setup_s = f.number("session_setup", kTime, "s", l.session_setup_s);
  l.cell_handover_gap_s = f.number("cell_handover_gap", kTime, "s", l.cell_handover_gap_s);
  l.radios = static_cast<std::uint32_t>(f.integer("radios", 1, 2, l.radios));
  l.check_period_s = f.number("check_period", kPositiveTime, "s", l.check_period_s);
  require_nanosecond(f.has("check_period") ? *f.get("check_period") : node, path + ".check_period", l.check_period_s);
}

void read_network(const YamlNode& node, Scenario& s) {
  const YamlNode* model_node = node.kind == YamlNode::Kind::map ? node.find("model") : nullptr;
  const std::string model = model_node ? read_choice(*model_node, "network.model", {"ideal", "gsmr"}) : "ideal";
  auto& n = s.network;
  if (const YamlNode* l = node.kind == YamlNode::Kind::map ? node.find("line") : nullptr) read_network_line(*l, s);
  if (model != "gsmr") {
    Fields f(node, "network", {"model", "line"});
    n.model = model;
    return;
  }
  const Fields f = read_declared(node, "network", n, {"cells", "core_links", "rbc_of", "line"});
  if (n.line.enabled) {
    for (const char* key : {"cells", "rbc_of"}) {
      if (f.has(key)) {
        fail(f.get(key)->mark, std::string("network.") + key + " is given with network.line",
             "expected one of them: network.line lays the cells and RBC areas out by position");
      }
    }
  }
  // The model takes whole bit/s (net::GsmrConfig::radio_rate_bps, rounded): a rate that rounds to
  // 0 would mean "unlimited", the opposite of what was asked.
  if (n.radio_rate_bps && *n.radio_rate_bps > 0.0 && *n.radio_rate_bps < 1.0) {
    const YamlNode* v = f.get("radio_rate");
    fail(v->mark, "network.radio_rate = " + v->scalar + " bit/s rounds to 0, which means unlimited",
         "expected 0 (unlimited) or a rate >= 1 bit/s");
  }
  const auto nodes = static_cast<std::int64_t>(total_trains(s));
  std::uint32_t rbcs = n.line.enabled ? static_cast<std::uint32_t>(n.line.rbc_borders_m.size() + 1) : 1;
  if (const YamlNode* r = f.get("rbc_of")) {
    const auto& items = read_list(*r, "network.rbc_of");
    if (static_cast<std::int64_t>(items.size()) != nodes) {
      fail(r->mark, "network.rbc_of has " + std::to_string(items.size()) + " entries",
           "expected one RBC index per train, leader first (" + std::to_string(nodes) + ")");
    }
    for (std::size_t i = 0; i < items.size(); ++i) {
      // Up to one RBC per train (or 16, the former limit, for small fleets).
      n.rbc_of.push_back(static_cast<std::uint32_t>(
          read_integer(items[i], "network.rbc_of[" + std::to_string(i) + "]", 0, std::max<std::int64_t>(15, nodes - 1))));
      rbcs = std::max(rbcs, n.rbc_of.back() + 1);
    }
  }
  if (const YamlNode* c = f.get("core_links")) {
    const auto& items = read_list(*c, "network.core_links");
    for (std::size_t i = 0; i < items.size(); ++i) {
      n.core_links.push_back(static_cast<std::uint32_t>(
          read_integer(items[i], "network.core_links[" + std::to_string(i) + "]", 0, rbcs - 1)));
    }
    std::vector<bool> linked(rbcs, false);
    for (std::uint32_t rbc : n.core_links) linked[rbc] = true;
    for (std::uint32_t r = 0; r < rbcs; ++r) {
      if (!linked[r]) {
        fail(c->mark, "RBC " + std::to_string(r) + " has no core link", "expected at least one core link per RBC used in network.rbc_of");
      }
    }
  }
  if (const YamlNode* c = f.get("cells")) {
    if (c->kind == YamlNode::Kind::scalar) {
      n.cell_layout = read_choice(*c, "network.cells", {"single", "interleaved"});
    } else {
      n.cell_layout = "explicit";
      const auto& items = read_list(*c, "network.cells");
      std::vector<bool> covered(static_cast<std::size_t>(nodes), false);
      for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string path = "network.cells[" + std::to_string(i) + "]";
        std::vector<std::uint32_t> covers;
        for (std::size_t k = 0; k < read_list(items[i], path).size(); ++k) {
          covers.push_back(static_cast<std::uint32_t>(read_integer(items[i].items[k], path + "[" + std::to_string(k) + "]", 0, nodes - 1)));
          covered[covers.back()] = true;
        }
        n.cells.push_back(covers);
      }
      for (std::size_t t = 0; t < covered.size(); ++t) {
        if (!covered[t]) {
          fail(c->mark, "no cell covers train " + std::to_string(t) + (t == 0 ? " (the leader)" : ""),
               "expected every train 0.." + std::to_string(nodes - 1) + " in at least one cell's list");
        }
      }
    }
  }
}

// Every train starts inside a cell of network.line (the run needs a serving cell from t = 0,
// net/line_handover.h). The error is at the train's position and names its global id.
void check_line_start_positions(const Fields& top, const Scenario& s) {
  const LineLayoutSpec& l = s.network.line;
  if (!l.enabled) return;
  const net::LineCoverage cover = line_coverage(l);
  const std::vector<net::NodeId> offsets = platoon_offsets(s);
  const YamlNode* platoons = top.get("platoons");
  for (std::size_t p = 0; p < platoon_count(s); ++p) {
    const std::string prefix = platoons ? "platoons[" + std::to_string(p) + "].trains" : std::string("trains");
    const YamlNode* trains = platoons ? platoons->items[p].find("trains") : top.get("trains");
    const TrainSpec& leader = s.platoons.empty() ? s.leader : s.platoons[p].leader;
    const std::vector<TrainSpec>& followers = s.platoons.empty() ? s.followers : s.platoons[p].followers;
    for (std::size_t i = 0; i <= followers.size(); ++i) {
      const double x = i == 0 ? leader.position_m : followers[i - 1].position_m;
      if (cover.covers(x)) continue;
      const std::string at = i == 0 ? ".leader" : ".followers[" + std::to_string(i - 1) + "]";
      const YamlNode* train = trains ? (i == 0 ? trains->find("leader") : &trains->find("followers")->items[i - 1]) : nullptr;
      const YamlNode* position = train ? train->find("position") : nullptr;
      const std::uint32_t id = offsets[p] + static_cast<std::uint32_t>(i);
      fail(position ? position->mark : top.node().mark,
           prefix + at + ".position " + short_text(x) + " m of train " + std::to_string(id) +
               (id == 0 ? " (the leader)" : "") + " is covered by no cell of network.line",
           "expected every train to start inside the cells, " + cover.ranges_text() +
               (l.cells.empty() ? " (network.line.length, cell_overlap)" : " (network.line.cells)"));
    }
  }
}

// "section:<from>-<to>" (m, from < to): a stretch of a network.line layout.
bool is_section(const std::string& target, double* from = nullptr, double* to = nullptr) {
  if (target.rfind("section:", 0) != 0) return false;
  const std::string rest = target.substr(8);
  const auto dash = rest.find('-', 1);
  if (dash == std::string::npos) return false;
  double a = 0, b = 0;
  const char* s1 = rest.data();
  const auto r1 = std::from_chars(s1, s1 + dash, a);
  const auto r2 = std::from_chars(s1 + dash + 1, s1 + rest.size(), b);
  if (r1.ec != std::errc() || r1.ptr != s1 + dash || r2.ec != std::errc() || r2.ptr != s1 + rest.size() || !(b > a)) return false;
  if (!std::isfinite(a) || !std::isfinite(b)) return false;  // from_chars reads "inf" and "nan"
  if (from) *from = a;
  if (to) *to = b;
  return true;
}

std::string read_target(const YamlNode& node, const std::string& path, const std::vector<std::string>& elements,
                        const LineLayoutSpec& line) {
  const std::string target = read_string(node, path);
  if (std::find(elements.begin(), elements.end(), target) != elements.end()) return target;
  if (target.rfind("section:", 0) == 0) {
    double from = 0.0, to = 0.0;
    if (!is_section(target, &from, &to) || !line.enabled) {
      fail(node.mark, path + " '" + target + "' is no line section of this scenario",
           "expected section:<from>-<to> with finite positions in m, from < to, and a network.line layout");
    }
    const net::LineCoverage cover = line_coverage(line);
    if (!cover.meets(from, to)) {
      fail(node.mark, path + " '" + target + "' covers no cell of network.line",
           "expected a stretch that meets the cells, " + cover.ranges_text());
    }
    return target;
  }
  const std::string hint = did_you_mean(target, elements);
  fail(node.mark, path + " '" + target + "' does not exist in this scenario",
       hint.empty() ? "expected one of: " + join(elements) : "did you mean '" + hint + "'? expected one of: " + join(elements));
}

void read_attacks(const YamlNode& node, Scenario& s, const std::vector<std::string>& elements) {
  const auto& items = read_list(node, "attacks");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = "attacks[" + std::to_string(i) + "]";
    Fields e(items[i], path, {"target", "start", "end", "duration", "loss_probability"});
    AttackSpec a;
    a.target = read_target(e.require("target", "a network element such as radio:3"), path + ".target", elements, s.network.line);
    a.start_s = e.required_number("start", kTime, "s");
    // The window closes at `end`, or `duration` after `start` (an energy-limited attacker's
    // budget, which a campaign can sample): exactly one of the two.
    const std::string one_of = "expected exactly one of end (s, > start) and duration (s, > 0)";
    if (e.has("end") && e.has("duration")) {  // at the second of the two (a --set one is added last)
      const auto& keys = e.node().keys;
      const bool end_first = std::find(keys.begin(), keys.end(), "end") < std::find(keys.begin(), keys.end(), "duration");
      fail(e.key_mark(end_first ? "duration" : "end"), path + " gives both end and duration", one_of);
    }
    if (!e.has("end") && !e.has("duration")) fail(items[i].mark, path + " has neither end nor duration", one_of);
    if (e.has("duration")) {
      a.end_s = a.start_s + e.required_number("duration", kPositiveTime, "s");
    } else {
      a.end_s = e.required_number("end", kTime, "s");
      if (!(a.end_s > a.start_s)) fail(e.get("end")->mark, path + ".end is not after .start", "expected end > start (s)");
    }
    if (ns_of(a.end_s) <= ns_of(a.start_s)) {  // the network needs start < end in whole ns
      fail(e.get(e.has("end") ? "end" : "duration")->mark,
           path + " is shorter than 1 ns (simulated time is whole nanoseconds)", "expected end - start >= 1e-9 s");
    }
    a.loss_probability = e.number("loss_probability", Range::open_closed(0.0, 1.0), "", a.loss_probability);
    s.attacks.push_back(a);
  }
}

// The parameters a timeline `set` may change during a run (trains::Fleet::set_amets). Everything
// else is built into the models at the start (gains, observers, h, τ_I, the network) and is
// rejected here.
const std::vector<std::string> kSettable = {"amets.rho_min", "amets.rho_max", "amets.gamma",
                                            "amets.weights", "amets.threshold", "amets.attack_period"};

std::string number_text(double v) {  // shortest text that reads back as v
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

// Reads the value of a `set` into `a` and applies it to `current` (the AMETS parameters in force
// from then on), checking the same cross-conditions as the amets section.
void read_set_value(const YamlNode& node, const std::string& path, const Scenario& s, TimelineAction& a,
                    AmetsParams& current) {
  const std::string& p = a.parameter;
  if (p == "amets.threshold") {
    a.word = read_choice(node, path, {"adaptive", "fixed"});
    a.value_text = a.word;
    current.fixed_threshold = a.word == "fixed";
    return;
  }
  if (p == "amets.weights") {
    a.values = read_numbers(node, path, 0, Range::positive());
    double sum = 0.0;
    for (double x : a.values) sum += x;
    if (std::abs(sum - 1.0) > 1e-9) fail(node.mark, path + " sums to " + std::to_string(sum), "expected positive weights that sum to 1");
    if (a.values.size() > 16) fail(node.mark, path + " has more than 16 entries", "expected a memory of 1 to 16 samples");
    for (double x : a.values) a.value_text += (a.value_text.empty() ? "" : " ") + number_text(x);
    current.weights = a.values;
    return;
  }
  if (p == "amets.rho_min" || p == "amets.rho_max") {
    a.value = read_number(node, path, Range::open_closed(0.0, 1.0));
    (p == "amets.rho_min" ? current.rho_min : current.rho_max) = a.value;
    if (current.rho_min > current.rho_max) {
      fail(node.mark, "after this set amets.rho_min (" + number_text(current.rho_min) + ") is above amets.rho_max (" +
                          number_text(current.rho_max) + ")",
           "expected 0 < rho_min <= rho_max <= 1 at every instant");
    }
  } else if (p == "amets.gamma") {
    a.value = read_number(node, path, Range::positive());
    current.gamma = a.value;
  } else {  // amets.attack_period
    a.value = read_number(node, path, kPositiveTime, "s");
    if (ns_of(a.value) < ns_of(s.simulation.sampling_period_s)) {
      fail(node.mark, path + " is shorter than simulation.sampling_period", "expected attack_period >= sampling_period (s)");
    }
    if (s.detector.enabled && !(a.value < s.detector.period_s)) {
      fail(node.mark, path + " is not below detector.period", "expected attack_period < period (the paper's vartheta < tau_I)");
    }
    current.attack_period_s = a.value;
  }
  a.value_text = number_text(a.value);
}

// A timeline action's follower: its train id as in the output files (with platoons the global id,
// offset(p) + i), its platoon and its index i within it.
struct TimelineTrain {
  std::uint32_t id = 0;
  std::size_t platoon = 0;
  std::uint32_t follower = 0;
};
TimelineTrain read_timeline_train(const YamlNode& node, const std::string& path, const Scenario& s) {
  if (s.platoons.empty()) {
    const std::uint32_t i = read_train_index(node, path, s);
    return {i, 0, i};
  }
  const auto last = static_cast<std::int64_t>(total_trains(s) - 1);
  const auto id = static_cast<std::uint32_t>(read_integer(node, path, 1, last));
  const std::vector<net::NodeId> offsets = platoon_offsets(s);
  const std::size_t p = static_cast<std::size_t>(std::upper_bound(offsets.begin(), offsets.end(), id) - offsets.begin()) - 1;
  if (id == offsets[p]) {
    fail(node.mark, path + " = " + std::to_string(id) + " is the leader of platoon '" + s.platoons[p].name + "'",
         "expected a follower's train id (with platoons the global id: platoon p's follower i is its leader's id + i)");
  }
  return {id, p, id - offsets[p]};
}

// With platoons, a timeline `set` changes every platoon's AMETS from its own values: the
// platoons after the first (read_set_value checks the first's) must hold rho_min <= rho_max too.
void check_set_for_platoons(const YamlNode& node, const Scenario& s, const TimelineAction& a,
                            std::vector<AmetsParams>& others) {
  const bool min = a.parameter == "amets.rho_min";
  if (!min && a.parameter != "amets.rho_max") return;  // the others have no cross-check
  for (std::size_t q = 0; q < others.size(); ++q) {
    AmetsParams& m = others[q];
    (min ? m.rho_min : m.rho_max) = a.value;
    if (m.rho_min > m.rho_max) {
      fail(node.mark, "after this set platoon '" + s.platoons[q + 1].name + "' has amets.rho_min (" +
                          number_text(m.rho_min) + ") above amets.rho_max (" + number_text(m.rho_max) + ")",
           "expected 0 < rho_min <= rho_max <= 1 at every instant, in every platoon");
    }
  }
}

void read_timeline(const YamlNode& node, Scenario& s, const std::vector<std::string>& elements) {
  const auto& items = read_list(node, "timeline");
  std::map<std::string, std::size_t> open_attacks;   // target -> index into s.attacks
  std::map<std::string, std::size_t> open_failures;  // target -> index into s.failures
  double last_at = 0.0;
  AmetsParams current = s.amets;  // in force after the `set` actions read so far
  std::vector<AmetsParams> other_platoons;  // the same for platoons[1..]
  for (std::size_t p = 1; p < s.platoons.size(); ++p) other_platoons.push_back(s.platoons[p].amets);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = "timeline[" + std::to_string(i) + "]";
    const YamlNode* action_node = items[i].kind == YamlNode::Kind::map ? items[i].find("action") : nullptr;
    const std::vector<std::string> actions{"leader_brake", "attack_start", "attack_end", "gust",
                                           "link_fail", "link_recover", "set"};
    const std::string action = action_node ? read_choice(*action_node, path + ".action", actions) : "";
    std::vector<std::string> allowed{"at", "action"};
    if (action == "leader_brake") allowed.insert(allowed.end(), {"speed", "decel"});
    if (action == "attack_start" || action == "attack_end" || action == "link_fail" || action == "link_recover") {
      allowed.push_back("target");
    }
    if (action == "gust") allowed.insert(allowed.end(), {"train", "amplitude", "duration"});
    if (action == "set") allowed.insert(allowed.end(), {"parameter", "value"});
    Fields e(items[i], path, allowed);
    e.require("action", "one of: " + join(actions));
    TimelineAction a;
    a.at_s = e.required_number("at", kTime, "s");
    if (a.at_s < last_at) fail(e.get("at")->mark, path + ".at is before the previous action", "expected actions in time order");
    if (a.at_s > s.simulation.duration_s) {
      fail(e.get("at")->mark, path + ".at is after the end of the run", "expected a time <= simulation.duration");
    }
    last_at = a.at_s;
    if (action == "leader_brake") {
      a.kind = TimelineAction::Kind::leader_brake;
      a.speed_mps = e.required_number("speed", Range::non_negative(), "m/s");
      a.decel_mps2 = e.required_number("decel", Range::open_closed(0.0, 2.0), "m/s^2");
    } else if (action == "attack_start" || action == "attack_end" || action == "link_fail" || action == "link_recover") {
      a.kind = action == "attack_start" ? TimelineAction::Kind::attack_start
               : action == "attack_end" ? TimelineAction::Kind::attack_end
               : action == "link_fail"  ? TimelineAction::Kind::link_fail
                                        : TimelineAction::Kind::link_recover;
      a.target = read_target(e.require("target", "a network element such as radio:3"), path + ".target", elements, s.network.line);
      // attack_start/attack_end and link_fail/link_recover open and close a window on a target;
      // the two pairs differ only in the list they fill and in their wording.
      const bool attack = a.kind == TimelineAction::Kind::attack_start || a.kind == TimelineAction::Kind::attack_end;
      const bool opens = a.kind == TimelineAction::Kind::attack_start || a.kind == TimelineAction::Kind::link_fail;
      auto& open = attack ? open_attacks : open_failures;
      std::vector<AttackSpec>& windows = attack ? s.attacks : s.failures;
      const std::string opener = attack ? "an attack_start" : "a link_fail";
      const std::string closer = attack ? "attack_end" : "link_recover";
      if (opens) {
        if (attack && ns_of(a.at_s) >= ns_of(s.simulation.duration_s)) {  // an empty window
          fail(e.get("at")->mark, path + " starts an attack at the end of the run", "expected at < simulation.duration");
        }
        if (open.count(a.target) != 0) {
          fail(e.get("target")->mark,
               attack ? "an attack on '" + a.target + "' is already running" : "'" + a.target + "' has already failed",
               "expected " + closer + " before a new " + opener.substr(opener.find(' ') + 1));
        }
        AttackSpec spec;
        spec.target = a.target;
        spec.start_s = a.at_s;
        spec.end_s = s.simulation.duration_s;
        open[a.target] = windows.size();
        windows.push_back(spec);
      } else {
        auto it = open.find(a.target);
        if (it == open.end()) {
          fail(e.get("target")->mark, closer + " on '" + a.target + "' without " + opener,
               "expected " + opener + " on the same target before");
        }
        if (attack && ns_of(a.at_s) <= ns_of(windows[it->second].start_s)) {
          fail(e.get("at")->mark, path + " ends the attack on '" + a.target + "' at the instant it started",
               "expected attack_end after its attack_start");
        }
        windows[it->second].end_s = a.at_s;
        open.erase(it);
      }
    } else if (action == "gust") {
      a.kind = TimelineAction::Kind::gust;
      const TimelineTrain at = read_timeline_train(e.require("train", "a follower's train id"), path + ".train", s);
      a.train = at.id;
      a.amplitude_n = e.required_number("amplitude", Range::closed(-1e7, 1e7), "N");
      a.duration_s = e.required_number("duration", kPositiveTime, "s");
      Gust g;
      g.train = at.follower;
      g.model = Gust::Model::one_minus_cos;
      g.amplitude_n = a.amplitude_n;
      g.start_s = a.at_s;
      g.end_s = a.at_s + a.duration_s;
      // With platoons the gust is its platoon's (s.gusts mirrors the first platoon's).
      if (!s.platoons.empty()) s.platoons[at.platoon].gusts.push_back(g);
      if (at.platoon == 0) s.gusts.push_back(g);
    } else if (action == "set") {
      a.kind = TimelineAction::Kind::set;
      a.parameter = read_choice(e.require("parameter", "one of: " + join(kSettable)), path + ".parameter", kSettable);
      const YamlNode& value = e.require("value", "the new value of " + a.parameter);
      read_set_value(value, path + ".value", s, a, current);
      check_set_for_platoons(value, s, a, other_platoons);
    }
    s.timeline.push_back(a);
  }
}

// outputs.record_period must be k * h, k >= 1, exactly on the nanosecond grid (trains::Fleet checks
// record_period % sampling_period == 0 ns). `given` is the record_period value in the file, or
// null when the default (0.1 s) applies: then the error is at `where`, the place that lacks the key.
void check_record_period(const Scenario& s, const YamlNode* given, const SourceMark& where) {
  const std::int64_t r = ns_of(s.outputs.record_period_s);
  const std::int64_t h = ns_of(s.simulation.sampling_period_s);
  if (r >= h && r % h == 0) return;
  const std::string h_text = "simulation.sampling_period (" + short_text(s.simulation.sampling_period_s) + " s)";
  if (given == nullptr) {
    fail(where, "the default outputs.record_period " + short_text(s.outputs.record_period_s) + " s is " +
                    (r < h ? "shorter than " : "not a whole multiple of ") + h_text,
         "give outputs.record_period (k * sampling_period, k >= 1)");
  }
  fail(given->mark, "outputs.record_period (" + given->scalar + " s) is not a whole multiple of " + h_text,
       "expected k * sampling_period with k >= 1");
}

void read_outputs(const YamlNode& node, Scenario& s) {
  const Fields f = read_declared(node, "outputs", s.outputs, {"files"});
  check_record_period(s, f.get("record_period"), node.mark);
  if (const YamlNode* files = f.get("files")) {
    s.outputs.timeseries = s.outputs.packets = s.outputs.events = false;
    const auto& items = read_list(*files, "outputs.files");
    for (std::size_t i = 0; i < items.size(); ++i) {
      const auto& words = scenario_param::kOutputFiles;
      const std::string name = read_choice(items[i], "outputs.files[" + std::to_string(i) + "]",
                                           {std::begin(words), std::end(words)});
      (name == "timeseries" ? s.outputs.timeseries : name == "packets" ? s.outputs.packets : s.outputs.events) = true;
    }
  }
}

void read_live(const YamlNode& node, Scenario& s) {
  Fields f(node, "live", {"floods", "late_tolerance", "max_wait", "control_deadline", "external_wait"});
  LiveSpec& l = s.live;
  const Range wall = Range::open_closed(0.0, 3600.0);
  l.late_tolerance_s = f.number("late_tolerance", Range::closed(0.0, 3600.0), "s", l.late_tolerance_s);
  l.max_wait_s = f.number("max_wait", wall, "s", l.max_wait_s);
  l.control_deadline_s = f.number("control_deadline", wall, "s", l.control_deadline_s);
  l.external_wait_s = f.number("external_wait", wall, "s", l.external_wait_s);
  const YamlNode* floods = f.get("floods");
  if (floods == nullptr) return;
  std::uint32_t rbcs = 1;
  for (std::uint32_t r : s.network.rbc_of) rbcs = std::max(rbcs, r + 1);
  const std::size_t n = s.followers.size();
  const auto& items = read_list(*floods, "live.floods");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = "live.floods[" + std::to_string(i) + "]";
    Fields e(items[i], path, {"target", "kind", "captured_at", "rate", "start", "duration", "max_datagrams", "seed"});
    FloodSpec fl;
    const std::string expected = "leader, train:1..train:" + std::to_string(n) + " or rbc:0..rbc:" + std::to_string(rbcs - 1);
    auto endpoint = [&](const YamlNode& node, const std::string& key) {
      const std::string name = read_string(node, path + "." + key);
      bool known = name == "leader";
      for (const char* kind : {"train:", "rbc:"}) {
        const std::string prefix = kind;
        if (name.rfind(prefix, 0) != 0) continue;
        const std::string digits = name.substr(prefix.size());
        const bool numeric = !digits.empty() && digits.size() < 10 && digits.find_first_not_of("0123456789") == std::string::npos;
        const unsigned long k = numeric ? std::stoul(digits) : 0;
        known = numeric && (prefix == "train:" ? k >= 1 && k <= n : k < rbcs);
      }
      if (!known) fail(node.mark, path + "." + key + " '" + name + "' is not an endpoint of this scenario", "expected " + expected);
      return name;
    };
    fl.target = endpoint(e.require("target", "an endpoint: leader, train:N or rbc:N"), "target");
    if (const YamlNode* k = e.get("kind")) fl.kind = read_choice(*k, path + ".kind", {"junk", "replay"});
    if (const YamlNode* c = e.get("captured_at")) {
      if (fl.kind != "replay") fail(c->mark, path + ".captured_at is given for a junk flood", "captured_at only with kind: replay");
      fl.captured_at = endpoint(*c, "captured_at");
    }
    fl.rate = e.required_number("rate", Range::open_closed(0.0, 1e6), "datagrams/s");
    fl.start_s = e.required_number("start", kTime, "s");
    // As for attacks: a flood that would begin after the run's end is a mistake, not a no-op.
    if (fl.start_s > s.simulation.duration_s) {
      fail(e.key_mark("start"), path + " starts after the end of the run", "expected start <= simulation.duration");
    }
    fl.duration_s = e.required_number("duration", Range::open_closed(0.0, 3600.0), "s");
    if (const YamlNode* m = e.get("max_datagrams")) {
      fl.max_datagrams = static_cast<std::uint64_t>(read_integer(*m, path + ".max_datagrams", 0, 100'000'000));
    }
    if (const YamlNode* sd = e.get("seed")) {
      fl.seed = static_cast<std::uint64_t>(read_integer(*sd, path + ".seed", 0, std::numeric_limits<std::int64_t>::max()));
    }
    l.floods.push_back(fl);
  }
}

// Where platoon p's amets.attack_period (ϑ) is given: its own amets section, else the top
// level's, which it inherits (without platoons, the top level's); node null: the default.
struct KeyOrigin {
  const YamlNode* node = nullptr;
  std::string path;
};
KeyOrigin attack_period_origin(const Fields& top, std::size_t p) {
  const auto in = [](const YamlNode* amets) { return amets && amets->is_map() ? amets->find("attack_period") : nullptr; };
  if (const YamlNode* platoons = top.get("platoons")) {
    if (const YamlNode* theta = in(platoons->items.at(p).find("amets"))) {
      return {theta, "platoons[" + std::to_string(p) + "].amets.attack_period"};
    }
  }
  return {in(top.get("amets")), "amets.attack_period"};
}

const AmetsParams& platoon_amets(const Scenario& s, std::size_t p) { return s.platoons.empty() ? s.amets : s.platoons[p].amets; }

// The periods trains::Fleet checks on the nanosecond grid: amets.attack_period (ϑ) >= h, in
// every platoon, and detector.period (τ_I) = k h. A default that does not fit is reported at the
// key that makes it not fit (simulation.sampling_period) or, failing that, at the mapping that
// lacks the key.
void check_periods(const Fields& top, const Scenario& s) {
  const std::int64_t h = ns_of(s.simulation.sampling_period_s);
  const YamlNode& sim = *top.get("simulation");
  const SourceMark& h_mark = sim.find("sampling_period") ? sim.find("sampling_period")->mark : sim.mark;
  const std::string h_text = "simulation.sampling_period (" + short_text(s.simulation.sampling_period_s) + " s)";
  for (std::size_t p = 0; p < platoon_count(s); ++p) {
    const double attack_period = platoon_amets(s, p).attack_period_s;
    if (ns_of(attack_period) >= h) continue;
    const KeyOrigin theta = attack_period_origin(top, p);
    if (theta.node == nullptr) {
      fail(h_mark, "the default amets.attack_period " + short_text(attack_period) + " s is shorter than " + h_text,
           "give amets.attack_period (s, >= sampling_period)");
    }
    fail(theta.node->mark, theta.path + " (" + theta.node->scalar + " s) is shorter than " + h_text,
         "expected attack_period >= sampling_period (s)");
  }
  if (!s.detector.enabled) return;
  const std::int64_t tau = ns_of(s.detector.period_s);
  if (tau >= h && tau % h == 0) return;
  const YamlNode* detector = top.get("detector");
  const YamlNode* period = detector && detector->is_map() ? detector->find("period") : nullptr;
  const std::string expected = "period = k * sampling_period (the followers relay at sampling instants)";
  if (period == nullptr) {
    fail(h_mark, "the default detector.period " + short_text(s.detector.period_s) + " s is not a whole multiple of " + h_text,
         "give detector.period (" + expected + ")");
  }
  fail(period->mark, "detector.period (" + period->scalar + " s) is not a whole multiple of " + h_text,
       "expected " + expected);
}

// The leader's speed over the whole profile, as the run builds it (scenarios/simulation.cpp: the
// phases, each timeline leader_brake cutting the profile at its instant): piecewise-constant
// accelerations, so the speed is extreme at the phase ends. It must stay in [0, 150] m/s, the
// range of trains.leader.velocity; the error points at the phase, row or action that leaves it.
// `lp`: the leader_profile node s.leader_profile was read from (the top level's, or with platoons
// the platoon's, at `lp_path`); null when there is none (no phases then).
void check_leader_profile(const Fields& top, const Scenario& s, const YamlNode* lp, const std::string& lp_path) {
  struct Origin {
    SourceMark mark;
    std::string path;
  };
  trains::LeaderProfile profile;
  profile.initial_velocity = s.leader.velocity_mps;
  std::vector<Origin> origin;  // of each phase of `profile`
  for (std::size_t i = 0; i < s.leader_profile.phases.size(); ++i) {
    const LeaderPhase& p = s.leader_profile.phases[i];
    profile.phases.push_back({trains::LeaderPhaseKind::cruise, p.duration_s, p.accel_mps2});
    const bool table = lp->find("phases") == nullptr;  // a speed table: phase i ends at row i + 1
    const std::size_t item = table ? i + 1 : i;
    origin.push_back({(table ? lp->find("speed_table") : lp->find("phases"))->items[item].mark,
                      lp_path + (table ? ".speed_table[" : ".phases[") + std::to_string(item) + "]"});
  }
  const YamlNode* timeline = top.get("timeline");
  for (std::size_t k = 0; k < s.timeline.size(); ++k) {
    const TimelineAction& a = s.timeline[k];
    if (a.kind != TimelineAction::Kind::leader_brake) continue;
    const std::string path = "timeline[" + std::to_string(k) + "]";
    const YamlNode& item = timeline->items[k];
    const double v = profile.at(a.at_s).velocity;
    if (a.speed_mps > v + 1e-9) {
      fail(item.find("speed")->mark,
           path + " brakes the leader to " + short_text(a.speed_mps) + " m/s, but at t = " + short_text(a.at_s) +
               " s the leader runs at " + short_text(v) + " m/s",
           "expected a speed <= " + short_text(v) + " m/s (leader_brake only slows the leader down)");
    }
    // Cut at `at`, then brake to `speed` (as apply_leader_brake in scenarios/simulation.cpp).
    std::vector<trains::LeaderPhase> kept;
    std::vector<Origin> kept_origin;
    double start = 0.0;
    for (std::size_t j = 0; j < profile.phases.size() && start < a.at_s; ++j) {
      trains::LeaderPhase p = profile.phases[j];
      p.duration = std::min(p.duration, a.at_s - start);
      kept.push_back(p);
      kept_origin.push_back(origin[j]);
      start += profile.phases[j].duration;
    }
    if (start < a.at_s) {
      kept.push_back({trains::LeaderPhaseKind::cruise, a.at_s - start, 0.0});
      kept_origin.push_back({item.mark, path});
    }
    if (v > a.speed_mps) {
      kept.push_back({trains::LeaderPhaseKind::braking, (v - a.speed_mps) / a.decel_mps2, -a.decel_mps2});
      kept_origin.push_back({item.mark, path});
    }
    profile.phases = std::move(kept);
    origin = std::move(kept_origin);
  }
  double v = profile.initial_velocity;
  double t = 0.0;
  for (std::size_t j = 0; j < profile.phases.size(); ++j) {
    const trains::LeaderPhase& p = profile.phases[j];
    const double end = v + p.acceleration * p.duration;
    if (end > kMaxLeaderSpeed + 1e-9 || end < -1e-9) {
      const double bound = end > kMaxLeaderSpeed ? kMaxLeaderSpeed : 0.0;
      const double crossing = t + (bound - v) / p.acceleration;
      fail(origin[j].mark,
           origin[j].path + " takes the leader's speed to " + short_text(end) + " m/s (" +
               (end > kMaxLeaderSpeed ? "above 150" : "below 0") + " m/s from t = " + short_text(crossing) + " s)",
           "expected the leader's speed in [0, 150] m/s during the whole profile");
    }
    v = end;
    t += p.duration;
  }
}

}  // namespace

// platoons: several consensus groups (scenarios/platoons.h). Each entry's sections are read by
// the same readers as the top-level ones, on a copy of the scenario read so far (so an entry
// without controller/amets/gains takes the top-level ones).
void read_platoons(const YamlNode& node, Scenario& s, const Fields& top) {
  for (const char* key : {"trains", "topology", "gusts", "leader_profile"}) {
    if (top.has(key)) {
      fail(top.key_mark(key), std::string(key) + " is given with platoons",
           "expected it inside each platoons[] entry (every platoon has its own)");
    }
  }
  const auto& items = read_list(node, "platoons");
  if (items.empty()) fail(node.mark, "platoons has 0 entries", "expected at least one platoon with its trains");
  std::string yaml = std::move(s.resolved_yaml);  // not copied once per platoon
  std::vector<PlatoonSpec> read;                   // not in s while s is copied: O(P) set-up
  std::set<std::string> names;
  for (std::size_t p = 0; p < items.size(); ++p) {
    const std::string path = "platoons[" + std::to_string(p) + "]";
    Fields f(items[p], path, {"name", "trains", "topology", "leader_profile", "gusts", "controller", "amets", "gains"});
    Scenario q = s;
    read_trains(f.require("trains", "a mapping with 'leader' and 'followers'"), f, q);
    if (const YamlNode* n = f.get("leader_profile")) read_leader_profile(*n, f, q);
    if (const YamlNode* n = f.get("gusts")) read_gusts(*n, f, q);
    if (const YamlNode* n = f.get("topology")) read_topology(*n, f, q);
    if (const YamlNode* n = f.get("controller")) read_controller(*n, f, q);
    if (const YamlNode* n = f.get("amets")) read_amets(*n, f, q);
    if (const YamlNode* n = f.get("gains")) read_gains(*n, f, q);
    PlatoonSpec spec;
    spec.name = f.string("name", "platoon" + std::to_string(p));
    if (spec.name.empty()) {
      fail(f.get("name")->mark, path + ".name is empty", "expected a name (the attack target platoon:<name>), or no name: platoon<p>");
    }
    if (!names.insert(spec.name).second) {
      fail(f.has("name") ? f.get("name")->mark : items[p].mark, path + ".name '" + spec.name + "' is used twice",
           "expected a name per platoon");
    }
    spec.train_mode = q.train_mode;
    spec.spacing_m = q.spacing_m;
    spec.leader = q.leader;
    spec.followers = std::move(q.followers);
    spec.leader_profile = q.leader_profile;
    spec.gusts = q.gusts;
    spec.topology = q.topology;
    spec.controller = q.controller;
    spec.amets = q.amets;
    spec.gains = q.gains;
    read.push_back(std::move(spec));
  }
  s.platoons = std::move(read);
  s.resolved_yaml = std::move(yaml);
  const PlatoonSpec& first = s.platoons.front();
  s.train_mode = first.train_mode;
  s.spacing_m = first.spacing_m;
  s.leader = first.leader;
  s.followers = first.followers;
  s.leader_profile = first.leader_profile;
  s.gusts = first.gusts;
  s.topology = first.topology;
  s.controller = first.controller;
  s.amets = first.amets;
  s.gains = first.gains;
}

Scenario scenario_from_tree(const YamlNode& root) {
  Fields top(root, "", {"name", "description", "simulation", "trains", "line", "leader_profile", "gusts", "topology",
                        "controller", "amets", "lmi", "gains", "detector", "network", "attacks", "timeline", "outputs",
                        "platoons", "live"});
  Scenario s;
  s.file = root.mark.file;
  s.resolved_yaml = emit_yaml(root);
  s.name = top.string("name", "");
  s.description = top.string("description", "");
  read_simulation(top.require("simulation", "a mapping with at least 'duration'"), s);
  const YamlNode* platoons = top.get("platoons");
  if (!platoons) read_trains(top.require("trains", "a mapping with 'leader' and 'followers' (or platoons)"), top, s);
  if (const YamlNode* n = top.get("line")) read_line(*n, s);
  if (const YamlNode* n = top.get("leader_profile")) read_leader_profile(*n, top, s);
  if (const YamlNode* n = top.get("gusts")) read_gusts(*n, top, s);
  if (const YamlNode* n = top.get("topology")) read_topology(*n, top, s);
  if (const YamlNode* n = top.get("controller")) read_controller(*n, top, s);
  if (const YamlNode* n = top.get("amets")) read_amets(*n, top, s);
  if (const YamlNode* n = top.get("lmi")) read_lmi(*n, s);
  if (const YamlNode* n = top.get("gains")) read_gains(*n, top, s);
  s.detector.guard_s = s.simulation.sampling_period_s;
  if (const YamlNode* n = top.get("detector")) read_detector(*n, s);
  if (platoons) read_platoons(*platoons, s, top);
  check_periods(top, s);
  for (std::size_t p = 0; s.detector.enabled && p < platoon_count(s); ++p) {
    if (platoon_amets(s, p).attack_period_s < s.detector.period_s) continue;
    const KeyOrigin at = attack_period_origin(top, p);
    fail(at.node ? at.node->mark : (top.get("detector") ? top.get("detector")->mark : root.mark),
         at.path + " is not below detector.period", "expected attack_period < period (the paper's vartheta < tau_I)");
  }
  if (const YamlNode* n = top.get("network")) read_network(*n, s);
  check_line_start_positions(top, s);
  const std::vector<std::string> elements = network_elements(s);
  if (const YamlNode* n = top.get("attacks")) read_attacks(*n, s, elements);
  if (const YamlNode* n = top.get("timeline")) read_timeline(*n, s, elements);
  if (const YamlNode* n = top.get("outputs")) {
    read_outputs(*n, s);
  } else {
    // No outputs section: the default record_period (0.1 s) must fit h; it is never replaced
    // silently. The error is at simulation.sampling_period, the key that makes it not fit.
    const YamlNode& sim = *top.get("simulation");
    check_record_period(s, nullptr, sim.find("sampling_period") ? sim.find("sampling_period")->mark : sim.mark);
  }
  if (s.platoons.empty()) {
    check_leader_profile(top, s, top.get("leader_profile"), "leader_profile");
  } else {
    const YamlNode& items = *top.get("platoons");
    for (std::size_t p = 0; p < s.platoons.size(); ++p) {
      check_leader_profile(top, platoon_scenario(s, p), items.items[p].find("leader_profile"),
                           "platoons[" + std::to_string(p) + "].leader_profile");
    }
  }
  if (const YamlNode* n = top.get("live")) read_live(*n, s);
  for (std::size_t i = 0; i < s.attacks.size(); ++i) {
    if (s.attacks[i].start_s > s.simulation.duration_s) {
      const YamlNode* list = top.get("attacks");
      fail(list && i < list->items.size() ? list->items[i].mark : root.mark,
           "attacks[" + std::to_string(i) + "] starts after the end of the run", "expected start <= simulation.duration");
    }
  }
  return s;
}

namespace {

// The scenario read from a tree, copied while the tree is still alive (issue 12, scale). The
// reading grew its lists by doubling, in the holes between the tree's nodes (the tree is ~30
// times the text: 41 MB at 10^4 trains): the copy has exact capacities (6.0 MB held instead of
// 8.3 MB at 10^4 trains) and, made before the tree is freed, lies together past it. The tree
// then leaves one free region behind (not holes between the scenario's pieces), which the
// simulation built next fills densely. Copied after the tree was freed instead, the copy was
// spread over that region, and the simulation grew around it: peak RSS of the 10^4-train scale
// benchmark (60 s, nominal) 46.5 MB instead of 54.6 MB, 3.5 KiB instead of 4.4 KiB per train.
// (glibc's malloc_trim after the tree is freed lowers the RSS between loading and building,
// 38 -> 19 MB, but not the peak: not done.)
Scenario settled(Scenario read) {
  Scenario out = read;
  read = Scenario{};
  return out;
}

}  // namespace

YamlNode load_scenario_tree(const std::string& path, std::vector<std::string>* sources) {
  std::vector<std::string> stack;
  std::error_code ec;
  stack.push_back(fs::weakly_canonical(fs::path(path), ec).string());
  return resolve(parse_yaml_file(path), path, stack, sources, nullptr);
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::vector<std::string> stack;
  std::error_code ec;
  stack.push_back(fs::weakly_canonical(fs::path(path), ec).string());
  std::vector<std::string> sources;
  std::string bytes;
  Scenario s;
  {
    YamlNode tree = resolve(parse_yaml_file(path), path, stack, &sources, &bytes);
    apply_overrides(tree, overrides);
    s = settled(scenario_from_tree(tree));  // before the tree is freed: see settled()
  }
  s.file = path;
  s.sources = sources;
  s.sha256 = sha256_hex(bytes);
  return s;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides,
                       const std::vector<OptionOverride>& options) {
  std::vector<std::string> all = overrides;
  for (const OptionOverride& o : options) all.push_back(o.set);
  try {
    return load_scenario(path, all);
  } catch (const ValidationError& e) {
    // The loader marks a message about an assignment with the assignment ("--set '...'"); one of
    // the options' is the option's.
    for (const OptionOverride& o : options) {
      if (e.where().file == override_mark(o.set).file) throw ValidationError(SourceMark{o.option, 0, 0}, e.problem(), e.expected());
    }
    throw;
  }
}

Scenario load_scenario_text(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  std::vector<std::string> stack{file};
  Scenario s;
  {
    // The text itself is not on disk: the hash is of the text only (its bases are merged, not hashed).
    YamlNode merged = resolve(parse_yaml(text, file), file, stack, nullptr, nullptr);
    apply_overrides(merged, overrides);
    s = settled(scenario_from_tree(merged));  // before the tree is freed: see settled()
  }
  s.file = file;
  s.sha256 = sha256_hex(text);
  return s;
}

}  // namespace railcosim::scenarios
