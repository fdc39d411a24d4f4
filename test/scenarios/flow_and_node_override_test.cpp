// emit_flow (one-line YAML for campaign database columns) reads back to the same tree, and
// apply_override with a parsed value node keeps the value's marks and marks the key.
#include <gtest/gtest.h>

#include <string>

#include "scenarios/overrides.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"
#include "scenarios/yaml_emitter.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::scenarios {
namespace {

// Kinds, scalar texts, quoting and keys (not marks).
bool same_tree(const YamlNode& a, const YamlNode& b) {
  if (a.kind != b.kind || a.scalar != b.scalar || a.quoted != b.quoted || a.keys != b.keys ||
      a.items.size() != b.items.size() || a.values.size() != b.values.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    if (!same_tree(a.items[i], b.items[i])) return false;
  }
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (!same_tree(a.values[i], b.values[i])) return false;
  }
  return true;
}

std::string flow_of(const std::string& yaml) { return emit_flow(parse_yaml(yaml, "v.yaml")); }

TEST(EmitFlow, WritesScalarsListsAndMappingsOnOneLine) {
  EXPECT_EQ(flow_of("34"), "34");
  EXPECT_EQ(flow_of("adaptive"), "adaptive");
  EXPECT_EQ(flow_of("\"radio:3\""), "\"radio:3\"");
  EXPECT_EQ(flow_of("[0.5, 0.5]"), "[0.5, 0.5]");
  EXPECT_EQ(flow_of("{target: \"radio:3\", start: 30, duration: 4}"), "{target: \"radio:3\", start: 30, duration: 4}");
  EXPECT_EQ(flow_of("null"), "null");
  EXPECT_EQ(flow_of("[]"), "[]");
  EXPECT_EQ(flow_of("{}"), "{}");
}

TEST(EmitFlow, ABlockTreeReadsBackToTheSameTree) {
  const std::string yaml =
      "a:\n"
      "  - 1\n"
      "  - [x, 'y z', \"q\\\"uote\"]\n"
      "b: {c: 2.5e-3, d: ~, e: 'tab\\there'}\n"
      "'odd key: yes': true\n";
  const YamlNode tree = parse_yaml(yaml, "v.yaml");
  const std::string flow = emit_flow(tree);
  EXPECT_EQ(flow.find('\n'), std::string::npos) << flow;
  EXPECT_TRUE(same_tree(parse_yaml(flow, "f.yaml"), tree)) << flow;
}

TEST(EmitFlow, APlainScalarThatCannotStayPlainOnOneLineIsQuoted) {
  const std::string flow = flow_of("text: a, b\n");
  EXPECT_EQ(flow, "{text: \"a, b\"}");
}

const std::string kScenario =
    "simulation:\n"
    "  duration: 100\n"
    "trains:\n"
    "  leader: {position: 24000, velocity: 60}\n"
    "  followers:\n"
    "    - {position: 16000, velocity: 55}\n"
    "attacks:\n"
    "  - {target: \"radio:1\", start: 20, end: 30}\n";

const SourceMark kKey{"c.yaml", 4, 3};

std::string error_of_reading(YamlNode tree) {
  try {
    scenario_from_tree(tree);
  } catch (const ValidationError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(NodeOverride, TheValueKeepsItsOwnMarks) {
  YamlNode tree = parse_yaml(kScenario, "s.yaml");
  const YamlNode value = parse_yaml("x: [1, 2, high]\n", "c.yaml").values[0];  // c.yaml:1:4
  apply_override(tree, "amets.weights", value, kKey);
  EXPECT_EQ(error_of_reading(tree),
            "c.yaml:1:11: error: amets.weights[2] = 'high' is not a number; expected a number > 0");
}

TEST(NodeOverride, AnUnknownKeyIsMarkedAtTheKey) {
  YamlNode tree = parse_yaml(kScenario, "s.yaml");
  apply_override(tree, "amets.rho_maxx", parse_yaml("0.2", "c.yaml"), kKey);
  EXPECT_EQ(error_of_reading(tree), "c.yaml:4:3: error: unknown key 'rho_maxx' in amets; did you mean 'rho_max'?");
}

TEST(NodeOverride, APathErrorIsMarkedAtTheKey) {
  YamlNode tree = parse_yaml(kScenario, "s.yaml");
  try {
    apply_override(tree, "attacks[2].end", parse_yaml("40", "c.yaml"), kKey);
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    EXPECT_EQ(std::string(e.what()),
              "c.yaml:4:3: error: attacks[2] does not exist (attacks has 1 entries); expected an index in [0, 0]");
  }
}

TEST(NodeOverride, AReplacedKeyIsMarkedAtTheKey) {
  YamlNode tree = parse_yaml(kScenario, "s.yaml");
  apply_override(tree, "attacks[0].end", parse_yaml("35", "c.yaml"), kKey);
  EXPECT_EQ(tree.find("attacks")->items[0].key_marks[2].line, 4);
  EXPECT_DOUBLE_EQ(scenario_from_tree(tree).attacks[0].end_s, 35.0);
}

}  // namespace
}  // namespace railcosim::scenarios
