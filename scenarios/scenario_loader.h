#pragma once
// Strict loading of a scenario file into a Scenario, before anything runs.
//   * `base: other.yaml` (relative to the file that names it) inherits every key of the other file;
//     the file's own keys override it, mappings merge key by key, lists are replaced whole.
//   * Every problem is a ValidationError "file:line:col: error: what; expected" pointing into the
//     file that holds the bad text: YAML syntax, duplicate keys, unknown keys (did you mean ...),
//     missing required keys, wrong types, non-finite or out-of-range numbers, a topology in which a
//     follower cannot be reached from the leader, an attack or timeline action on a target that
//     does not exist, inconsistent times.
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::scenarios {

// Reads `path` and its base chain, applies `overrides` ("key.path=value", scenarios/overrides.h)
// in order, then reads the result strictly. Throws ValidationError. The result's resolved_yaml
// is the tree that was read.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from text (tests); `file` names it in messages and anchors relative `base:` paths.
Scenario load_scenario_text(const std::string& text, const std::string& file,
                            const std::vector<std::string>& overrides = {});

// An override that a command-line option stands for (`run --seed N`: simulation.seed=N; `live
// --duration T`: simulation.duration=T): applied after the --set ones (it wins over them),
// checked like them, and a message about it names the option ("--seed 1.5: error: ...") rather
// than a --set the user did not write.
struct OptionOverride {
  std::string set;     // key.path=value, as --set takes it
  std::string option;  // the option as messages name it: "--seed 1.5"
};
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides,
                       const std::vector<OptionOverride>& options);

// The merged tree of `path` and its base chain (`base` removed), plus the files read in order.
YamlNode load_scenario_tree(const std::string& path, std::vector<std::string>* sources = nullptr);
// Typed reading and cross-checks of a merged tree (Scenario::resolved_yaml = emit_yaml(root)).
Scenario scenario_from_tree(const YamlNode& root);

}  // namespace railcosim::scenarios
