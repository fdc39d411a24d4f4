#include "campaigns/campaign_loader.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "campaigns/run_plan.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/sha256.h"
#include "scenarios/yaml_reader.h"

namespace railcosim::campaigns {
namespace {

namespace fs = std::filesystem;
using scenarios::Fields;
using scenarios::fail;
using scenarios::Range;
using scenarios::SourceMark;
using scenarios::ValidationError;
using scenarios::YamlNode;

const std::vector<std::string> kKeys = {"name", "description", "base", "seed", "grid", "zip", "replicates",
                                        "seeds", "monte_carlo", "outcome", "keep"};
const std::vector<std::string> kKeep = {"timeseries", "packets", "events", "report"};
constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();
// At most a million runs: the plan holds every run's assignments in memory (a few hundred bytes
// each), and so does every MPI rank. A larger study is several campaigns (or a coarser grid).
constexpr std::uint64_t kMaxRuns = 1000000;

bool same_mark(const SourceMark& a, const SourceMark& b) {
  return a.file == b.file && a.line == b.line && a.column == b.column;
}

std::string at_text(const SourceMark& m) {
  return "line " + std::to_string(m.line) + ", column " + std::to_string(m.column);
}

std::string kind_text(const YamlNode& node) { return scenarios::to_string(node.kind); }

// grid / zip: key path -> non-empty list of values.
std::vector<SweptKey> read_swept(const YamlNode& node, const std::string& section) {
  const std::string expected = "expected a mapping of key paths to lists of values, one key per line, e.g. attacks[0].end: [32, 34]";
  if (node.kind != YamlNode::Kind::map) fail(node.mark, section + " is " + kind_text(node), expected);
  if (node.keys.empty()) fail(node.mark, section + " has no key paths", expected);
  std::vector<SweptKey> out;
  for (std::size_t i = 0; i < node.keys.size(); ++i) {
    const YamlNode& list = node.values[i];
    const std::string path = section + "." + node.keys[i];
    if (list.kind != YamlNode::Kind::sequence) {
      fail(list.mark, path + " is " + kind_text(list), "expected a list of values, e.g. [32, 34] (one value: [32])");
    }
    if (list.items.empty()) fail(list.mark, path + " has no values", "expected a non-empty list of values");
    out.push_back(SweptKey{node.keys[i], node.key_marks[i], list.items});
  }
  return out;
}

Distribution read_distribution(const YamlNode& node, const std::string& path) {
  const std::string kinds = "{uniform: [a, b]}, {choice: [v1, v2, ...]} or {normal: [mean, sd]}";
  if (node.kind != YamlNode::Kind::map) fail(node.mark, path + " is " + kind_text(node), "expected " + kinds);
  const Fields f(node, path, {"uniform", "choice", "normal"});
  if (node.keys.empty()) fail(node.mark, path + " names no distribution", "expected " + kinds);
  if (node.keys.size() > 1) {
    fail(node.key_marks[1], path + " names both " + node.keys[0] + " and " + node.keys[1],
         "expected exactly one of uniform, choice, normal");
  }
  Distribution d;
  const YamlNode& v = node.values[0];
  const std::string vpath = f.path_of(node.keys[0]);
  if (node.keys[0] == "choice") {
    d.kind = Distribution::Kind::choice;
    d.choices = scenarios::read_list(v, vpath);
    if (d.choices.empty()) fail(v.mark, vpath + " has no values", "expected a non-empty list of values");
    return d;
  }
  d.kind = node.keys[0] == "uniform" ? Distribution::Kind::uniform : Distribution::Kind::normal;
  const std::vector<double> ab = scenarios::read_numbers(v, vpath, 2, Range::any());
  d.a = ab[0];
  d.b = ab[1];
  if (d.kind == Distribution::Kind::uniform && !(d.a < d.b)) {
    fail(v.mark, vpath + " = [" + v.items[0].scalar + ", " + v.items[1].scalar + "] is an empty interval",
         "expected [a, b] with a < b");
  }
  if (d.kind == Distribution::Kind::normal) {
    scenarios::read_number(v.items[1], vpath + "[1]", Range::positive(), "standard deviation");
  }
  return d;
}

// The marks of each sampled key's distribution, beside Campaign::monte_carlo.
struct SampleSource {
  SourceMark distribution;
};

MonteCarlo read_monte_carlo(const YamlNode& node, std::vector<SampleSource>& sources) {
  const Fields f(node, "monte_carlo", {"runs", "sample"});
  MonteCarlo mc;
  mc.runs = static_cast<std::uint32_t>(scenarios::read_integer(
      f.require("runs", "an integer >= 1 (draws per point)"), "monte_carlo.runs", 1, kMaxRuns));
  const YamlNode& sample = f.require("sample", "a mapping of key paths to distributions");
  const std::string expected = "expected a mapping of key paths to distributions, e.g. {attacks[0].start: {uniform: [20, 60]}}";
  if (sample.kind != YamlNode::Kind::map) fail(sample.mark, "monte_carlo.sample is " + kind_text(sample), expected);
  if (sample.keys.empty()) fail(sample.mark, "monte_carlo.sample has no key paths", expected);
  for (std::size_t i = 0; i < sample.keys.size(); ++i) {
    const std::string path = "monte_carlo.sample." + sample.keys[i];
    mc.sample.push_back(SampledKey{sample.keys[i], sample.key_marks[i], read_distribution(sample.values[i], path)});
    sources.push_back(SampleSource{sample.values[i].mark});
  }
  return mc;
}

OutcomeThresholds read_outcome(const YamlNode& node) {
  const Fields f(node, "outcome", {"negligible_position", "negligible_velocity", "safety_distance"});
  OutcomeThresholds o;
  o.negligible_position_m = f.number("negligible_position", Range::non_negative(), "m", o.negligible_position_m);
  o.negligible_velocity_mps = f.number("negligible_velocity", Range::non_negative(), "m/s", o.negligible_velocity_mps);
  if (const YamlNode* d = f.get("safety_distance")) {
    o.safety_distance_m = scenarios::read_number(*d, "outcome.safety_distance", Range::positive(), "m");
  }
  return o;
}

KeepSpec read_keep(const YamlNode& node) {
  const std::string expected = "expected a list of: " + scenarios::join(kKeep) + " (or the word all)";
  KeepSpec k;
  if (node.kind == YamlNode::Kind::scalar && !node.quoted && node.scalar == "all") {
    k.timeseries = k.packets = k.events = k.report = true;
    return k;
  }
  if (node.kind != YamlNode::Kind::sequence) fail(node.mark, "keep is " + kind_text(node), expected);
  // `all` may be a list item too ([all], [report, all]), as docs/campaigns.md lists it.
  std::vector<std::string> words = kKeep;
  words.emplace_back("all");
  for (std::size_t i = 0; i < node.items.size(); ++i) {
    const std::string word = scenarios::read_choice(node.items[i], "keep[" + std::to_string(i) + "]", words);
    if (word == "all") {
      k.timeseries = k.packets = k.events = k.report = true;
      continue;
    }
    (word == "timeseries" ? k.timeseries : word == "packets" ? k.packets : word == "events" ? k.events : k.report) = true;
  }
  return k;
}

std::vector<std::uint64_t> read_seeds(const YamlNode& node) {
  const auto& items = scenarios::read_list(node, "seeds");
  if (items.empty()) fail(node.mark, "seeds has no values", "expected a non-empty list of distinct integers >= 0");
  std::vector<std::uint64_t> out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string path = "seeds[" + std::to_string(i) + "]";
    const auto seed = static_cast<std::uint64_t>(scenarios::read_integer(items[i], path, 0, kMaxSeed));
    const auto first = std::find(out.begin(), out.end(), seed);
    if (first != out.end()) {
      fail(items[i].mark, path + " = " + items[i].scalar + " repeats seeds[" + std::to_string(first - out.begin()) + "]",
           "expected distinct seeds");
    }
    out.push_back(seed);
  }
  return out;
}

// The base path, resolved against the campaign file's folder, or a precise refusal.
std::string resolve_base(const YamlNode& node, const std::string& file) {
  const std::string rel = scenarios::read_string(node, "base");
  const std::string expected = "expected a scenario file (.yaml), relative to the campaign file's folder";
  const fs::path path = (fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(file).parent_path() / rel).lexically_normal();
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(node.mark, "base file '" + rel + "' does not exist (looked for " + path.string() + ")", expected);
  if (fs::is_directory(path, ec)) fail(node.mark, "base '" + rel + "' is a directory (" + path.string() + ")", expected);
  if (!std::ifstream(path, std::ios::binary)) {
    fail(node.mark, "base file '" + rel + "' cannot be read (" + path.string() + ")", expected);
  }
  return path.string();
}

struct Column {
  std::string section;  // grid, zip or monte_carlo.sample
  std::string path;
  SourceMark mark;
};

std::vector<Column> columns(const Campaign& c) {
  std::vector<Column> out;
  for (const SweptKey& k : c.grid) out.push_back({"grid", k.path, k.mark});
  for (const SweptKey& k : c.zip) out.push_back({"zip", k.path, k.mark});
  for (const SampledKey& k : c.monte_carlo.sample) out.push_back({"monte_carlo.sample", k.path, k.mark});
  return out;
}

// `inner` lies inside `outer`'s value: attacks[0].start inside attacks[0].
bool is_inside(const std::string& inner, const std::string& outer) {
  return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
         (inner[outer.size()] == '.' || inner[outer.size()] == '[');
}

// Each key path once; none that would overwrite a key applied before it.
void check_key_paths(const Campaign& c) {
  const std::vector<Column> cols = columns(c);
  for (std::size_t j = 0; j < cols.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      if (cols[i].path == cols[j].path) {
        fail(cols[j].mark, cols[j].path + " is already in " + cols[i].section + " (" + at_text(cols[i].mark) + ")",
             "expected each key path in only one of grid, zip and monte_carlo.sample");
      }
      if (is_inside(cols[i].path, cols[j].path)) {
        fail(cols[j].mark,
             cols[j].section + " key " + cols[j].path + " would replace " + cols[i].path + " (" + cols[i].section + ", " +
                 at_text(cols[i].mark) + "), which is applied before it",
             "expected the whole entry first and its keys after it (order: grid, zip, monte_carlo.sample, each in file order)");
      }
    }
  }
}

