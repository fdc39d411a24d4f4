#pragma once
// A YamlNode tree back to text: block-style YAML that parse_yaml() reads back to the same tree
// (kinds, scalars, quoting; not positions or comments). The run folder's scenario.yaml is the
// emitted tree of a scenario after `base:` and --set (Scenario::resolved_yaml).
#include <string>

#include "scenarios/yaml_tree.h"

namespace railcosim::scenarios {

std::string emit_yaml(const YamlNode& node);

}  // namespace railcosim::scenarios
