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

}  // namespace
}  // namespace railcosim::scenarios
