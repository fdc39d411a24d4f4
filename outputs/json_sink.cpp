#include "outputs/json_sink.h"

#include <algorithm>
#include <ostream>
#include <stdexcept>
#include <string>

namespace railcosim::outputs {

void JsonStreamWriter::indent(std::size_t depth) {
  for (std::size_t i = 0; i < depth; ++i) out_.write("  ", 2);
}

void JsonStreamWriter::member(const char* key) {
  if (open_.empty()) {
    if (key != nullptr) throw std::logic_error("JsonStreamWriter: a key outside any object");
    return;
  }
  Open& o = open_.back();
  if (o.object != (key != nullptr)) throw std::logic_error("JsonStreamWriter: a key is needed in an object only");
  if (key != nullptr) {
    if (std::find(o.keys.begin(), o.keys.end(), key) != o.keys.end()) {
      throw std::logic_error(std::string("JsonStreamWriter: key '") + key + "' given twice");
    }
    o.keys.emplace_back(key);
  }
  out_ << (o.empty ? "\n" : ",\n");
  o.empty = false;
  indent(open_.size());
  if (key != nullptr) out_ << nlohmann::ordered_json(key).dump() << ": ";
}

void JsonStreamWriter::value(const char* key, const nlohmann::ordered_json& v) {
  member(key);
  // dump(2) indents from column 0: a line break inside the value gets this level's indentation
  // too (a JSON string holds no raw line break, so every '\n' is the layout's).
  const std::string text = v.dump(2);
  const std::string pad(2 * open_.size(), ' ');
  std::size_t from = 0;
  for (std::size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', from)) {
    out_.write(text.data() + from, static_cast<std::streamsize>(nl + 1 - from));
    out_.write(pad.data(), static_cast<std::streamsize>(pad.size()));
    from = nl + 1;
  }
  out_.write(text.data() + from, static_cast<std::streamsize>(text.size() - from));
}

void JsonStreamWriter::begin_object(const char* key) {
  member(key);
  out_ << '{';
  open_.push_back({true, true, {}});
}

void JsonStreamWriter::begin_array(const char* key) {
  member(key);
  out_ << '[';
  open_.push_back({false, true, {}});
}

void JsonStreamWriter::end() {
  if (open_.empty()) throw std::logic_error("JsonStreamWriter: end() without a begin");
  const Open o = open_.back();
  open_.pop_back();
  if (!o.empty) {
    out_ << '\n';
    indent(open_.size());
  }
  out_ << (o.object ? '}' : ']');
}

nlohmann::ordered_json& JsonTreeBuilder::slot(const char* key) {
  if (open_.empty()) {
    if (key != nullptr) throw std::logic_error("JsonTreeBuilder: a key outside any object");
    return root_;
  }
  nlohmann::ordered_json& parent = *open_.back();
  if (parent.is_object() != (key != nullptr)) throw std::logic_error("JsonTreeBuilder: a key is needed in an object only");
  if (key != nullptr) {
    if (parent.contains(key)) throw std::logic_error(std::string("JsonTreeBuilder: key '") + key + "' given twice");
    return parent[key];
  }
  parent.push_back(nullptr);
  return parent.back();
}

void JsonTreeBuilder::value(const char* key, const nlohmann::ordered_json& v) { slot(key) = v; }

void JsonTreeBuilder::begin_object(const char* key) {
  nlohmann::ordered_json& s = slot(key);
  s = nlohmann::ordered_json::object();
  open_.push_back(&s);
}

void JsonTreeBuilder::begin_array(const char* key) {
  nlohmann::ordered_json& s = slot(key);
  s = nlohmann::ordered_json::array();
  open_.push_back(&s);
}

void JsonTreeBuilder::end() {
  if (open_.empty()) throw std::logic_error("JsonTreeBuilder: end() without a begin");
  open_.pop_back();
}

nlohmann::ordered_json JsonTreeBuilder::take() {
  if (!open_.empty()) throw std::logic_error("JsonTreeBuilder: take() before every end()");
  return std::move(root_);
}

}  // namespace railcosim::outputs
