// libFuzzer target: the strict scenario loader on arbitrary text.
// Expected: a Scenario, or scenarios::ValidationError. A finding: any other exception, a crash,
// a leak, undefined behaviour, or an accepted scenario whose own resolved YAML (the run folder's
// scenario.yaml) does not load back to the same resolved YAML.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"
#include "scenarios/yaml_tree.h"

using namespace railcosim::scenarios;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // `base:` would read another file: only the input is fuzzed, so such inputs are skipped
    // (parse_yaml is the loader's own first step; it finds the key however it is spelled).
    const YamlNode root = parse_yaml(text, "fuzz.yaml");
    if (root.is_map() && root.find("base") != nullptr) return -1;  // -1: not added to the corpus
    const Scenario s = load_scenario_text(text, "fuzz.yaml");
    // Round trip: what a run folder records as scenario.yaml must load back to itself.
    const Scenario back = load_scenario_text(s.resolved_yaml, "resolved.yaml");
    if (back.resolved_yaml != s.resolved_yaml) {
      std::fprintf(stderr, "resolved YAML does not round-trip:\n--- first\n%s\n--- second\n%s\n",
                   s.resolved_yaml.c_str(), back.resolved_yaml.c_str());
      std::abort();
    }
  } catch (const ValidationError&) {
    // The expected refusal (file:line:col: error: ...).
  }
  return 0;
}
