#pragma once
// `--set key.path=value`: one assignment to a scenario's tree, applied after `base:` resolution
// and before strict reading, so a mistake is reported exactly like the same mistake in a file,
// with the assignment in place of the file position:
//   --set 'amets.rho_maxx=0.2': error: unknown key 'rho_maxx' in amets; did you mean 'rho_max'?
// Key paths are the file's: sections and keys joined by '.', list entries as [i]
// (attacks[0].end, trains.followers[2].velocity). The value is YAML (a scalar, or a flow list or
// mapping such as [0.5, 0.5]); it replaces what the path holds. A key the tree does not hold is
// created (and then checked by the reader like any key); an index must name an existing entry.
// Campaigns sweep the same paths.
#include <string>
#include <string_view>
#include <vector>

#include "scenarios/validation_error.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::scenarios {

// Where messages about an assignment point: "--set 'amets.rho_max=0.2'" (no line, no column).
SourceMark override_mark(std::string_view assignment);

// Applies one "key.path=value" to `tree`. Throws ValidationError (at override_mark) for a
// malformed assignment or path, a value that is not YAML, an index past the end of a list, or a
// path through a value that is not a mapping (or not a list, for [i]).
void apply_override(YamlNode& tree, std::string_view assignment);
// The same with the value already parsed (campaigns: a value from the campaign file). `value`
// keeps its own marks, so a reader's complaint about it points where it was written; keys the
// path creates or replaces, and every error about the path itself, are marked at `key_mark`.
// The string form is this one with the value parsed and marked at override_mark.
void apply_override(YamlNode& tree, std::string_view path, const YamlNode& value, const SourceMark& key_mark);
// All of them, in order (a later one wins).
void apply_overrides(YamlNode& tree, const std::vector<std::string>& assignments);

}  // namespace railcosim::scenarios
