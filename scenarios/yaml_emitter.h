#pragma once
// A YamlNode tree back to text: block-style YAML that parse_yaml() reads back to the same tree
// (kinds, scalars, quoting; not positions or comments). The run folder's scenario.yaml is the
// emitted tree of a scenario after `base:` and --set (Scenario::resolved_yaml).
#include <string>

#include "scenarios/yaml_tree.h"

namespace railcosim::scenarios {

std::string emit_yaml(const YamlNode& node);
// The same on one line, in flow style: `34`, `adaptive`, `"radio:3"`, `[0.5, 0.5]`,
// `{target: "radio:3", start: 30}`, `null`. parse_yaml() reads it back to the same tree, except
// that a plain scalar which cannot stay plain on one line (e.g. "a, b") is written quoted.
// Campaign databases store swept values in this form.
std::string emit_flow(const YamlNode& node);

}  // namespace railcosim::scenarios
