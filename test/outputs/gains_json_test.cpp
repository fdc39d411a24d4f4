// `railcosim gains SCENARIO --json` (outputs/gains_json.h): one JSON document a parser reads, with
// Theorem 2's verdict and every Theorem 1 check; the cut-off observer check of issue 14 in it.
#include <gtest/gtest.h>

#include <cmath>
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

// Issue 14.4: the design search and the (29)/(30)/(31) trade-off are in the document for every
// scenario, also one that gives its gains.
TEST(GainsJson, TheDesignSearchAndTheCertificateOfTheGainsAreReported) {
  const auto [out, status] = run("gains " + kSource + "/scenarios/paper/no-attack.yaml --json");
  ASSERT_EQ(status, 0);
  const nlohmann::json doc = nlohmann::json::parse(out);
  const nlohmann::json& design = doc["design"];
  ASSERT_TRUE(design.is_object());
  EXPECT_TRUE(design["feasible"].get<bool>());
  EXPECT_EQ(design["K"].size(), 2u);
  const double best = design["best_rho_M"].get<double>();
  EXPECT_GT(best, 0.0);
  EXPECT_LT(best, design["paper_rho_M"].get<double>());  // ϱ_M = 0.3 is beyond any K in the bounds
  EXPECT_GE(design["max_certified_rho_M"].get<double>(), design["certified_rho_M"].get<double>());
  EXPECT_TRUE(design["bounds"]["accel_max_mps2"].is_null());  // no hidden cap
  for (const nlohmann::json* c : {&design["certificate"], &doc["certificate"]}) {
    ASSERT_TRUE(c->is_object());
    const double eps = (*c)["epsilon"].get<double>(), Lambda = (*c)["Lambda_min"].get<double>();
    const double sigma = (*c)["scalars"]["sigma"].get<double>(), vartheta = (*c)["scalars"]["vartheta"].get<double>();
    const double rate = (eps - sigma) / ((eps + Lambda) * vartheta);
    EXPECT_NEAR((*c)["attack_retries_per_s"].get<double>(), rate, 1e-12 * rate);
    EXPECT_NEAR((*c)["attack_time_share"].get<double>(), rate * vartheta, 1e-12);
    EXPECT_LE((*c)["rho_M"].get<double>(), (*c)["max_rho_M"].get<double>());
  }
}

TEST(GainsJson, AnAccelerationBoundInTheScenarioBoundsTheDesign) {
  const auto [out, status] = run("gains " + kSource + "/scenarios/paper/no-attack.yaml --json --set lmi.accel_max=2");
  ASSERT_EQ(status, 0);
  const nlohmann::json doc = nlohmann::json::parse(out);
  const nlohmann::json& design = doc["design"];
  EXPECT_DOUBLE_EQ(design["bounds"]["accel_max_mps2"].get<double>(), 2.0);
  const double k1 = design["K"][0].get<double>(), k2 = design["K"][1].get<double>();
  EXPECT_LE(std::abs(k1) * design["bounds"]["position_ref_m"].get<double>() +
                std::abs(k2) * design["bounds"]["velocity_ref_mps"].get<double>(),
            2.0 * (1 + 1e-9));
}

TEST(GainsJson, SynthesizedGainsCarryTheSearchsCertificateNotACertificationAtTheProblemsEpsilon) {
  // With accel_max = 1 the search lowers ε below the problem's 0.25 to find a design; the
  // document's certificate must be that one (before the fix it said "(29) does not hold at
  // epsilon = 0.25" about the same gains).
  const auto [out, status] = run("gains " + kSource +
                                 "/scenarios/paper/no-attack.yaml --json --set gains=synthesize --set lmi.accel_max=1");
  ASSERT_EQ(status, 0);
  const nlohmann::json doc = nlohmann::json::parse(out);
  ASSERT_TRUE(doc["synthesis"]["feasible"].get<bool>());
  EXPECT_TRUE(doc["certificate"]["certified"].get<bool>());
  EXPECT_LT(doc["certificate"]["epsilon"].get<double>(), 0.25);
  EXPECT_EQ(doc["certificate"], doc["synthesis"]["certificate"]);
}

TEST(GainsJson, AFailedSynthesisReportsNoGains) {
  // No design within a pole bound of 1e-9 /s: exit 1, and `gains` must not show the scenario's
  // default gains as if synthesized (it said {"L":[2,2],"K":[0.25,1],"synthesized":true}).
  const auto [out, status] = run("gains " + kSource +
                                 "/scenarios/paper/no-attack.yaml --json --set gains=synthesize --set lmi.pole_max=1e-9");
  ASSERT_EQ(status, 1);
  const nlohmann::json doc = nlohmann::json::parse(out);
  EXPECT_FALSE(doc["synthesis"]["feasible"].get<bool>());
  EXPECT_TRUE(doc["synthesis"]["L"].is_null());
  EXPECT_TRUE(doc["gains"].is_null()) << doc["gains"].dump();
  EXPECT_TRUE(doc["certificate"].is_null());
  EXPECT_TRUE(doc["verify"].is_null());
}

}  // namespace

#endif  // RAILCOSIM_CLI
