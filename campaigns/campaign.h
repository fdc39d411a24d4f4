#pragma once
// A campaign file, read strictly (campaigns/campaign_loader.h) into plain values: the base
// scenario, the swept keys and how they combine, the seeds, the Monte-Carlo draws, the outcome
// thresholds and which per-run files to keep. docs/campaigns.md documents every key.
//
//   name: attack-duration            # optional; default: the file name without .yaml
//   description: ...                 # optional
//   base: ../paper/attack-train3.yaml   # required, relative to this file
//   seed: 7                          # campaign seed of the Monte-Carlo streams (default 1)
//   grid:                            # key path -> list of values; Cartesian product, file order
//     attacks[0].end: [32, 34, 38]
//     amets.threshold: [adaptive, fixed]
//   zip:                             # key paths walked together (same length, checked)
//     attacks[0].start: [20, 30]
//     attacks[0].target: ["radio:2", "radio:3"]
//   replicates: 5                    # seeds 1..5; or seeds: [3, 9, 11]; default: the base's seed
//   monte_carlo:
//     runs: 100
//     sample:
//       attacks[0].start: {uniform: [20, 60]}
//       attacks[0].target: {choice: ["radio:1", "radio:2"]}
//       amets.gamma: {normal: [0.1, 0.01]}
//   outcome: {negligible_position: 1.0, negligible_velocity: 0.1, safety_distance: 2000}
//   keep: [timeseries, packets, events, report]   # or: all; per-run folders; default: none
// A key path is in at most one of grid, zip and monte_carlo.sample; simulation.seed is in none
// (a run's seed is one of seeds, the loader refuses it). The base is read once: a
// campaign's SHA-256 covers it and its base: chain.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenarios/yaml_tree.h"

namespace railcosim::campaigns {

// One key path with its values (grid: each value is a point coordinate; zip: walked together).
// Values are YAML nodes (scalars, flow lists or mappings) and keep their campaign-file position,
// so an error in a value points into the campaign file.
struct SweptKey {
  std::string path;                         // a --set key path: "attacks[0].end"
  scenarios::SourceMark mark;               // of the key in the campaign file
  std::vector<scenarios::YamlNode> values;  // at least one
};

struct Distribution {
  enum class Kind { uniform, choice, normal };
  Kind kind = Kind::uniform;
  double a = 0.0, b = 0.0;                   // uniform: [a, b); normal: mean a, standard deviation b
  std::vector<scenarios::YamlNode> choices;  // choice: drawn with equal probability
};

struct SampledKey {
  std::string path;
  scenarios::SourceMark mark;
  Distribution distribution;
};

struct MonteCarlo {
  std::uint32_t runs = 0;  // 0: no Monte-Carlo draws (one "sample" per point and seed)
  std::vector<SampledKey> sample;
};

// How an attacked run is classified against its golden run (docs/campaigns.md, "Outcome classes").
struct OutcomeThresholds {
  double negligible_position_m = 1.0;    // max |S_attacked - S_golden| up to which a run is negligible
  double negligible_velocity_mps = 0.1;  // and max |v_attacked - v_golden|
  // Spacing below it is a safety breach. Unset: the braking distance v^2 / (2 b) of the run's
  // fastest initial speed and weakest service braking deceleration (campaigns/outcome.h).
  std::optional<double> safety_distance_m;
};

// Per-run folders (DIR/runs/<run_id>/) and what they hold; nothing when all are false.
struct KeepSpec {
  bool timeseries = false, packets = false, events = false, report = false;
  bool any() const { return timeseries || packets || events || report; }
};

struct Campaign {
  std::string file;   // as given
  std::string name;
  std::string description;
  std::string base;   // the base scenario's path: `base:` resolved against the campaign file's folder
  std::uint64_t seed = 1;
  std::vector<SweptKey> grid;   // Cartesian product, first key slowest
  std::vector<SweptKey> zip;    // one group, all lists the same length
  std::vector<std::uint64_t> seeds;  // never empty after loading; default: the base's simulation.seed
  MonteCarlo monte_carlo;
  OutcomeThresholds outcome;
  KeepSpec keep;
  // SHA-256 (hex) of the campaign file's bytes followed by those of the base scenario and its
  // base: chain: a resume refuses a folder recorded with a different one.
  std::string sha256;
};

}  // namespace railcosim::campaigns
