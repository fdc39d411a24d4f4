#include "scenarios/overrides.h"

#include <charconv>

#include "scenarios/yaml_reader.h"

namespace railcosim::scenarios {
namespace {

struct Segment {
  std::string key;                  // empty: the segment is only indices
  std::vector<std::size_t> indices;  // [i][j]...
};

// "attacks[0].end" -> {attacks [0]}, {end}
std::vector<Segment> parse_path(std::string_view path, const SourceMark& at) {
  const std::string expected = "expected a key path such as amets.rho_max or attacks[0].end";
  std::vector<Segment> out;
  std::size_t i = 0;
  while (true) {
    Segment seg;
    while (i < path.size() && path[i] != '.' && path[i] != '[') seg.key += path[i++];
    if (seg.key.empty()) fail(at, "the key path '" + std::string(path) + "' has an empty key", expected);
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      const std::string_view digits = close == std::string_view::npos ? path.substr(i + 1) : path.substr(i + 1, close - i - 1);
      std::size_t index = 0;
      const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (close == std::string_view::npos || digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size()) {
        fail(at, std::string("'[").append(digits).append("' in the key path '").append(path).append("' is not a list index"),
             "expected [i] with i = 0, 1, 2, ...");
      }
      seg.indices.push_back(index);
      i = close + 1;
    }
    out.push_back(seg);
    if (i == path.size()) return out;
    if (path[i] != '.') fail(at, "unexpected '" + std::string(1, path[i]) + "' in the key path '" + std::string(path) + "'", expected);
    ++i;
  }
}

void remark(YamlNode& node, const SourceMark& at) {
  node.mark = at;
  for (auto& m : node.key_marks) m = at;
  for (auto& item : node.items) remark(item, at);
  for (auto& value : node.values) remark(value, at);
}

}  // namespace

SourceMark override_mark(std::string_view assignment) {
  return SourceMark{"--set '" + std::string(assignment) + "'", 0, 0};
}

void apply_override(YamlNode& tree, std::string_view assignment) {
  const SourceMark at = override_mark(assignment);
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) fail(at, "no '=' in the assignment", "expected key.path=value, e.g. amets.rho_max=0.2");
  const std::string_view path = assignment.substr(0, eq);
  YamlNode value;
  try {
    value = parse_yaml(std::string(assignment.substr(eq + 1)), at.file);
  } catch (const ValidationError& e) {
    fail(at, e.problem(), e.expected());
  }
  remark(value, at);
  apply_override(tree, path, value, at);
}

void apply_override(YamlNode& tree, std::string_view path, const YamlNode& value, const SourceMark& at) {
  YamlNode* node = &tree;
  SourceMark* key_mark = nullptr;  // of the last key on the path
  std::string where;               // the path so far, for messages
  for (const Segment& seg : parse_path(path, at)) {
    if (node->kind == YamlNode::Kind::null) {  // "section:" with nothing after it, or created
      node->kind = YamlNode::Kind::map;
    }
    if (node->kind != YamlNode::Kind::map) {
      fail(at, (where.empty() ? std::string("the scenario") : where) + " is " + to_string(node->kind),
           "expected a mapping to set '" + seg.key + "' in");
    }
    YamlNode* next = node->find(seg.key);
    if (!next) {
      node->keys.push_back(seg.key);
      node->key_marks.push_back(at);
      YamlNode created;
      created.mark = at;
      node->values.push_back(created);
      next = &node->values.back();
    }
    for (std::size_t k = 0; k < node->keys.size(); ++k) {
      if (node->keys[k] == seg.key) key_mark = &node->key_marks[k];
    }
    node = next;
    if (!where.empty()) where += '.';
    where += seg.key;
    for (std::size_t index : seg.indices) {
      if (node->kind != YamlNode::Kind::sequence) {
        fail(at, where + " is " + to_string(node->kind), "expected a list to take entry [" + std::to_string(index) + "] of");
      }
      const std::size_t size = node->items.size();
      if (index >= size) {
        fail(at, where + "[" + std::to_string(index) + "] does not exist (" + where + " has " + std::to_string(size) + " entries)",
             size == 0 ? std::string("expected an existing entry (add entries in the file)")
                       : "expected an index in [0, " + std::to_string(size - 1) + "]");
      }
      node = &node->items[index];
      key_mark = nullptr;
      where.append(1, '[').append(std::to_string(index)).append(1, ']');
    }
  }
  *node = value;
  if (key_mark) *key_mark = at;
}

void apply_overrides(YamlNode& tree, const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) apply_override(tree, a);
}

}  // namespace railcosim::scenarios
