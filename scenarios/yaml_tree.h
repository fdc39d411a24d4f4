#pragma once
// A scenario file as a plain tree that remembers, for every node and key, the file, line and
// column it came from. Built from yaml-cpp's parse (which silently accepts duplicate keys: the
// conversion rejects them), merged across `base:` files with each node keeping its own origin,
// and then read strictly by scenarios/yaml_reader.h.
//
// LIMITS (docs/scenarios.md, "Input limits"): a scenario is read only from a regular file (a
// directory, device, FIFO or socket is refused by name, without reading or blocking), of at most
// kMaxYamlFileBytes; the text must be UTF-8 without NUL or other control bytes (TAB, LF, CR are
// text), hold one YAML document, nest at most kMaxYamlDepth lists/mappings, and have at most
// kMaxYamlNodes nodes (every list item, key and value). An alias is expanded into a copy of its
// anchor's node; all aliases together may copy at most kMaxYamlAliasNodes nodes, checked before
// each copy, so an alias bomb ("billion laughs") stops at the alias that passes it. Explicit tags: `!!str` makes a scalar text
// (YamlNode::quoted, never a number); !!int, !!float, !!bool on scalars, !!seq and !!map on their
// kinds are allowed; any other tag is refused.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "scenarios/validation_error.h"

namespace railcosim::scenarios {

inline constexpr std::size_t kMaxYamlFileBytes = std::size_t{16} << 20;  // 16 MiB
inline constexpr std::size_t kMaxYamlDepth = 64;
inline constexpr std::size_t kMaxYamlNodes = 500'000;
inline constexpr std::size_t kMaxYamlAliasNodes = 100'000;  // nodes all aliases together may copy

struct YamlNode {
  enum class Kind { null, scalar, sequence, map };
  Kind kind = Kind::null;
  SourceMark mark;             // where the value starts
  std::string scalar;          // Kind::scalar: the text as written (unquoted)
  bool quoted = false;         // Kind::scalar: written as '...' or "...", or tagged !!str: text, never a number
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

// Parses YAML text; `file` names it in error messages. Throws ValidationError on syntax errors,
// duplicate keys (at the second occurrence) and anything past the limits above (at its position).
YamlNode parse_yaml(const std::string& text, const std::string& file);
// The bytes of a regular file of at most kMaxYamlFileBytes (the size is checked before reading).
// Otherwise throws ValidationError at `at`: "<subject> does not exist<detail>", "<subject> is a
// directory, not a scenario file<detail>" (or a character device, a block device, a FIFO (named
// pipe), a socket), "the file is N bytes, over the limit ...<detail>".
std::string read_yaml_file(const std::string& path, const SourceMark& at, const std::string& subject,
                           const std::string& detail = "");
// read_yaml_file (errors at path:1:1, subject 'path') and parse_yaml.
YamlNode parse_yaml_file(const std::string& path);

// `over` on top of `base`: maps merge key by key (recursively), anything else in `over` replaces
// what `base` has. Every node keeps the mark of the file it came from.
YamlNode merge_yaml(YamlNode base, const YamlNode& over);

}  // namespace railcosim::scenarios
