#pragma once
// The declared parameters of a scenario file as rows and Markdown tables: what
// `railcosim params` prints and what docs/scenarios.md embeds between the markers
//   <!-- params:SECTION -->  ...  <!-- /params:SECTION -->
// (update_parameter_tables() rewrites those blocks; a test checks the doc is up to date).
#include <string>
#include <vector>

namespace railcosim::scenarios {

struct ParameterRow {
  std::string section;  // "simulation", "trains.vehicle", "network", ...
  std::string key;      // within the section; groups joined by '.', e.g. "davis.c0"
  std::string unit;
  std::string default_text;        // what an absent key means (the scenario layer's value)
  std::string model_default_text;  // the model struct's default, if a model declares the key
  std::string range_text;
  std::string help;
  bool optional_field = false;  // unset in the scenario: the model (or preset) decides
  bool constant_default = true;  // false when the default depends on other keys (default_note)
};

// Every declared scenario parameter, section by section, in file order.
std::vector<ParameterRow> parameter_rows();
std::vector<std::string> parameter_sections();
// One section's table: "| key | unit | default | range | meaning |" and a row per parameter.
std::string parameter_table_markdown(const std::string& section);
// Every section, each inside its markers.
std::string parameter_tables_markdown();
// `doc` with each marked block replaced by the current table (unknown sections are left alone).
std::string update_parameter_tables(const std::string& doc);
// What is wrong with the markers of `doc`, one "LINE:COL: what, expected what" per problem: a
// marker of no declared section, an opening marker without its closing one (or the reverse), a
// section marked twice, or no marker at all. Empty: update_parameter_tables() does what it says.
std::vector<std::string> parameter_marker_problems(const std::string& doc);

}  // namespace railcosim::scenarios
