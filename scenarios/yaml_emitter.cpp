#include "scenarios/yaml_emitter.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>

namespace railcosim::scenarios {
namespace {

void emit(YAML::Emitter& out, const YamlNode& node) {
  switch (node.kind) {
    case YamlNode::Kind::null:
      out << YAML::Null;
      break;
    case YamlNode::Kind::scalar:
      // A quoted scalar stays quoted (it is text, never a number); yaml-cpp quotes plain ones
      // only where plain text would not read back (then they are text anyway).
      if (node.quoted) out << YAML::DoubleQuoted;
      out << node.scalar;
      break;
    case YamlNode::Kind::sequence:
      out << YAML::BeginSeq;
      for (const YamlNode& item : node.items) emit(out, item);
      out << YAML::EndSeq;
      break;
    case YamlNode::Kind::map:
      out << YAML::BeginMap;
      for (std::size_t i = 0; i < node.keys.size(); ++i) {
        out << YAML::Key << node.keys[i] << YAML::Value;
        emit(out, node.values[i]);
      }
      out << YAML::EndMap;
      break;
  }
}

bool is_plain(const YamlNode& node, const std::string& text) {
  return node.kind == YamlNode::Kind::scalar && !node.quoted && node.scalar == text;
}

// Whether `text` written plain parses back to the plain scalar `text`, alone and as an item of a
// flow list (plain YAML cannot hold e.g. "a, b", "x: y", "#c", "[1]", "null" or "" in both).
bool stays_plain_scalar(const std::string& text) {
  if (text.empty() || text.find_first_of("\n\r") != std::string::npos) return false;
  try {
    const YamlNode in_list = parse_yaml("[" + text + "]", "");
    return is_plain(parse_yaml(text, ""), text) && in_list.items.size() == 1 && is_plain(in_list.items[0], text);
  } catch (const ValidationError&) {
    return false;
  }
}

// The same for a key of a flow mapping.
bool stays_plain_key(const std::string& text) {
  if (text.empty() || text.find_first_of("\n\r") != std::string::npos) return false;
  try {
    const YamlNode back = parse_yaml("{" + text + ": 0}", "");
    return back.keys.size() == 1 && back.keys[0] == text;
  } catch (const ValidationError&) {
    return false;
  }
}

std::string double_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char hex[5];
          std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += hex;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

void flow(std::string& out, const YamlNode& node) {
  switch (node.kind) {
    case YamlNode::Kind::null:
      out += "null";
      break;
    case YamlNode::Kind::scalar:
      out += !node.quoted && stays_plain_scalar(node.scalar) ? node.scalar : double_quoted(node.scalar);
      break;
    case YamlNode::Kind::sequence:
      out += '[';
      for (std::size_t i = 0; i < node.items.size(); ++i) {
        if (i > 0) out += ", ";
        flow(out, node.items[i]);
      }
      out += ']';
      break;
    case YamlNode::Kind::map:
      out += '{';
      for (std::size_t i = 0; i < node.keys.size(); ++i) {
        if (i > 0) out += ", ";
        out += stays_plain_key(node.keys[i]) ? node.keys[i] : double_quoted(node.keys[i]);
        out += ": ";
        flow(out, node.values[i]);
      }
      out += '}';
      break;
  }
}

}  // namespace

std::string emit_flow(const YamlNode& node) {
  std::string out;
  flow(out, node);
  return out;
}

std::string emit_yaml(const YamlNode& node) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit(out, node);
  return std::string(out.c_str()) + "\n";
}

}  // namespace railcosim::scenarios