// A run's seed is the campaign's (seeds / replicates, the runs column seed): the executor gives
// it to the simulation and to the golden run, so a swept simulation.seed would be read into the
// scenario and ignored. One source of truth: it is refused, at the key or at the seed inside a
// swept simulation section.
void check_no_swept_seed(const Campaign& c) {
  const std::string why = " cannot be swept: a campaign gives each run its seed itself (the runs column seed, from "
                          "seeds or replicates), and the scenario's simulation.seed would be ignored";
  const std::string expected = "expected the seeds as seeds: [1, 2, 3] (or replicates: 3 for seeds 1..3) in place of it";
  for (const Column& col : columns(c)) {
    if (col.path == "simulation.seed") fail(col.mark, col.section + "." + col.path + why, expected);
  }
  // A whole section swept (simulation: [{duration: 60, seed: 2}]): the seed inside it.
  auto check_section = [&](const std::string& name, const std::string& path, const std::vector<YamlNode>& values) {
    if (path != "simulation") return;
    for (const YamlNode& v : values) {
      if (v.kind != YamlNode::Kind::map) continue;  // not a section: that run's own failure
      for (std::size_t k = 0; k < v.keys.size(); ++k) {
        if (v.keys[k] == "seed") {
          fail(v.key_marks[k], "seed in a value of " + name + why,
               "expected the section without seed, and the seeds as seeds: [1, 2, 3] (or replicates: 3 for seeds 1..3)");
        }
      }
    }
  };
  for (const SweptKey& k : c.grid) check_section("grid." + k.path, k.path, k.values);
  for (const SweptKey& k : c.zip) check_section("zip." + k.path, k.path, k.values);
  for (const SampledKey& k : c.monte_carlo.sample) {
    check_section("monte_carlo.sample." + k.path + ".choice", k.path, k.distribution.choices);
  }
}

