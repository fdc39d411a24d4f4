// Closed-loop consensus on the paper's section 4 example (ideal network, ideal trains).
#include <gtest/gtest.h>

#include "core/sim_context.h"
#include "net/ideal_network.h"
#include "trains/fleet.h"

namespace railcosim::trains {
namespace {

FleetSummary run_example(FleetConfig config) {
  core::SimContext ctx(1);
  net::IdealNetwork network(ctx.scheduler, config.topology);
  Fleet fleet(ctx, network, std::move(config));
  return fleet.run();
}

TEST(FleetConsensus, FollowersReachConsensusOnThePaperExampleWithTheLocalDisturbanceObserver) {
  FleetConfig config = FleetConfig::paper_example();
  config.duration = core::whole_seconds(100);
  const FleetSummary s = run_example(config);
  ASSERT_FALSE(s.diverged);
  ASSERT_EQ(s.followers.size(), 3u);
  for (const FollowerSummary& f : s.followers) {
    EXPECT_LT(f.final_abs_position_error, 0.05) << "train " << f.train;
    EXPECT_LT(f.final_abs_velocity_error, 0.05) << "train " << f.train;
    EXPECT_GT(f.suppressed, 0u);
  }
}

TEST(FleetConsensus, TheInitialErrorsOfTheExampleAreZeroInPositionAndMinusFivePlusFivePlusTenInVelocity) {
  FleetConfig config = FleetConfig::paper_example();
  core::SimContext ctx(1);
  net::IdealNetwork network(ctx.scheduler, config.topology);
  Fleet fleet(ctx, network, config);
  const double expected_dv[3] = {-5.0, 5.0, 10.0};
  for (net::NodeId i = 1; i <= 3; ++i) {
    EXPECT_DOUBLE_EQ(fleet.state(i)(0) - config.leader.initial_position, 0.0);
    EXPECT_DOUBLE_EQ(fleet.state(i)(1) - config.leader.initial_velocity, expected_dv[i - 1]);
  }
}

TEST(FleetConsensus, ATrainHalfASpacingOffItsSlotMarksTheRunDiverged) {
  FleetConfig config = FleetConfig::paper_example();
  config.duration = core::whole_seconds(1);
  config.followers[2].initial_position -= 0.5 * config.spacing + 1.0;  // 4001 m behind its slot
  const FleetSummary s = run_example(config);
  EXPECT_TRUE(s.diverged);
  EXPECT_DOUBLE_EQ(s.diverged_at, 0.0);
  EXPECT_FALSE(s.non_finite_train.has_value());  // by the limit, not a blow-up
  config.divergence_limit = 1e5;  // an explicit limit replaces s/2
  EXPECT_FALSE(run_example(config).diverged);
}

// A gain beyond double range makes u = -K x infinite in the first step: the run stops as
// diverged, and says it was train 1's non-finite state (it said only "diverged", as if by the limit).
TEST(FleetConsensus, AStateThatBecomesNonFiniteStopsTheRunNamingTheTrain) {
  FleetConfig config = FleetConfig::paper_example();
  config.duration = core::whole_seconds(1);
  config.gains.k = {1e308, 1e308};
  const FleetSummary s = run_example(config);
  EXPECT_TRUE(s.diverged);
  EXPECT_DOUBLE_EQ(s.diverged_at, 0.001);
  EXPECT_EQ(s.non_finite_train, std::optional<net::NodeId>(1));
}

}  // namespace
}  // namespace railcosim::trains
