// evaluate_trigger_quiet_first and the lazy ϱ_i: the same decisions and values as evaluating
// eq. (12)-(13) in full, bit for bit, at every instant.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/random_stream.h"
#include "trains/amets.h"
#include "trains/lazy_threshold.h"

namespace railcosim::trains {
namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// θ and memories over many orders of magnitude, near the trigger's boundary as often as not:
// the memory sample is θ moved by a fraction of ‖θ‖ chosen around sqrt(ϱ) (the boundary of (12)).
struct Case {
  AmetsParams params;
  TriggerMemory memory{1};
  Vec2 theta{0.0, 0.0};
};

Case random_case(core::RandomStream& rng) {
  Case c;
  c.params.weights = {1.0};
  c.params.rho_min = std::pow(10.0, rng.uniform(-12.0, -0.5));
  c.params.rho_max = std::min(1.0, c.params.rho_min * std::pow(10.0, rng.uniform(0.0, 6.0)));
  c.params.gamma = std::pow(10.0, rng.uniform(-8.0, 4.0));
  c.params.validate();
  const double scale = std::pow(10.0, rng.uniform(-8.0, 6.0));
  c.theta = {scale * rng.normal(), scale * rng.normal()};
  const double ct = c.theta[0] + c.theta[1];
  const double step = ct * std::sqrt(rng.uniform(0.0, 1.2) * c.params.rho_max) * (rng.bernoulli(0.5) ? 1.0 : -1.0);
  c.memory.store({c.theta[0] + step, c.theta[1]});
  return c;
}

TEST(AmetsQuietFirst, DecidesAsTheFullEvaluationAndWhereItEvaluatesGivesTheSameBits) {
  core::RandomStream rng(17, "amets-quiet-first");
  int deferred = 0, quiet = 0, fired = 0;
  for (int k = 0; k < 400000; ++k) {
    const Case c = random_case(rng);
    const TriggerEvaluation full = evaluate_trigger(c.params, c.memory, c.theta);
    const TriggerEvaluation fast = evaluate_trigger_quiet_first(c.params, c.memory, c.theta);
    ASSERT_EQ(fast.fire, full.fire) << k;
    if (fast.deferred) {
      ASSERT_FALSE(full.fire) << k;
      ++deferred;
    } else {
      ASSERT_EQ(bits(fast.h), bits(full.h)) << k;
      ASSERT_EQ(bits(fast.threshold), bits(full.threshold)) << k;
    }
    quiet += full.fire ? 0 : 1;
    fired += full.fire ? 1 : 0;
  }
  // The cases straddle the boundary, and the bound decides most quiet ones without the tanh.
  EXPECT_GT(fired, 40000);
  EXPECT_GT(deferred, quiet / 2);
}

// At the boundary itself, (C e)² within a few ulp of ϱ_i (C θ)²: nothing is deferred that the
// full evaluation would fire.
TEST(AmetsQuietFirst, AtTheBoundaryWithinAFewUlpItDecidesAsTheFullEvaluation) {
  core::RandomStream rng(23, "amets-boundary");
  int fired = 0, quiet = 0;
  for (int k = 0; k < 100000; ++k) {
    Case c = random_case(rng);
    const double rho = trigger_threshold(c.params, c.theta);
    const double ct = c.theta[0] + c.theta[1];
    const double step = std::sqrt(rho) * ct * (1.0 + 1e-16 * static_cast<double>(static_cast<int>(rng.uniform_index(13)) - 6));
    c.memory = TriggerMemory(1);
    c.memory.store({c.theta[0] + step, c.theta[1]});
    const TriggerEvaluation full = evaluate_trigger(c.params, c.memory, c.theta);
    const TriggerEvaluation fast = evaluate_trigger_quiet_first(c.params, c.memory, c.theta);
    ASSERT_EQ(fast.fire, full.fire) << k;
    ASSERT_TRUE(!fast.deferred || !full.fire) << k;
    (full.fire ? fired : quiet)++;
  }
  EXPECT_GT(fired, 10000);
  EXPECT_GT(quiet, 10000);
}

TEST(AmetsQuietFirst, TheLowerBoundIsBelowTheThresholdByItsMargin) {
  core::RandomStream rng(5, "amets-lower-bound");
  for (int k = 0; k < 400000; ++k) {
    const Case c = random_case(rng);
    const AmetsParams& p = c.params;
    const double lo = adaptive_threshold_lower_bound(p.rho_min, p.rho_max, p.gamma, c.theta);
    const double rho = trigger_threshold(p, c.theta);
    ASSERT_GE(lo, 0.0);
    ASSERT_LE(lo, rho * (1.0 - 9e-14)) << k;
  }
}

TEST(AmetsQuietFirst, NonFiniteOrZeroInputsDecideAsTheFullEvaluation) {
  AmetsParams p;
  TriggerMemory memory(p.memory());
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Vec2 mem : {Vec2{0.0, 0.0}, Vec2{1.0, -2.0}, Vec2{inf, 0.0}, Vec2{nan, 1.0}}) {
    memory = TriggerMemory(p.memory());
    memory.store(mem);
    for (const Vec2 theta : {Vec2{0.0, 0.0}, Vec2{-0.0, 0.0}, Vec2{1.0, -1.0}, Vec2{inf, 0.0}, Vec2{inf, -inf},
                             Vec2{nan, 0.0}, Vec2{1e300, 1e300}, Vec2{1e-300, 0.0}}) {
      const TriggerEvaluation full = evaluate_trigger(p, memory, theta);
      const TriggerEvaluation fast = evaluate_trigger_quiet_first(p, memory, theta);
      EXPECT_EQ(fast.fire, full.fire) << theta[0] << " " << theta[1] << " / " << mem[0] << " " << mem[1];
      if (!fast.deferred) {
        EXPECT_EQ(bits(fast.h), bits(full.h));
      }
    }
  }
}

