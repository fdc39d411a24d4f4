// Issue 12 (scale): the YAML tree of a large scenario is ~30 times its text; what keeps it small.
#include <gtest/gtest.h>

#include <string>

#include "scenarios/validation_error.h"
#include "scenarios/yaml_tree.h"

namespace railcosim::scenarios {
namespace {

TEST(YamlTreeMemory, EveryMarkOfAFileSharesOneFileName) {
  const std::string file = "a-scenario-name-longer-than-fifteen.yaml";
  const YamlNode root = parse_yaml("simulation: {duration: 10}\nlist: [1, 2, {a: 3}]\n", file);
  const YamlNode& list = *root.find("list");
  const std::string* name = &root.mark.file.str();
  EXPECT_EQ(*name, file);
  // The same string object, not a copy per mark.
  EXPECT_EQ(&root.key_marks[1].file.str(), name);
  EXPECT_EQ(&list.mark.file.str(), name);
  EXPECT_EQ(&list.items[2].find("a")->mark.file.str(), name);
  EXPECT_EQ(&list.items[2].key_marks[0].file.str(), name);
  // ... and an error still names it.
  try {
    parse_yaml("a: 1\na: 2\n", file);
    FAIL() << "a duplicate key must be refused";
  } catch (const ValidationError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file + ":2:1: error: duplicate key 'a'", 0), 0u) << e.what();
  }
}

TEST(YamlTreeMemory, ListsAndMappingsHoldNoSpareRoom) {
  const YamlNode root = parse_yaml("list: [1, 2, 3, 4, 5]\nmap: {a: 1, b: 2, c: 3}\n", "m.yaml");
  const YamlNode& list = *root.find("list");
  EXPECT_EQ(list.items.capacity(), 5u);
  const YamlNode& map = *root.find("map");
  EXPECT_EQ(map.keys.capacity(), 3u);
  EXPECT_EQ(map.key_marks.capacity(), 3u);
  EXPECT_EQ(map.values.capacity(), 3u);
}

}  // namespace
}  // namespace railcosim::scenarios
