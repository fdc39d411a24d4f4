// controller.information (trains::InformationModel): the `paper` model against a straightforward
// reference loop of the paper's equations written here, the memory fill at t_0 (eq. 13) in both
// models, and the maximum sample age of the `network` model (issue 14, causes 1-4).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/sim_context.h"
#include "net/attack.h"
#include "net/gsmr_network.h"
#include "net/ideal_network.h"
#include "trains/fleet.h"
#include "test/sanitized_build.h"

namespace railcosim::trains {
namespace {

// The section 4 example as the paper's analysis states it: θ_i(t) from the current states at
// every sampling instant, the neighbours' estimates x̂_j taken at every sampling instant (and
// moved on with their nominal closed loop e^{(A-BK)τ} within the period), the memory filled with
// θ_i(0) at t = 0, the corrected observer (15) with D d̂ (docs/model.md §2.3), the local DOB,
// u = -K x̂ - F d̂. The stacked system is integrated with classical RK4 (10 sub-steps per
// sampling period): an independent transcription, not railcosim's per-agent exact propagation.
// (With x̂_j coupled continuously instead, the trigger times drift by milliseconds and train 1's
// count over 30 s changes by 17 %: with the rank-1 Θ the trigger fires in bursts whenever Cθ
// crosses 0, and the number of bursts is sensitive to any change of the discretisation.)
struct ReferenceResult {
  std::vector<int> triggers;  // per follower, the t = 0 sample included
  std::vector<double> final_position_error;
};

ReferenceResult reference_loop(const FleetConfig& c, double duration_s) {
  const int n = static_cast<int>(c.followers.size());
  const double h = c.sampling_period.seconds();
  const ControlGains& g = c.gains;
  Eigen::Matrix2d a;
  a << 0, 1, 0, 0;
  const Eigen::Vector2d b(0, 1);
  const Eigen::RowVector2d k(g.k[0], g.k[1]);
  const Eigen::Vector2d l(g.l[0], g.l[1]);
  const Eigen::RowVector2d cc(c.amets.c[0], c.amets.c[1]);
  const Eigen::RowVector2d f(g.f[0], g.f[1]);
  Eigen::Matrix2d d, e;
  d << g.d[0][0], g.d[0][1], g.d[1][0], g.d[1][1];
  e << g.e[0][0], g.e[0][1], g.e[1][0], g.e[1][1];
  // a_ij of the chain: i listens to i - 1 (the leader for i = 1) and i + 1.
  auto listens = [&](int i, int j) { return c.topology.edge_index(static_cast<net::NodeId>(j), static_cast<net::NodeId>(i)).has_value(); };
  std::vector<double> degree(n);
  for (int i = 1; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) degree[i - 1] += listens(i, j) ? 1.0 : 0.0;
  }
  // State per follower: x (2), d (2), x̂ (2), η (2).
  using State = std::vector<Eigen::Matrix<double, 8, 1>>;
  State z(n);
  for (int i = 0; i < n; ++i) {
    const FollowerConfig& fc = c.followers[i];
    Eigen::Vector2d x(fc.initial_position + (i + 1) * c.spacing, fc.initial_velocity);
    z[i].setZero();
    z[i].segment<2>(0) = x;
    z[i].segment<2>(2) = Eigen::Vector2d(fc.harmonic.d0[0], fc.harmonic.d0[1]);
    z[i].segment<2>(6) = -e * x;  // d̂(0) = 0
  }
  auto leader = [&](double t) {
    return Eigen::Vector2d(c.leader.initial_position + c.leader.initial_velocity * t, c.leader.initial_velocity);
  };
  std::vector<Eigen::Vector2d> theta_mem(n, Eigen::Vector2d::Zero());
  std::vector<Eigen::Vector2d> snap(n);
  // e^{(A-BK)τ} at the RK4 stage times τ = k dt/2 within a sampling period (k = 0 .. 2 sub),
  // computed once: the reference runs under sanitizers too.
  const int sub = 10;
  const double dt = h / sub;
  const Eigen::Matrix2d acl = a - b * k;
  std::vector<Eigen::Matrix2d> phi;
  for (int q = 0; q <= 2 * sub; ++q) phi.push_back((acl * (q * dt / 2)).exp());
  int stage = 0;  // index into phi: time since the last sampling instant
  auto derivative = [&](const State& s) {
    State ds(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d x = s[i].segment<2>(0), dist = s[i].segment<2>(2), xh = s[i].segment<2>(4),
                            eta = s[i].segment<2>(6);
      Eigen::Matrix2d chi;
      chi << 0, c.followers[i].harmonic.chi, -c.followers[i].harmonic.chi, 0;
      const Eigen::Vector2d dhat = eta + e * x;
      const double u = -(k * xh)(0) - (f * dhat)(0);
      Eigen::Vector2d theta_hat = degree[i] * xh;
      for (int j = 1; j <= n; ++j) {
        if (listens(i + 1, j)) theta_hat -= Eigen::Vector2d(phi[stage] * snap[j - 1]);
      }
      ds[i].segment<2>(0) = a * x + b * u + d * dist;
      ds[i].segment<2>(2) = chi * dist;
      ds[i].segment<2>(4) = a * xh + b * u + d * dhat + l * (cc * (theta_mem[i] - theta_hat))(0);
      ds[i].segment<2>(6) = chi * eta + (chi * e - e * a) * x - e * b * u - e * d * dhat;
    }
    return ds;
  };
  auto axpy = [&](const State& s, double w, const State& ds) {
    State out(n);
    for (int i = 0; i < n; ++i) out[i] = s[i] + w * ds[i];
    return out;
  };
  const std::vector<double>& w = c.amets.weights;
  std::vector<std::vector<Eigen::Vector2d>> memory(n);
  ReferenceResult r;
  r.triggers.assign(n, 0);
  const auto steps = static_cast<long>(std::llround(duration_s / h));
  for (long step = 0; step <= steps; ++step) {
    const double t = static_cast<double>(step) * h;
    for (int i = 0; i < n; ++i) {
      Eigen::Vector2d theta = degree[i] * z[i].segment<2>(0);
      for (int j = 0; j <= n; ++j) {
        if (listens(i + 1, j)) theta -= j == 0 ? leader(t) : Eigen::Vector2d(z[j - 1].segment<2>(0));
      }
      bool fire = step == 0;
      if (!fire) {
        Eigen::Vector2d mem = Eigen::Vector2d::Zero();
        for (std::size_t q = 0; q < w.size(); ++q) mem += w[q] * memory[i][q];
        const double th = std::tanh(c.amets.gamma * theta.squaredNorm());
        const double rho = c.amets.rho_min * th + c.amets.rho_max * (1 - th);
        const double ce = (cc * (mem - theta))(0), ct = (cc * theta)(0);
        fire = ce * ce - rho * ct * ct > 0;
      }
      if (fire) {
        ++r.triggers[i];
        if (step == 0) {
          memory[i].assign(w.size(), theta);
        } else {
          memory[i].insert(memory[i].begin(), theta);
          memory[i].pop_back();
        }
        theta_mem[i].setZero();
        for (std::size_t q = 0; q < w.size(); ++q) theta_mem[i] += w[q] * memory[i][q];
      }
    }
    if (step == steps) break;
    for (int i = 0; i < n; ++i) snap[i] = z[i].segment<2>(4);
    for (int s = 0; s < sub; ++s) {
      stage = 2 * s;
      const State k1 = derivative(z);
      stage = 2 * s + 1;
      const State k2 = derivative(axpy(z, dt / 2, k1));
      const State k3 = derivative(axpy(z, dt / 2, k2));
      stage = 2 * s + 2;
      const State k4 = derivative(axpy(z, dt, k3));
      for (int i = 0; i < n; ++i) z[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
  for (int i = 0; i < n; ++i) r.final_position_error.push_back(std::abs(z[i](0) - leader(duration_s)(0)));
  return r;
}

// The reference loop is plain Eigen: in the Debug + AddressSanitizer build it takes about 3 s per
// simulated second, so there it runs 10 s instead of the full example.
constexpr bool kSanitized = test::kSanitizedBuild;

FleetConfig example(InformationModel information, double duration_s) {
  FleetConfig c = FleetConfig::paper_example();
  c.information = information;
  c.detector = false;  // no attack: β_i = 0, as in the reference loop
  c.duration = core::whole_seconds(static_cast<std::int64_t>(duration_s));
  return c;
}

// Triggers of one run: every state sample a follower sent that was not a periodic attempt.
std::vector<std::uint64_t> triggers_of(const FleetSummary& s) {
  std::vector<std::uint64_t> out;
  for (const FollowerSummary& f : s.followers) out.push_back(f.sent - f.attempts - f.missing_attempts - f.heartbeats);
  return out;
}

FleetSummary run(const FleetConfig& c) {
  core::SimContext ctx(1);
  net::IdealNetwork network(ctx.scheduler, c.topology);
  Fleet fleet(ctx, network, c);
  return fleet.run();
}

TEST(PaperInformationModel, TriggerCountsAndErrorsMatchAReferenceLoopOfThePaperEquations) {
  const double duration = kSanitized ? 10.0 : 100.0;
  const FleetConfig c = example(InformationModel::paper, duration);
  const ReferenceResult ref = reference_loop(c, duration);
  const FleetSummary s = run(c);
  ASSERT_FALSE(s.diverged);
  const std::vector<std::uint64_t> ours = triggers_of(s);
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const double r = ref.triggers[i];
    EXPECT_NEAR(static_cast<double>(ours[i]), r, 0.03 * r) << "train " << i + 1;
    std::printf("train %zu: triggers %llu (reference %d), final |position error| %g m (reference %g m)\n", i + 1,
                static_cast<unsigned long long>(ours[i]), ref.triggers[i], s.followers[i].final_abs_position_error,
                ref.final_position_error[i]);
    const double fe = s.followers[i].final_abs_position_error;
    EXPECT_LT(fe, 2.0 * ref.final_position_error[i]) << "train " << i + 1;
    EXPECT_GT(fe, 0.5 * ref.final_position_error[i]) << "train " << i + 1;
  }
}

TEST(PaperInformationModel, TheNetworkModelDoesNotMatchTheReferenceLoop) {
  // The same comparison in the network model: θ_i from samples that arrive at the neighbours'
  // triggers (cause 1) and estimates predicted between messages (cause 2) change the trigger
  // counts by far more than 3 %, so the test above measures what the paper model fixes.
  if (kSanitized) GTEST_SKIP() << "a comparison of two models, 30 s of the reference loop: optimised builds only";
  const double duration = 30.0;
  const ReferenceResult ref = reference_loop(example(InformationModel::paper, duration), duration);
  FleetConfig c = example(InformationModel::network, duration);
  c.follower_heartbeat = core::Time::zero();
  const std::vector<std::uint64_t> ours = triggers_of(run(c));
  double worst = 0.0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(ours[i]) / ref.triggers[i] - 1.0));
  }
  EXPECT_GT(worst, 0.10);
}

