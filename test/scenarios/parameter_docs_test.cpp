// The parameter declarations feed docs/scenarios.md, and the scenario layer's defaults are the
// models' (one default per parameter).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "scenarios/parameter_docs.h"
#include "scenarios/scenario_loader.h"

namespace railcosim::scenarios {
namespace {

std::string doc_text() {
  std::ifstream in(std::string(RAILCOSIM_SOURCE_DIR) + "/docs/scenarios.md", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string default_of(const std::string& section, const std::string& key) {
  for (const ParameterRow& row : parameter_rows()) {
    if (row.section == section && row.key == key) return row.default_text;
  }
  return "(not declared)";
}

TEST(ParameterDocs, TheTablesInDocsScenariosMdAreUpToDate) {
  const std::string doc = doc_text();
  ASSERT_FALSE(doc.empty());
  EXPECT_EQ(update_parameter_tables(doc), doc) << "run: railcosim params --update docs/scenarios.md";
}

TEST(ParameterDocs, EveryDeclaredKeyAppearsInTheDocWithItsUnitAndDefault) {
  const std::string doc = doc_text();
  for (const ParameterRow& row : parameter_rows()) {
    const std::string open = "<!-- params:" + row.section + " -->\n";
    const std::size_t begin = doc.find(open);
    ASSERT_NE(begin, std::string::npos) << "no table for section " << row.section;
    const std::string table = doc.substr(begin, doc.find("<!-- /params:" + row.section, begin) - begin);
    const bool as_is = row.default_text == "required" || row.default_text.starts_with('`');
    std::string cells = "| `";
    cells.append(row.key).append("` | ").append(row.unit.empty() ? "–" : row.unit).append(" | ");
    if (!as_is) cells.append("`");
    cells.append(row.default_text);
    if (!as_is) cells.append("`");
    cells.append(" |");
    EXPECT_NE(table.find(cells), std::string::npos) << row.section << "." << row.key << ": " << cells;
  }
}

TEST(ParameterDocs, TheDocTablesNameNoUndeclaredKey) {
  const std::string doc = doc_text();
  std::set<std::string> declared;
  for (const ParameterRow& row : parameter_rows()) declared.insert(row.section + "." + row.key);
  const std::regex block("<!-- params:([a-z.]+) -->\n([^]*?)<!-- /params:");
  const std::regex first_cell("\\n\\| `([^`]+)` \\|");
  std::size_t blocks = 0;
  for (auto b = std::sregex_iterator(doc.begin(), doc.end(), block); b != std::sregex_iterator(); ++b) {
    ++blocks;
    const std::string section = (*b)[1];
    const std::string body = std::string("\n").append((*b)[2].str());
    for (auto c = std::sregex_iterator(body.begin(), body.end(), first_cell); c != std::sregex_iterator(); ++c) {
      EXPECT_EQ(declared.count(section + "." + (*c)[1].str()), 1u) << section << "." << (*c)[1];
    }
  }
  EXPECT_EQ(blocks, parameter_sections().size());
}

TEST(ParameterDocs, EveryScenarioDefaultIsTheModelDefault) {
  std::size_t compared = 0;
  for (const ParameterRow& row : parameter_rows()) {
    if (row.model_default_text.empty() || row.optional_field || !row.constant_default || row.default_text == "required") continue;
    EXPECT_EQ(row.default_text, row.model_default_text) << row.section << "." << row.key;
    ++compared;
  }
  EXPECT_GE(compared, 25u);  // vehicle, amets, detector, fleet-level keys
}

TEST(ParameterDocs, ANewlyExposedKeyShowsTheModelsDefault) {
  EXPECT_EQ(default_of("network", "rbc_service"), "0.001");
  EXPECT_EQ(default_of("network", "sizes.header_bits"), "74");
  EXPECT_EQ(default_of("controller", "leader_heartbeat"), "1");
  EXPECT_EQ(default_of("simulation", "max_substep"), "0.0005");
  EXPECT_EQ(default_of("detector", "period"), "0.05");
  EXPECT_EQ(default_of("detector", "guard"), "`simulation.sampling_period`");
}

// outputs.files, a list, was described only in prose: `railcosim params` did not list it. Its row
// gives the words and the default, and the default is what an absent key means.
TEST(ParameterDocs, OutputsFilesIsListedWithItsWordsAndDefault) {
  const std::string table = parameter_table_markdown("outputs");
  EXPECT_NE(table.find("| `files` | – | `[timeseries, packets, events]` | a list of `timeseries` \\| `packets` \\| "
                       "`events` | which of timeseries.csv, packets.csv, events.csv to write ([] = none); "
                       "summary.json and scenario.yaml are always written |\n"),
            std::string::npos)
      << table;
  const std::string minimal =
      "simulation: {duration: 10}\ntrains:\n  leader: {position: 24000, velocity: 60}\n"
      "  followers: [{position: 16000, velocity: 55}]\n";
  const Scenario absent = load_scenario_text(minimal, "d.yaml");
  EXPECT_TRUE(absent.outputs.timeseries && absent.outputs.packets && absent.outputs.events);
  const Scenario none = load_scenario_text(minimal + "outputs: {files: []}\n", "d.yaml");
  EXPECT_FALSE(none.outputs.timeseries || none.outputs.packets || none.outputs.events);
}

TEST(ParameterDocs, AbsentKeysMeanTheDocumentedDefaults) {
  const Scenario s = load_scenario_text(
      "simulation: {duration: 10}\n"
      "trains:\n"
      "  leader: {position: 24000, velocity: 60}\n"
      "  followers: [{position: 16000, velocity: 55}]\n",
      "d.yaml");
  EXPECT_EQ(default_of("amets", "rho_max"), "0.3");
  EXPECT_EQ(default_of("trains.vehicle", "mass"), "977.3");
  EXPECT_DOUBLE_EQ(s.amets.rho_max, 0.3);
  EXPECT_DOUBLE_EQ(s.detector.period_s, 0.05);
  EXPECT_DOUBLE_EQ(s.detector.guard_s, 0.001);
  EXPECT_EQ(s.detector.relay, "always");
  EXPECT_DOUBLE_EQ(s.leader.vehicle.mass_t, 977.3);
  EXPECT_DOUBLE_EQ(s.leader.vehicle.max_traction_power_kw, 18400.0);
  EXPECT_FALSE(s.controller.leader_heartbeat_s.has_value());
}

}  // namespace
}  // namespace railcosim::scenarios
