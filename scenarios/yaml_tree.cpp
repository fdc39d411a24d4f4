#include "scenarios/yaml_tree.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace railcosim::scenarios {
namespace {

SourceMark mark_of(const YAML::Mark& m, const std::string& file) {
  return SourceMark{file, m.line + 1, m.column + 1};
}

YamlNode convert(const YAML::Node& node, const std::string& file) {
  YamlNode out;
  out.mark = mark_of(node.Mark(), file);
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      out.kind = YamlNode::Kind::null;
      break;
    case YAML::NodeType::Scalar:
      out.kind = YamlNode::Kind::scalar;
      out.scalar = node.Scalar();
      out.quoted = node.Tag() == "!";
      break;
    case YAML::NodeType::Sequence:
      out.kind = YamlNode::Kind::sequence;
      for (const auto& item : node) out.items.push_back(convert(item, file));
      break;
    case YAML::NodeType::Map:
      out.kind = YamlNode::Kind::map;
      for (const auto& entry : node) {
        const SourceMark key_mark = mark_of(entry.first.Mark(), file);
        if (!entry.first.IsScalar()) {
          throw ValidationError(key_mark, "a mapping key must be plain text",
                                "expected a key such as 'duration'");
        }
        const std::string key = entry.first.Scalar();
        for (std::size_t i = 0; i < out.keys.size(); ++i) {
          if (out.keys[i] == key) {
            throw ValidationError(key_mark,
                                  "duplicate key '" + key + "' (first given at line " +
                                      std::to_string(out.key_marks[i].line) + ", column " +
                                      std::to_string(out.key_marks[i].column) + ")",
                                  "expected each key at most once in a mapping");
          }
        }
        out.keys.push_back(key);
        out.key_marks.push_back(key_mark);
        out.values.push_back(convert(entry.second, file));
        // A key without a value ("key:") has no mark of its own: use the key's.
        if (out.values.back().kind == YamlNode::Kind::null && out.values.back().mark.line <= 0) {
          out.values.back().mark = key_mark;
        }
      }
      break;
  }
  return out;
}

}  // namespace

const char* to_string(YamlNode::Kind kind) {
  switch (kind) {
    case YamlNode::Kind::null: return "empty";
    case YamlNode::Kind::scalar: return "a scalar";
    case YamlNode::Kind::sequence: return "a list";
    case YamlNode::Kind::map: return "a mapping";
  }
  return "?";
}

const YamlNode* YamlNode::find(std::string_view key) const {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == key) return &values[i];
  }
  return nullptr;
}

YamlNode* YamlNode::find(std::string_view key) {
  return const_cast<YamlNode*>(static_cast<const YamlNode*>(this)->find(key));
}

void YamlNode::erase(std::string_view key) {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == key) {
      keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(i));
      key_marks.erase(key_marks.begin() + static_cast<std::ptrdiff_t>(i));
      values.erase(values.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  }
}

YamlNode parse_yaml(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ValidationError(mark_of(e.mark, file), "YAML syntax: " + e.msg,
                          "expected well-formed YAML (indent with spaces, 'key: value')");
  }
  YamlNode out = convert(root, file);
  if (out.kind == YamlNode::Kind::null) out.mark = SourceMark{file, 1, 1};
  return out;
}

YamlNode parse_yaml_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ValidationError(SourceMark{path, 1, 1}, "cannot read the file",
                          "expected a readable scenario file (.yaml)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_yaml(text.str(), path);
}

YamlNode merge_yaml(YamlNode base, const YamlNode& over) {
  if (base.kind != YamlNode::Kind::map || over.kind != YamlNode::Kind::map) return over;
  for (std::size_t i = 0; i < over.keys.size(); ++i) {
    if (YamlNode* existing = base.find(over.keys[i])) {
      *existing = merge_yaml(std::move(*existing), over.values[i]);
      for (std::size_t k = 0; k < base.keys.size(); ++k) {
        if (base.keys[k] == over.keys[i]) base.key_marks[k] = over.key_marks[i];
      }
    } else {
      base.keys.push_back(over.keys[i]);
      base.key_marks.push_back(over.key_marks[i]);
      base.values.push_back(over.values[i]);
    }
  }
  base.mark = over.mark;
  return base;
}

}  // namespace railcosim::scenarios
