// `railcosim gains SCENARIO --json` (outputs/gains_json.h): one JSON document a parser reads, with
// Theorem 2's verdict and every Theorem 1 check; the cut-off observer check of issue 14 in it.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#ifdef RAILCOSIM_CLI  // the railcosim program's path (test/outputs/extra.cmake)

namespace {

const std::string kSource(RAILCOSIM_SOURCE_DIR);

// stdout of the command and its exit status.
std::pair<std::string, int> run(const std::string& args) {
  const std::string command = std::string(RAILCOSIM_CLI) + " " + args + " 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

const nlohmann::json* check(const nlohmann::json& doc, const std::string& prefix) {
  for (const nlohmann::json& c : doc["verify"]["checks"]) {
    if (c["name"].get<std::string>().rfind(prefix, 0) == 0) return &c;
  }
  return nullptr;
}

TEST(GainsJson, ThePaperScenarioParsesAndNamesTheorem2Infeasible) {
  const auto [out, status] = run("gains " + kSource + "/scenarios/paper/no-attack.yaml --json");
  ASSERT_EQ(status, 0);
  const nlohmann::json doc = nlohmann::json::parse(out);  // throws if it is not one JSON document
  EXPECT_FALSE(doc["theorem2"]["feasible"].get<bool>());
  EXPECT_TRUE(doc["theorem2"]["structural_obstruction"].get<bool>());
  EXPECT_LT(doc["theorem2"]["margin"].get<double>(), 0.0);
  EXPECT_TRUE(doc["synthesis"].is_null());  // the scenario gives its gains
  EXPECT_EQ(doc["gains"]["K"].size(), 2u);
  const nlohmann::json* joint = check(doc, "(29)+(30) per mode");
  ASSERT_NE(joint, nullptr);
  EXPECT_EQ((*joint)["kind"], "gain");
  EXPECT_FALSE((*joint)["holds"].get<bool>());
  EXPECT_FALSE(doc["verify"]["gains_accepted"].get<bool>());
}

TEST(GainsJson, TheCutOffObserverOfTrain3IsUnstableForTheSignFlippedPaperGains) {
  const auto [out, status] = run("gains " + kSource +
                                 "/scenarios/paper/no-attack.yaml --json --set 'gains.K=[864.8314, 767.2462]' "
                                 "--set 'gains.L=[41.09, 3.150]'");
  ASSERT_EQ(status, 0);
  const nlohmann::json doc = nlohmann::json::parse(out);
  const nlohmann::json* train3 = check(doc, "attacked train 3: A - BK - lbar_ii*L*C");
  ASSERT_NE(train3, nullptr);
  EXPECT_EQ((*train3)["kind"], "eigenvalues");
  EXPECT_FALSE((*train3)["holds"].get<bool>());
  EXPECT_NEAR((*train3)["value"].get<double>(), 3.85, 0.01);  // the largest real part
}

}  // namespace

#endif  // RAILCOSIM_CLI