void check_zip_lengths(const Campaign& c) {
  for (std::size_t k = 1; k < c.zip.size(); ++k) {
    if (c.zip[k].values.size() != c.zip[0].values.size()) {
      fail(c.zip[k].mark,
           "zip." + c.zip[k].path + " has " + std::to_string(c.zip[k].values.size()) + " values but zip." +
               c.zip[0].path + " has " + std::to_string(c.zip[0].values.size()),
           "expected zip lists of the same length");
    }
  }
}

void check_run_count(const Campaign& c, const YamlNode& root) {
  // Saturating product (a grid of huge lists must not overflow before it is refused).
  std::uint64_t runs = c.zip.empty() ? 1 : c.zip[0].values.size();
  const auto times = [&](std::uint64_t n) { runs = n != 0 && runs > kMaxRuns / n ? kMaxRuns + 1 : runs * n; };
  for (const SweptKey& k : c.grid) times(k.values.size());
  times(c.monte_carlo.runs == 0 ? 1 : c.monte_carlo.runs);
  times(c.seeds.size());
  if (runs > kMaxRuns) {
    fail(root.mark, "the campaign has more than " + std::to_string(kMaxRuns) + " runs",
         "expected fewer grid values, samples or seeds");
  }
}

// Whether each swept or sampled key is one the scenario accepts: its first value (point 0,
// sample 0) goes onto the base tree, after the earlier columns' first values that read cleanly,
// and the scenario is read. An error at the campaign KEY (unknown key, bad path, index past the
// end, end and duration both given) refuses the campaign; any other error is about a value and
// is that run's failure when it runs.
void check_against_base(const Campaign& c, const YamlNode& base_tree, const std::vector<SampleSource>& sampled) {
  const std::vector<Column> cols = columns(c);
  std::vector<Assignment> first = assignments_of(c, 0, 0);
  const std::size_t swept = c.grid.size() + c.zip.size();
  for (std::size_t k = 0; k < sampled.size(); ++k) {
    // A drawn number carries the key's mark in the plan; here it must not look like the key.
    if (c.monte_carlo.sample[k].distribution.kind != Distribution::Kind::choice) first[swept + k].value.mark = sampled[k].distribution;
  }
  YamlNode tree = base_tree;
  for (std::size_t k = 0; k < cols.size(); ++k) {
    YamlNode trial = tree;
    try {
      apply_assignments(trial, {first[k]});
      scenarios::scenario_from_tree(trial);
      tree = std::move(trial);
    } catch (const ValidationError& e) {
      if (same_mark(e.where(), cols[k].mark)) throw;
    }
  }
}

}  // namespace

