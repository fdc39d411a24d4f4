#include "scenarios/parameter_docs.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <string_view>

#include "scenarios/parameter_archives.h"
#include "scenarios/scenario_parameters.h"

namespace railcosim::scenarios {
namespace {

std::string number(double v) {  // shortest text that reads back as v; no exponent for ordinary sizes
  char buf[64];
  const bool plain = v == 0.0 || (std::abs(v) >= 1e-5 && std::abs(v) < 1e7);
  const auto [end, ec] = plain ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                               : std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("?");
}

std::string words(const core::ParamInfo& info) {
  std::string out;
  for (std::string_view w : info.choices) out += (out.empty() ? "`" : " \\| `") + std::string(w) + "`";
  return out;
}

// A value as a file would write it. `scale` is the declaration's for model fields (model units),
// 1 for scenario fields (already in file units).
std::string text_of(const core::ParamInfo&, double v, double scale) { return number(v / scale); }
std::string text_of(const core::ParamInfo&, core::Time v, double scale) { return number(v.seconds() / scale); }
std::string text_of(const core::ParamInfo&, std::uint64_t v, double) { return std::to_string(v); }
std::string text_of(const core::ParamInfo&, std::uint32_t v, double) { return std::to_string(v); }
std::string text_of(const core::ParamInfo& info, bool v, double) {
  return info.choices.size() == 2 ? std::string(info.choices[v ? 1 : 0]) : (v ? "true" : "false");
}
std::string text_of(const core::ParamInfo&, const std::string& v, double) { return v; }
std::string text_of(const core::ParamInfo& info, const std::vector<double>& v, double scale) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + text_of(info, v[i], scale);
  return out + "]";
}

std::string escape_cell(std::string_view text) {  // a '|' would end the table cell
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// The default text of every parameter a model declares, by declaration.
class ModelDefaults {
 public:
  template <class T>
  void operator()(const core::ParamInfo& info, const T& v) { text[&info] = text_of(info, v, info.scale); }
  template <class E, std::size_t N>
  void operator()(const core::ParamInfo& info, const E& v, const std::array<core::Word<E>, N>& words) {
    for (const auto& w : words) {
      if (w.value == v) text[&info] = std::string(w.text);
    }
  }
  template <class F>
  void group(std::string_view, F&& describe_members) { describe_members(*this); }

  std::map<const core::ParamInfo*, std::string> text;
};

std::string range_of(const core::ParamInfo& info, bool integer) {
  if (!info.choices.empty()) return words(info);
  const auto& r = info.range;
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  const std::string kind = integer ? "integer " : "";
  if (lo && hi) return kind + (r.lo_open ? "(" : "[") + number(r.lo) + ", " + number(r.hi) + (r.hi_open ? ")" : "]");
  if (lo) return kind + (r.lo_open ? "> " : ">= ") + number(r.lo);
  if (hi) return kind + (r.hi_open ? "< " : "<= ") + number(r.hi);
  return integer ? "integer" : "any number";
}

class RowArchive {
 public:
  RowArchive(std::string section, const ModelDefaults& model, std::vector<ParameterRow>& rows)
      : section_(std::move(section)), model_(model), rows_(rows) {}

  template <class T>
  void operator()(const core::ParamInfo& info, T& v) {
    ParameterRow& row = add(info, std::is_integral_v<T> && !std::is_same_v<T, bool>);
    row.default_text = text_of(info, v, 1.0);
    if constexpr (std::is_same_v<T, bool>) {
      if (info.choices.empty()) row.range_text = "`true` \\| `false`";
    }
    finish(info, row);
  }
  template <class T>
  void operator()(const core::ParamInfo& info, std::optional<T>& v) {
    ParameterRow& row = add(info, std::is_integral_v<T>);
    row.optional_field = true;
    row.default_text = v ? text_of(info, *v, 1.0) : row.model_default_text;
    finish(info, row);
  }
  template <class F>
  void group(std::string_view key, F&& describe_members) {
    RowArchive inner(section_, model_, rows_);
    inner.prefix_ = prefix_ + std::string(key) + ".";
    describe_members(inner);
  }

 private:
  ParameterRow& add(const core::ParamInfo& info, bool integer) {
    ParameterRow row;
    row.section = section_;
    row.key = prefix_ + std::string(info.key);
    row.unit = std::string(info.unit);
    row.range_text = range_of(info, integer);
    row.help = escape_cell(info.help);
    if (auto it = model_.text.find(&info); it != model_.text.end()) row.model_default_text = it->second;
    rows_.push_back(row);
    return rows_.back();
  }
  static void finish(const core::ParamInfo& info, ParameterRow& row) {
    if (info.required) row.default_text = "required";
    if (!info.default_note.empty()) {
      row.constant_default = false;
      row.default_text = "`" + std::string(info.default_note) + "`";
    }
  }

  std::string section_;
  std::string prefix_;
  const ModelDefaults& model_;
  std::vector<ParameterRow>& rows_;
};

// A key whose value is a list of `info.choices` (no archive reads one): `defaults` the words of an
// absent key.
ParameterRow word_list_row(const std::string& section, const core::ParamInfo& info,
                           const std::vector<std::string_view>& defaults) {
  ParameterRow row;
  row.section = section;
  row.key = std::string(info.key);
  row.unit = std::string(info.unit);
  row.default_text = "[";
  for (std::size_t i = 0; i < defaults.size(); ++i) row.default_text += (i ? ", " : "") + std::string(defaults[i]);
  row.default_text += "]";
  row.range_text = "a list of " + words(info);
  row.help = escape_cell(info.help);
  return row;
}

}  // namespace

std::vector<ParameterRow> parameter_rows() {
  ModelDefaults model;
  trains::FleetConfig fleet;
  describe(model, fleet);
  net::GsmrConfig gsmr = net::GsmrConfig::realistic();
  describe(model, gsmr);
  trains::TrainParams train;
  describe(model, train);

  Scenario s;
  std::vector<ParameterRow> rows;
  auto section = [&](const std::string& name, auto&& describe_section) {
    RowArchive a(name, model, rows);
    describe_section(a);
  };
  section("simulation", [&](auto& a) { describe(a, s.simulation); });
  section("trains", [&](auto& a) { describe_trains(a, s); });
  section("trains.vehicle", [&](auto& a) { describe(a, s.leader.vehicle); });
  section("controller", [&](auto& a) { describe(a, s.controller); });
  section("amets", [&](auto& a) { describe(a, s.amets); });
  section("lmi", [&](auto& a) { describe(a, s.lmi); });
  section("detector", [&](auto& a) { describe(a, s.detector); });
  NetworkSpec gsmr_spec;
  section("network", [&](auto& a) { describe(a, gsmr_spec); });
  section("outputs", [&](auto& a) { describe(a, s.outputs); });
  rows.push_back(word_list_row("outputs", scenario_param::output_files, output_files_of(s.outputs)));
  return rows;
}

std::vector<std::string> parameter_sections() {
  std::vector<std::string> out;
  for (const ParameterRow& row : parameter_rows()) {
    if (out.empty() || out.back() != row.section) out.push_back(row.section);
  }
  return out;
}

std::string parameter_table_markdown(const std::string& section) {
  std::string out = "| key | unit | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const ParameterRow& row : parameter_rows()) {
    if (row.section != section) continue;
    const std::string def = row.default_text == "required" || row.default_text.starts_with('`') ? row.default_text
                                                                                                 : "`" + row.default_text + "`";
    out += "| `" + row.key + "` | " + (row.unit.empty() ? "–" : row.unit) + " | " + def + " | " + row.range_text + " | " +
           row.help + " |\n";
  }
  return out;
}

