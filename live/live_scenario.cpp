#include "live/live_scenario.h"

#include <charconv>

#include "scenarios/overrides.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::live {
namespace {

// The shortest text that reads back as the same double (std::to_chars): --duration 2 is "2".
std::string shortest(double v) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return std::string(text, ec == std::errc() ? end : text);
}

// Where `key` of map `node` is written (the node's own mark if it has no such key).
scenarios::SourceMark key_mark(const scenarios::YamlNode& node, const std::string& key) {
  for (std::size_t i = 0; node.is_map() && i < node.keys.size(); ++i) {
    if (node.keys[i] == key) return node.key_marks[i];
  }
  return node.mark;
}

// The endpoints relay by a fixed topology and RBC map (live_run.h): several platoons and RBC
// handovers by position would need both to change during the run. Refused like any scenario
// error, at the key that asks for it; the scenario was read already, so the tree is read again
// only for a scenario that is refused (for its marks).
void check_one_platoon(const scenarios::Scenario& s, const std::string& path, const std::vector<std::string>& overrides) {
  if (s.platoons.empty() && !s.network.line.enabled) return;
  scenarios::YamlNode tree = scenarios::load_scenario_tree(path);
  scenarios::apply_overrides(tree, overrides);
  const std::string limit = "railcosim live runs one platoon on a fixed RBC map";
  if (!s.platoons.empty()) {
    throw scenarios::ValidationError(key_mark(tree, "platoons"),
                                     limit + "; this scenario has " + std::to_string(s.platoons.size()) + " platoons",
                                     "expected a scenario without platoons (railcosim run runs this one)");
  }
  const scenarios::YamlNode* network = tree.find("network");
  throw scenarios::ValidationError(network ? key_mark(*network, "line") : tree.mark,
                                   limit + "; network.line hands the trains over between RBCs by position",
                                   "expected a scenario without network.line (railcosim run runs this one)");
}

}  // namespace

LiveScenario load_live_scenario(const std::string& path, const std::vector<std::string>& overrides,
                                std::optional<double> duration_s, std::optional<std::uint32_t> external) {
  std::vector<scenarios::OptionOverride> options;
  if (duration_s) {
    const std::string d = shortest(*duration_s);
    options.push_back({"simulation.duration=" + d, "--duration " + d});
  }
  LiveScenario out{scenarios::load_scenario(path, overrides, options), {}};
  check_one_platoon(out.scenario, path, overrides);
  if (external && out.scenario.controller.hold != "sampled") {
    // Read again with the hold set (rather than changed after validation), so that it is checked
    // and in scenario.yaml.
    options.push_back({"controller.hold=sampled", "--external " + std::to_string(*external)});
    out.scenario = scenarios::load_scenario(path, overrides, options);
    out.notes.push_back("controller.hold set to sampled: an external controller answers at sampling instants");
  }
  return out;
}

}  // namespace railcosim::live