// Valid but subnormal ϱ_i, ϱ_M: the roundings of (13) are absolute there, and a relative margin
// would put the bound above ϱ (found by review: deferred while the full evaluation fires).
TEST(AmetsQuietFirst, WithSubnormalThresholdsThereIsNoBoundAndTheDecisionIsTheFullOne) {
  AmetsParams p;
  p.weights = {1.0};
  p.rho_min = 0x1p-1074;
  p.rho_max = 0x1p-1073;
  p.gamma = 0.4236;
  p.c = {1e300, 1.0};
  p.validate();
  const Vec2 theta{1.0, 0.0};
  EXPECT_EQ(adaptive_threshold_lower_bound(p.rho_min, p.rho_max, p.gamma, theta), 0.0);
  const Vec2 theta_mem{1.0, 2.8e138};
  const TriggerEvaluation full = evaluate_trigger(p, theta_mem, theta);
  const TriggerEvaluation fast = evaluate_trigger_quiet_first(p, theta_mem, theta);
  ASSERT_TRUE(full.fire);
  EXPECT_TRUE(fast.fire);
  EXPECT_FALSE(fast.deferred);
  EXPECT_EQ(bits(fast.h), bits(full.h));
  // Subnormal thresholds with ordinary data: every decision the full one.
  core::RandomStream rng(31, "amets-subnormal");
  for (int k = 0; k < 100000; ++k) {
    AmetsParams q;
    q.weights = {1.0};
    q.rho_min = std::ldexp(1.0 + rng.uniform(), -1074 + static_cast<int>(rng.uniform_index(120)));
    q.rho_max = std::min(1.0, q.rho_min * std::pow(2.0, rng.uniform(0.0, 200.0)));
    q.gamma = std::pow(10.0, rng.uniform(-8.0, 4.0));
    q.c = {std::pow(10.0, rng.uniform(-3.0, 300.0)), 1.0};
    q.validate();
    const double scale = std::pow(10.0, rng.uniform(-8.0, 150.0));
    const Vec2 th{scale * rng.normal(), scale * rng.normal()};
    const Vec2 mem{th[0] + scale * rng.normal(), th[1] + scale * rng.normal()};
    const TriggerEvaluation f = evaluate_trigger(q, mem, th);
    const TriggerEvaluation g = evaluate_trigger_quiet_first(q, mem, th);
    ASSERT_EQ(g.fire, f.fire) << k;
    ASSERT_TRUE(!g.deferred || !f.fire) << k;
  }
}

TEST(AmetsQuietFirst, TheFixedLawIsNeverDeferred) {
  AmetsParams p;
  p.law = ThresholdLaw::fixed;
  TriggerMemory memory(p.memory());
  memory.store({1.0, 1.0});
  const TriggerEvaluation ev = evaluate_trigger_quiet_first(p, memory, {1.0, 1.0});
  EXPECT_FALSE(ev.deferred);
  EXPECT_EQ(ev.threshold, p.fixed_threshold);
}

TEST(LazyThreshold, ADeferredValueIsTriggerThresholdOfTheParametersAtTheDeferral) {
  core::RandomStream rng(9, "lazy-threshold");
  for (int k = 0; k < 10000; ++k) {
    const Case c = random_case(rng);
    AmetsParams p = c.params;
    const double expected = trigger_threshold(p, c.theta);
    LazyThreshold lazy;
    lazy.defer(p, c.theta);
    p.rho_min /= 2.0;  // a later change of the parameters does not reach the deferred value
    p.gamma *= 3.0;
    ASSERT_EQ(bits(lazy.value()), bits(expected)) << k;
    ASSERT_EQ(bits(lazy.value()), bits(expected)) << k;  // computed once, read again
  }
  LazyThreshold lazy;
  AmetsParams fixed;
  fixed.law = ThresholdLaw::fixed;
  lazy.defer(fixed, {3.0, 4.0});
  EXPECT_EQ(lazy.value(), fixed.fixed_threshold);
  lazy.set(0.25);
  EXPECT_EQ(lazy.value(), 0.25);
}

}  // namespace
}  // namespace railcosim::trains