// θ_i(0) of follower i from the configured initial states (eq. 10 on the chain).
Vec2 theta_at_start(const FleetConfig& c, int i) {
  auto x = [&](int j) {
    if (j == 0) return Vec2{c.leader.initial_position, c.leader.initial_velocity};
    const FollowerConfig& f = c.followers[j - 1];
    return Vec2{f.initial_position + j * c.spacing, f.initial_velocity};
  };
  const int n = static_cast<int>(c.followers.size());
  const Vec2 xi = x(i);
  Vec2 th{0.0, 0.0};
  for (int j = 0; j <= n; ++j) {
    if (!c.topology.edge_index(static_cast<net::NodeId>(j), static_cast<net::NodeId>(i))) continue;
    const Vec2 xj = x(j);
    th[0] += xi[0] - xj[0];
    th[1] += xi[1] - xj[1];
  }
  return th;
}

TEST(InformationModel, TheMemoryHoldsThetaAtTimeZeroInBothModels) {
  for (const InformationModel m : {InformationModel::paper, InformationModel::network}) {
    FleetConfig c = example(m, 1.0);
    core::SimContext ctx(1);
    net::IdealNetwork network(ctx.scheduler, c.topology);
    Fleet fleet(ctx, network, c);
    // paper: filled at t = 0; network: once the t = 0 samples are delivered (used at t = h).
    ctx.scheduler.run_until(m == InformationModel::paper ? core::Time::zero() : c.sampling_period);
    for (int i = 1; i <= 3; ++i) {
      const TriggerMemory& mem = fleet.agent(static_cast<net::NodeId>(i)).state().memory;
      ASSERT_EQ(mem.stored(), 1u) << to_string(m) << " train " << i;
      const Vec2 expected = theta_at_start(c, i);
      for (std::size_t q = 0; q < mem.size(); ++q) {
        EXPECT_DOUBLE_EQ(mem.sample(q)[0], expected[0]) << to_string(m) << " train " << i;
        EXPECT_DOUBLE_EQ(mem.sample(q)[1], expected[1]) << to_string(m) << " train " << i;
      }
    }
  }
}

