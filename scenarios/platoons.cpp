#include "scenarios/platoons.h"

#include "scenarios/network_elements.h"

namespace railcosim::scenarios {

std::size_t platoon_count(const Scenario& s) { return s.platoons.empty() ? 1 : s.platoons.size(); }

Scenario platoon_scenario(const Scenario& s, std::size_t p) {
  if (s.platoons.empty()) return s;
  // The shared sections, field by field: copying `s` whole would copy every platoon (and the
  // resolved YAML) once per platoon. (sources, sha256, resolved_yaml describe the file: left out.)
  Scenario out;
  out.file = s.file;
  out.name = s.name;
  out.description = s.description;
  out.simulation = s.simulation;
  out.line = s.line;
  out.lmi = s.lmi;
  out.detector = s.detector;
  out.network = s.network;
  out.attacks = s.attacks;
  out.failures = s.failures;
  out.timeline = s.timeline;
  out.outputs = s.outputs;
  const PlatoonSpec& q = s.platoons.at(p);
  out.train_mode = q.train_mode;
  out.spacing_m = q.spacing_m;
  out.leader = q.leader;
  out.followers = q.followers;
  out.leader_profile = q.leader_profile;
  out.gusts = q.gusts;
  out.topology = q.topology;
  out.controller = q.controller;
  out.amets = q.amets;
  out.gains = q.gains;
  return out;
}

std::vector<net::NodeId> platoon_offsets(const Scenario& s) {
  std::vector<net::NodeId> out;
  net::NodeId next = 0;
  for (std::size_t p = 0; p < platoon_count(s); ++p) {
    out.push_back(next);
    next += static_cast<net::NodeId>(1 + (s.platoons.empty() ? s.followers.size() : s.platoons[p].followers.size()));
  }
  return out;
}

std::size_t total_trains(const Scenario& s) {
  if (s.platoons.empty()) return s.followers.size() + 1;
  std::size_t n = 0;
  for (const PlatoonSpec& p : s.platoons) n += 1 + p.followers.size();
  return n;
}

net::Topology line_topology(const Scenario& s) {
  if (s.platoons.empty()) return scenario_topology(s);
  std::vector<net::Topology::Edge> edges;
  const std::vector<net::NodeId> offsets = platoon_offsets(s);
  for (std::size_t p = 0; p < s.platoons.size(); ++p) {
    const net::Topology t = scenario_topology(platoon_scenario(s, p));
    for (net::NodeId i = 1; i < t.nodes(); ++i) {
      for (net::NodeId j : t.sources(i)) edges.push_back({offsets[p] + j, offsets[p] + i});
    }
  }
  return net::Topology(total_trains(s) - 1, edges);
}

std::vector<double> start_positions(const Scenario& s) {
  std::vector<double> out;
  for (std::size_t p = 0; p < platoon_count(s); ++p) {
    const Scenario q = platoon_scenario(s, p);
    out.push_back(q.leader.position_m);
    for (const TrainSpec& t : q.followers) out.push_back(t.position_m);
  }
  return out;
}

}  // namespace railcosim::scenarios
