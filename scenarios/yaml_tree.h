#pragma once
// A scenario file as a plain tree that remembers, for every node and key, the file, line and
// column it came from. Built from yaml-cpp's parse (which silently accepts duplicate keys: the
// conversion rejects them), merged across `base:` files with each node keeping its own origin,
// and then read strictly by scenarios/yaml_reader.h.
#include <string>
#include <string_view>
#include <vector>

#include "scenarios/validation_error.h"

namespace railcosim::scenarios {

struct YamlNode {
  enum class Kind { null, scalar, sequence, map };
  Kind kind = Kind::null;
  SourceMark mark;             // where the value starts
  std::string scalar;          // Kind::scalar: the text as written (unquoted)
  bool quoted = false;         // Kind::scalar: written as '...' or "..."
  std::vector<YamlNode> items; // Kind::sequence
  // Kind::map, in file order; keys are unique (duplicates are rejected when the file is read).
  std::vector<std::string> keys;
  std::vector<SourceMark> key_marks;
  std::vector<YamlNode> values;

  bool is_map() const { return kind == Kind::map; }
  // The value of `key`, or nullptr. Only for maps.
  const YamlNode* find(std::string_view key) const;
  YamlNode* find(std::string_view key);
  // Removes `key` from a map if present.
  void erase(std::string_view key);
};

const char* to_string(YamlNode::Kind kind);

// Parses YAML text; `file` names it in error messages. Throws ValidationError on syntax errors
// and duplicate keys (at the second occurrence).
YamlNode parse_yaml(const std::string& text, const std::string& file);
// Reads and parses a file. Throws ValidationError (at file:1:1) if it cannot be read.
YamlNode parse_yaml_file(const std::string& path);

// `over` on top of `base`: maps merge key by key (recursively), anything else in `over` replaces
// what `base` has. Every node keeps the mark of the file it came from.
YamlNode merge_yaml(YamlNode base, const YamlNode& over);

}  // namespace railcosim::scenarios