// Steps the attack-on-train-3 example (its radio denied 30-34 s) instant by instant and returns
// the largest age of a source sample at any instant where a follower (`only`: that one) stored
// θ_i in its memory.
double oldest_sample_stored(core::Time max_age, InformationModel information = InformationModel::network,
                            net::NodeId only = 0) {
  FleetConfig c = FleetConfig::paper_example();
  c.max_sample_age = max_age;
  c.information = information;
  c.duration = core::whole_seconds(40);
  core::SimContext ctx(1);
  net::GsmrNetwork network(ctx.scheduler, ctx.random, c.topology, net::GsmrConfig::ideal());
  network.schedule_attacks({net::AttackWindow{net::AttackTarget::radio(3), core::whole_seconds(30),
                                              core::whole_seconds(34)}});
  Fleet fleet(ctx, network, c);
  std::vector<std::uint64_t> stored(4, 0);
  double oldest = 0.0;
  for (core::Time t = core::whole_seconds(29); t <= core::whole_seconds(40); t += c.sampling_period) {
    ctx.scheduler.run_until(t);
    for (net::NodeId i = 1; i <= 3; ++i) {
      const AgentState& st = fleet.agent(i).state();
      if (st.memory.stored() == stored[i]) continue;
      if (only != 0 && i != only) {
        stored[i] = st.memory.stored();
        continue;
      }
      if (stored[i] != 0) {
        for (const NeighbourSample& ns : st.latest) oldest = std::max(oldest, (t - ns.at).seconds());
      }
      stored[i] = st.memory.stored();
    }
  }
  return oldest;
}

