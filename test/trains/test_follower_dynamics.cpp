// Propagation of one follower's augmented system and its disturbance observer.
#include <gtest/gtest.h>

#include <cmath>

#include "trains/follower_dynamics.h"

namespace railcosim::trains {
namespace {

FollowerModelSpec spec_for(double chi) {
  FollowerModelSpec s;
  s.chi = chi;
  s.degree = 2.0;
  s.n_neighbours = 1;
  s.dob = DobMode::local;
  return s;
}

Eigen::VectorXd initial_state(const FollowerModel& m, const Mat2& e) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(m.layout().size());
  z(0) = 24000.0;
  z(1) = 65.0;
  z(FollowerLayout::d) = 4.0;
  z(FollowerLayout::d + 1) = 2.5;
  z(FollowerLayout::xhat) = 1.5;
  z(FollowerLayout::xhat + 1) = -0.5;
  z(FollowerLayout::eta) = -(e[0][0] * z(0) + e[0][1] * z(1));
  z(FollowerLayout::eta + 1) = -(e[1][0] * z(0) + e[1][1] * z(1));
  z(m.layout().neighbour(0)) = 0.7;
  z(m.layout().theta_mem()) = 0.3;
  z(m.layout().theta_mem() + 1) = -0.2;
  z(m.layout().a0()) = 0.1;
  return z;
}

TEST(FollowerDynamics, TheLocalDisturbanceObserverErrorConvergesForEachGustFrequencyOfThePaper) {
  for (double chi : {1.2, 2.3, 3.1}) {
    const FollowerModelSpec s = spec_for(chi);
    const FollowerModel m(s, 0.01, 1e-3);
    Eigen::VectorXd z = initial_state(m, s.gains.e);
    auto error = [&] {
      const Eigen::Vector2d dhat = m.disturbance_estimate(z);
      return std::hypot(z(FollowerLayout::d) - dhat(0), z(FollowerLayout::d + 1) - dhat(1));
    };
    const double e0 = error();
    for (int k = 0; k < 15000; ++k) m.step(z, 0.01 * k);  // 150 s
    // ė_d = (χ̌ - E D) e_d decays like exp(-0.09 t) with the paper's D and E.
    EXPECT_LT(error(), 1e-4 * e0) << "chi = " << chi;
  }
}

TEST(FollowerDynamics, ExactPropagationMatchesAFineRk4ReferenceInTheIdealMode) {
  const FollowerModelSpec s = spec_for(2.3);
  const FollowerModel m(s, 0.01, 1e-3);
  ASSERT_TRUE(m.linear());
  Eigen::VectorXd exact = initial_state(m, s.gains.e);
  Eigen::VectorXd rk4 = exact;
  for (int k = 0; k < 1000; ++k) {  // 10 s
    m.step(exact, 0.01 * k);
    m.step_rk4_reference(rk4, 0.01 * k, 20);
  }
  EXPECT_LT((exact - rk4).lpNorm<Eigen::Infinity>(), 1e-8 * exact.lpNorm<Eigen::Infinity>());
}

TEST(FollowerDynamics, LawsonRk4MatchesAFineRk4ReferenceInTheRealisticForceLimitedMode) {
  FollowerModelSpec s = spec_for(1.2);
  s.gains.k = {2.0, 3.0};  // large demand: the traction and braking limits are active
  s.mode = TrainMode::realistic;
  LineProfile line;
  line.segments = {{23000.0, 25000.0, 12.0, 3000.0, 1500.0}};
  s.line = &line;
  s.offset = 0.0;
  s.cosine_gusts = {{30e3, 1.0, 5.0}};
  const FollowerModel m(s, 0.01, 2.5e-3);
  ASSERT_FALSE(m.linear());
  Eigen::VectorXd lawson = initial_state(m, s.gains.e);
  lawson(FollowerLayout::xhat) = 30.0;  // demand -60 m/s^2 at the start: saturated
  Eigen::VectorXd rk4 = lawson;
  double force_min = 0.0;
  for (int k = 0; k < 1000; ++k) {  // 10 s
    m.step(lawson, 0.01 * k);
    m.step_rk4_reference(rk4, 0.01 * k, 200);
    double force = 0.0;
    m.applied(lawson, &force);
    force_min = std::min(force_min, force);
  }
  // The BCU never brakes harder than the 0.7 m/s^2 service brake, and the limit was reached.
  EXPECT_GE(force_min, -0.7 * s.train.mass * (1.0 + 1e-12));
  EXPECT_LT(force_min, -0.69 * s.train.mass);
  EXPECT_LT((lawson - rk4).lpNorm<Eigen::Infinity>(), 1e-6 * lawson.lpNorm<Eigen::Infinity>());
}

TEST(FollowerDynamics, FollowersWithEqualLinearInputsShareOnePartAndStepExactlyAsAlone) {
  FollowerModelCache cache;
  FollowerModelSpec a = spec_for(2.3);
  a.offset = 8000.0;
  FollowerModelSpec b = spec_for(2.3);
  b.offset = 16000.0;  // the offset does not enter the linear part
  const FollowerModel alone(a, 0.01, 1e-3);
  const FollowerModel first(a, 0.01, 1e-3, &cache);
  const FollowerModel second(b, 0.01, 1e-3, &cache);
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_EQ(&first.system_matrix(), &second.system_matrix());
  Eigen::VectorXd z1 = initial_state(alone, a.gains.e);
  Eigen::VectorXd z2 = z1;
  for (int k = 0; k < 100; ++k) {
    alone.step(z1, 0.01 * k);
    second.step(z2, 0.01 * k);
  }
  for (Eigen::Index i = 0; i < z1.size(); ++i) EXPECT_EQ(z1(i), z2(i)) << i;
  // Any input of the linear part that differs gives a part of its own.
  FollowerModelSpec c = spec_for(3.1);
  const FollowerModel third(c, 0.01, 1e-3, &cache);
  FollowerModelSpec d = spec_for(2.3);
  d.gains.l[0] = 2.5;
  const FollowerModel fourth(d, 0.01, 1e-3, &cache);
  const FollowerModel fifth(a, 0.02, 1e-3, &cache);
  EXPECT_EQ(cache.size(), 4u);
  EXPECT_NE(&third.system_matrix(), &first.system_matrix());
}

// The closed-loop prediction of a neighbour's estimate depends on K, L, C, the neighbour's
// degree and h only: one per distinct input, whatever the number of followers, and the very
// matrices (bit for bit) of G_j = [[A − BK − l̄_jj LC, L], [0, 0]] built by hand.
TEST(FollowerDynamics, NeighbourPredictorsAreSharedPerDistinctInputAndAreTheClosedLoopWithItsCorrection) {
  FollowerModelCache cache;
  const ControlGains g;
  const auto deg2 = cache.predictor(g, 2.0, 0.1);
  EXPECT_EQ(cache.predictor(g, 2.0, 0.1), deg2);
  const auto deg1 = cache.predictor(g, 1.0, 0.1);
  EXPECT_NE(deg1, deg2);
  EXPECT_NE(cache.predictor(g, 2.0, 0.01), deg2);
  ControlGains other = g;
  other.l[1] = 3.0;
  EXPECT_NE(cache.predictor(other, 2.0, 0.1), deg2);
  EXPECT_EQ(cache.predictor(g, 1.0, 0.1), deg1);

  Eigen::Matrix3d gen = Eigen::Matrix3d::Zero();
  gen(0, 1) = 1.0;
  gen(1, 0) = -g.k[0];
  gen(1, 1) = -g.k[1];
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) gen(r, c) -= 2.0 * g.l[r] * g.c[c];
    gen(r, 2) = g.l[r];
  }
  const Eigen::MatrixXd step = matrix_exponential(Eigen::MatrixXd(gen * 0.1));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(deg2->generator(r, c), gen(r, c)) << r << "," << c;
      EXPECT_EQ(deg2->step(r, c), step(r, c)) << r << "," << c;
    }
  }
  // q_j is held: the last row of the step is [0 0 1].
  EXPECT_EQ(deg2->step(2, 0), 0.0);
  EXPECT_EQ(deg2->step(2, 2), 1.0);
}

}  // namespace
}  // namespace railcosim::trains
