// The inputs in test/fuzz/regressions/ that made a fuzz target fail, replayed as unit tests:
// each must now be refused with a positioned ValidationError, quickly.
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenarios/scenario_loader.h"
#include "scenarios/validation_error.h"

namespace railcosim::scenarios {
namespace {

std::string regression(const std::string& name) {
  std::ifstream in(std::string(RAILCOSIM_SOURCE_DIR) + "/test/fuzz/regressions/fuzz_scenario_loader/" + name,
                   std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FuzzRegressions, TheAliasBombIsRefusedAtAnAliasBeforeExpandingIt) {
  const std::string text = regression("alias-bomb.yaml");
  ASSERT_FALSE(text.empty());
  try {
    load_scenario_text(text, "alias-bomb.yaml");
    FAIL() << "the alias bomb was accepted";
  } catch (const ValidationError& e) {
    // Refused by the alias budget itself, before any expansion (not later at the node limit).
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the aliases expand to more than"));
    EXPECT_GT(e.where().line, 0);
  }
}

}  // namespace
}  // namespace railcosim::scenarios