TEST(NetworkInformationModel, NoSampleOlderThanTheMaximumAgeEntersTheMemory) {
  // Without a limit, a θ built from a sample of before the attack (> 4 s old) is stored at
  // recovery (cause 4); with the default limit nothing older than 2.5 s is.
  EXPECT_GT(oldest_sample_stored(core::Time::zero()), 4.0);
  const core::Time limit = FleetConfig{}.max_sample_age;
  EXPECT_LE(oldest_sample_stored(limit), limit.seconds());
}

TEST(PaperInformationModel, AtRecoveryTheAttackedTrainStoresOnlyCurrentValues) {
  // Cause 4 in the paper model: once train 3's radio is back its sources' values are those of
  // the instant, so every θ_3 stored is current (no age limit is involved).
  EXPECT_EQ(oldest_sample_stored(core::Time::zero(), InformationModel::paper, 3), 0.0);
}

}  // namespace
}  // namespace railcosim::trains

namespace railcosim::trains {
namespace {

// The mean |x̂_1(t) − train 2's prediction of it| over [1 s, seconds] of the example on the
// ideal network (network information model), sampled at every instant. (Before train 1's first
// trigger at 0.65 s both predictions start from the hello's estimate of t = 0, sent before the
// memory held anything.)
double mean_prediction_error(EstimatePrediction prediction, double seconds, const ControlGains& gains) {
  FleetConfig c = example(InformationModel::network, seconds);
  c.estimate_prediction = prediction;
  c.gains = gains;
  core::SimContext ctx(1);
  net::IdealNetwork network(ctx.scheduler, c.topology);
  Fleet fleet(ctx, network, c);
  const int slot = 0;  // train 2 listens to trains 1 and 3: train 1 is its first observer slot
  const int at = FollowerLayout{}.neighbour(slot);
  double sum = 0.0;
  long n = 0;
  for (core::Time t = core::whole_seconds(1); t <= c.duration; t += c.sampling_period) {
    ctx.scheduler.run_until(t);
    sum += std::abs(fleet.state(2)(at) - fleet.state(1)(FollowerLayout::xhat));
    ++n;
  }
  return sum / static_cast<double>(n);
}

TEST(NetworkInformationModel, TheClosedLoopPredictionOfANeighboursEstimateIncludesItsCorrection) {
  // Nominal: x̂_j moves with A − BK between messages and drifts by the neighbour's correction
  // L C (θ_mem,j − θ̂_j); closed loop: the correction is predicted from the sent input q_j.
  ControlGains slow;  // L = [2, 2]
  ControlGains fast;  // the certified observer of docs/model.md §3.5 (issue 3): L = [41.09, 3.150]
  fast.k = {0.0158114, 0.112468};
  fast.l = {41.0939, 3.15002};
  for (const ControlGains& g : {slow, fast}) {
    const double nominal = mean_prediction_error(EstimatePrediction::nominal, 20.0, g);
    const double closed = mean_prediction_error(EstimatePrediction::closed_loop, 20.0, g);
    std::printf("L = [%g, %g]: mean |x̂_1 - train 2's prediction| over 1-20 s: nominal %g m, closed loop %g m\n",
                g.l[0], g.l[1], nominal, closed);
    EXPECT_LT(closed, 0.5 * nominal) << "L = " << g.l[0] << ", " << g.l[1];
  }
}

}  // namespace
}  // namespace railcosim::trains