std::string parameter_tables_markdown() {
  std::string out;
  for (const std::string& section : parameter_sections()) {
    out += "<!-- params:" + section + " -->\n" + parameter_table_markdown(section) + "<!-- /params:" + section + " -->\n\n";
  }
  return out;
}

std::string update_parameter_tables(const std::string& doc) {
  std::string out = doc;
  for (const std::string& section : parameter_sections()) {
    const std::string open = "<!-- params:" + section + " -->\n";
    const std::string close = "<!-- /params:" + section + " -->";
    const std::size_t begin = out.find(open);
    if (begin == std::string::npos) continue;
    const std::size_t end = out.find(close, begin);
    if (end == std::string::npos) continue;
    out.replace(begin + open.size(), end - begin - open.size(), parameter_table_markdown(section));
  }
  return out;
}

std::vector<std::string> parameter_marker_problems(const std::string& doc) {
  const std::vector<std::string> sections = parameter_sections();
  const auto declared = [&sections](const std::string& name) {
    return std::find(sections.begin(), sections.end(), name) != sections.end();
  };
  const auto position = [&doc](std::size_t at) {
    const std::size_t line = 1 + static_cast<std::size_t>(std::count(doc.begin(), doc.begin() + at, '\n'));
    const std::size_t newline = doc.rfind('\n', at);  // at is a '<', never a newline
    const std::size_t col = newline == std::string::npos ? at + 1 : at - newline;
    return std::to_string(line) + ":" + std::to_string(col) + ": ";
  };
  std::vector<std::string> problems;
  std::vector<std::string> seen;
  std::optional<std::pair<std::string, std::size_t>> open;  // the block being read
  constexpr std::string_view kOpen = "<!-- params:", kClose = "<!-- /params:";
  std::size_t markers = 0;
  for (std::size_t at = doc.find("<!-- "); at != std::string::npos; at = doc.find("<!-- ", at + 1)) {
    const bool closing = doc.compare(at, kClose.size(), kClose) == 0;
    if (!closing && doc.compare(at, kOpen.size(), kOpen) != 0) continue;
    ++markers;
    const std::size_t name_at = at + (closing ? kClose.size() : kOpen.size());
    const std::size_t end = doc.find(" -->", name_at);
    const std::size_t eol = doc.find('\n', name_at);
    if (end == std::string::npos || (eol != std::string::npos && eol < end)) {
      problems.push_back(position(at) + "a params marker not closed on its line; expected <!-- " +
                         std::string(closing ? "/" : "") + "params:SECTION -->");
      continue;
    }
    const std::string name = doc.substr(name_at, end - name_at);
    if (!declared(name)) {
      problems.push_back(position(at) + "unknown params section '" + name + "'; expected one of: " +
                         [&sections] {
                           std::string list;
                           for (const std::string& s : sections) list += (list.empty() ? "" : ", ") + s;
                           return list;
                         }());
      continue;
    }
    if (!closing) {
      if (open) problems.push_back(position(open->second) + "<!-- params:" + open->first +
                                   " --> is not closed before the next block; expected <!-- /params:" +
                                   open->first + " -->");
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
        problems.push_back(position(at) + "section '" + name + "' is marked twice; expected one block per section");
      }
      seen.push_back(name);
      if (doc.compare(end + 4, 1, "\n") != 0) {
        problems.push_back(position(at) + "text after <!-- params:" + name +
                           " --> on its line; expected the marker alone on its line");
      }
      open.emplace(name, at);
    } else if (!open || open->first != name) {
      problems.push_back(position(at) + "<!-- /params:" + name + " --> closes no open block; expected <!-- params:" +
                         name + " --> before it");
    } else {
      open.reset();
    }
  }
  if (open) {
    problems.push_back(position(open->second) + "<!-- params:" + open->first +
                       " --> is never closed; expected <!-- /params:" + open->first + " -->");
  }
  if (markers == 0) {
    problems.push_back("1:1: no <!-- params:SECTION --> marker; expected at least one block to update "
                       "(see docs/scenarios.md)");
  }
  return problems;
}

}  // namespace railcosim::scenarios
