// scenarios::GainCache: each distinct (problem, L, K) is verified once, however often asked.
#include <gtest/gtest.h>

#include <stdexcept>

#include "scenarios/gain_cache.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/simulation.h"

namespace railcosim::scenarios {
namespace {

synthesis::GainProblem paper_problem() {
  return make_gain_problem(load_scenario(std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/attack-train3.yaml"));
}

Eigen::MatrixXd column(double a, double b) { return Eigen::MatrixXd{{a}, {b}}; }
Eigen::MatrixXd row(double a, double b) { return Eigen::MatrixXd{{a, b}}; }

TEST(GainCache, TheSameProblemAndGainsAreVerifiedOnce) {
  GainCache cache;
  const synthesis::GainProblem p = paper_problem();
  const auto first = cache.verify(p, column(2, 2), row(0.25, 1));
  const auto second = cache.verify(p, column(2, 2), row(0.25, 1));
  EXPECT_EQ(first, second);  // the same result, not a second verification
  EXPECT_EQ(cache.verified(), 1u);
  EXPECT_FALSE(first->gains_accepted);
  EXPECT_EQ(first->summary, synthesis::verify(p, column(2, 2), row(0.25, 1)).summary);
}

TEST(GainCache, OtherGainsOrAnotherProblemAreVerifiedAgain) {
  GainCache cache;
  synthesis::GainProblem p = paper_problem();
  cache.verify(p, column(2, 2), row(0.25, 1));
  cache.verify(p, column(2, 2), row(0.5, 1));
  p.epsilon = 0.2;
  cache.verify(p, column(2, 2), row(0.5, 1));
  EXPECT_EQ(cache.verified(), 3u);
  EXPECT_EQ(cache.solved(), 0u);  // verifications and syntheses are kept apart
}

TEST(GainCache, AVerificationThatThrowsIsTriedAgainByTheNextCaller) {
  GainCache cache;
  synthesis::GainProblem p = paper_problem();
  p.laplacian(0, 1) = 0.0;  // not symmetric: verify refuses it
  EXPECT_THROW(cache.verify(p, column(2, 2), row(0.25, 1)), std::invalid_argument);
  EXPECT_THROW(cache.verify(p, column(2, 2), row(0.25, 1)), std::invalid_argument);
}

// The design search depends on its bounds too: another accel_max is another synthesis. The key
// is compared, not solved (a synthesis costs about a second).
TEST(GainCache, TheDesignKeyTellsSearchBoundsApart) {
  const synthesis::GainProblem p = paper_problem();
  synthesis::SynthesisOptions bounded;
  bounded.accel_max = 2.0;
  synthesis::SynthesisOptions slower;
  slower.pole_max = 2.0;
  EXPECT_EQ(gain_design_key(p, {}), gain_design_key(p, {}));
  EXPECT_NE(gain_design_key(p, {}), gain_design_key(p, bounded));
  EXPECT_NE(gain_design_key(p, {}), gain_design_key(p, slower));
  bounded.accel_max = 3.0;
  EXPECT_NE(gain_design_key(p, bounded), gain_design_key(p, synthesis::SynthesisOptions{.accel_max = 2.0}));
}

TEST(GainCache, TheScenarioBoundsReachTheSearchOptions) {
  Scenario s = load_scenario(std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/attack-train3.yaml",
                             {"lmi.accel_max=2", "lmi.pole_max=3"});
  const synthesis::SynthesisOptions o = make_synthesis_options(s);
  ASSERT_TRUE(o.accel_max.has_value());
  EXPECT_DOUBLE_EQ(*o.accel_max, 2.0);
  EXPECT_DOUBLE_EQ(o.pole_max, 3.0);
  EXPECT_FALSE(make_synthesis_options(load_scenario(std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/attack-train3.yaml"))
                   .accel_max.has_value());
}

}  // namespace
}  // namespace railcosim::scenarios