namespace railcosim::trains {
namespace {

TEST(PaperInformationModel, AtEveryInstantThetaUsesTheCurrentStatesAndThetaHatTheCurrentEstimates) {
  // Cause 1 (θ_i from samples extrapolated since the neighbour's last trigger) and cause 2
  // (neighbour estimates predicted open-loop between messages) are gone: stepping the example
  // instant by instant, every source sample is of this instant and equals the source's state,
  // and every observer slot holds the neighbour's current estimate.
  const FleetConfig c = example(InformationModel::paper, 2.0);
  core::SimContext ctx(1);
  net::IdealNetwork network(ctx.scheduler, c.topology);
  Fleet fleet(ctx, network, c);
  int checked = 0;
  for (core::Time t = core::Time::zero(); t <= c.duration; t += c.sampling_period) {
    ctx.scheduler.run_until(t);
    for (net::NodeId i = 1; i <= 3; ++i) {
      const Agent& ag = fleet.agent(i);
      int slot = 0;
      for (std::size_t k = 0; k < ag.params().sources.size(); ++k) {
        const net::NodeId j = ag.params().sources[k];
        const NeighbourSample& ns = ag.state().latest[k];
        ASSERT_EQ(ns.at, t);
        if (j == net::kLeader) {
          EXPECT_DOUBLE_EQ(ns.pos, c.leader.at(t.seconds()).position);
          continue;
        }
        EXPECT_EQ(ns.pos, fleet.state(j)(0));
        EXPECT_EQ(ns.vel, fleet.state(j)(1));
        const int at = FollowerLayout{}.neighbour(slot++);
        EXPECT_EQ(fleet.state(i)(at), fleet.state(j)(FollowerLayout::xhat));
        EXPECT_EQ(fleet.state(i)(at + 1), fleet.state(j)(FollowerLayout::xhat + 1));
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 2001 * 4);  // 2001 instants, 4 follower-to-follower links of the chain
}

}  // namespace
}  // namespace railcosim::trains

namespace railcosim::trains {
namespace {

TEST(NetworkInformationModel, ANeighbourWithoutNeighboursIsPredictedExactlyBetweenItsMessages) {
  // Train 1 listens to the leader only, train 2 to train 1 only: train 1's correction input
  // q_1 = C θ_mem,1 changes only at its triggers, which send it, so train 2's closed-loop
  // prediction of x̂_1 is exact at every instant (up to round-off). This fails if q is taken
  // before the trigger's store (one trigger out of date).
  FleetConfig c = example(InformationModel::network, 20.0);
  c.topology = net::Topology({{1, 0, 0}, {0, 1, 0}});
  c.followers.resize(2);
  core::SimContext ctx(1);
  net::IdealNetwork network(ctx.scheduler, c.topology);
  Fleet fleet(ctx, network, c);
  const int at = FollowerLayout{}.neighbour(0);
  double worst = 0.0;
  for (core::Time t = c.sampling_period * 2; t <= c.duration; t += c.sampling_period) {
    ctx.scheduler.run_until(t);
    const double scale = 1.0 + std::abs(fleet.state(1)(FollowerLayout::xhat));
    worst = std::max(worst, std::abs(fleet.state(2)(at) - fleet.state(1)(FollowerLayout::xhat)) / scale);
  }
  EXPECT_GT(fleet.agent(1).statistics().summary.sent, 10u);
  EXPECT_LT(worst, 1e-9);
}

TEST(NetworkInformationModel, TrainsWhoseHellosWereLostStillStart) {
  // Train 3's radio is denied for the first 10 s: trains 2 and 3 never hear each other's hello.
  // Once a source is unheard for max_sample_age after t_0 they make periodic attempts, which
  // announce them when the radio comes back, and both start; without it they wait for ever.
  // (They drift ~100 m off meanwhile: nothing controls them for 10 s; measured 3 mm at 60 s.)
  FleetConfig c = FleetConfig::paper_example();
  c.gains.k = {5.0, 5.6};  // the shipped paper scenarios' gains (docs/model.md §3.5)
  c.gains.l = {40.5, 27.0};
  c.duration = core::whole_seconds(60);
  core::SimContext ctx(1);
  net::GsmrNetwork network(ctx.scheduler, ctx.random, c.topology, net::GsmrConfig::ideal());
  network.schedule_attacks({net::AttackWindow{net::AttackTarget::radio(3), core::Time::zero(),
                                              core::whole_seconds(10)}});
  Fleet fleet(ctx, network, c);
  const FleetSummary s = fleet.run();
  ASSERT_FALSE(s.diverged);
  for (net::NodeId i = 2; i <= 3; ++i) {
    EXPECT_GT(fleet.agent(i).state().memory.stored(), 1u) << "train " << i;
    EXPECT_LT(s.followers[i - 1].final_abs_position_error, 0.05) << "train " << i;
  }
}

}  // namespace
}  // namespace railcosim::trains