Campaign load_campaign_text(const std::string& text, const std::string& file) {
  const YamlNode root = scenarios::parse_yaml(text, file);
  if (root.kind != YamlNode::Kind::map) {
    fail(root.mark, root.kind == YamlNode::Kind::null ? "the campaign is empty" : "the campaign is " + kind_text(root),
         "expected a mapping with at least 'base' (keys: " + scenarios::join(kKeys) + ")");
  }
  const Fields top(root, "", kKeys);
  Campaign c;
  c.file = file;
  const YamlNode& base = top.require("base", "the scenario file every run starts from, e.g. base: ../paper/attack-train3.yaml");
  c.name = top.string("name", fs::path(file).stem().string());
  c.description = top.string("description", "");
  c.seed = static_cast<std::uint64_t>(top.integer("seed", 0, kMaxSeed, 1));
  if (const YamlNode* g = top.get("grid")) c.grid = read_swept(*g, "grid");
  if (const YamlNode* z = top.get("zip")) c.zip = read_swept(*z, "zip");
  if (top.has("replicates") && top.has("seeds")) {
    const auto& keys = root.keys;
    const bool replicates_first = std::find(keys.begin(), keys.end(), "replicates") < std::find(keys.begin(), keys.end(), "seeds");
    fail(top.key_mark(replicates_first ? "seeds" : "replicates"), "replicates and seeds are both given",
         "expected one of them (replicates: N runs seeds 1..N; seeds: [...] names them)");
  }
  if (top.has("replicates")) {
    const auto n = static_cast<std::uint64_t>(top.integer("replicates", 1, kMaxRuns, 1));
    for (std::uint64_t s = 1; s <= n; ++s) c.seeds.push_back(s);
  }
  if (const YamlNode* s = top.get("seeds")) c.seeds = read_seeds(*s);
  std::vector<SampleSource> sampled;
  if (const YamlNode* mc = top.get("monte_carlo")) c.monte_carlo = read_monte_carlo(*mc, sampled);
  if (const YamlNode* o = top.get("outcome")) c.outcome = read_outcome(*o);
  if (const YamlNode* k = top.get("keep")) c.keep = read_keep(*k);
  check_zip_lengths(c);
  check_key_paths(c);
  check_no_swept_seed(c);

  c.base = resolve_base(base, file);
  // The base is read once: its own errors point into it (a campaign on a bad base is refused).
  std::vector<std::string> sources;
  const YamlNode base_tree = scenarios::load_scenario_tree(c.base, &sources);
  const scenarios::Scenario base_scenario = scenarios::scenario_from_tree(base_tree);
  if (c.seeds.empty()) c.seeds.push_back(base_scenario.simulation.seed);
  check_run_count(c, root);
  check_against_base(c, base_tree, sampled);

  std::string bytes = text;
  for (const std::string& source : sources) {
    std::ifstream in(source, std::ios::binary);
    std::ostringstream read;
    read << in.rdbuf();
    bytes += read.str();
  }
  c.sha256 = scenarios::sha256_hex(bytes);
  return c;
}

Campaign load_campaign(const std::string& path) {
  std::error_code ec;
  const std::string expected = "expected a readable campaign file (.yaml)";
  if (fs::is_directory(path, ec)) fail(SourceMark{path, 1, 1}, "the campaign path is a directory", expected);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(SourceMark{path, 1, 1}, "cannot read the file", expected);
  std::ostringstream text;
  text << in.rdbuf();
  return load_campaign_text(text.str(), path);
}

}  // namespace railcosim::campaigns
