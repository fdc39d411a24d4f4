// Why a long chain diverges with controller.estimate_prediction: closed_loop (docs/model.md §2.3a,
// "Long chains"). The linearised closed loop of a leader and N followers on a chain, written here
// as trains::Agent and trains::Fleet implement the network information model, with every follower
// triggering at the same instants every T = n·h: the Floquet multipliers of one period give the
// growth rate of each mode. T = h is the "trigger at every instant" limit; "never" is marginal
// (the held memory is an eigenvalue 1) and not computed. The model is checked against a Fleet at
// T = h (TheModelGivesTheFleetsSlowMode...); for T > h the fleet's event triggering has no fixed
// period, docs/model.md compares it with railcosim runs at several thresholds.
//
// Print the table of docs/model.md:
//   build/ci/test/test_trains --gtest_also_run_disabled_tests --gtest_filter='ChainStability.DISABLED_*'
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/sim_context.h"
#include "net/ideal_network.h"
#include "trains/amets.h"
#include "trains/fleet.h"
#include "trains/follower_dynamics.h"
#include "test/sanitized_build.h"

namespace railcosim::trains {
namespace {

// How a follower's copies of its neighbours' estimates x̂_j move between their messages.
enum class Prediction {
  closed_loop,      // [x̂_j; q_j] with [[A − BK − l̄_jj LC, L], [0, 0]], q_j as sent (the default)
  nominal,          // x̂_j with A − BK
  paper,            // x̂_j(t) and θ_i from the sources' current states (information: paper)
  // Probes, not options of the fleet:
  exact_estimates,  // x̂_j(t) exact, θ_i from the samples as in network
  self_refreshed,   // closed_loop, but the receiver i replaces j's held copy of x̂_i in q_j by
                    // its own current x̂_i (q_j − C x̂_i^{(j)}(t_k) + C x̂_i(t))
};

struct Mode {
  double rate = 0.0;       // ln|μ| / T of the Floquet multiplier μ, 1/s
  double frequency = 0.0;  // |arg μ| / (2π T), Hz
};

// No disturbance (the local DOB's error decouples), a constant-speed leader (its samples are
// exact, â0 = 0). Per follower i, in tracking-error coordinates:
//   ξ̇_i = A ξ_i − BK x̂_i,  x̂̇_i = (A − BK − l̄_ii LC) x̂_i + LC (θ_mem,i + Σ_j slot_ij)
// slot_ij (i's copy of x̂_j) moves with A − BK within a period and is set from the prediction at
// every instant (Agent::propagate_predicted). At a trigger at t: θ_i = l̄_ii ξ_i − Σ_j e^{A age}
// (j's last sample) enters the memory, then [x̂_i, q_i = C(θ_mem,i + Σ_j slot_ij)] and ξ_i are
// sent; they are applied at t + h (the fleet's one period of latency).
class ChainModel {
 public:
  ChainModel(int followers, Prediction p, double h)
      : n_(followers), p_(p), h_(h), weights_(AmetsParams{}.weights) {
    const ControlGains g;
    m_ = static_cast<int>(weights_.size());
    a_ << 0, 1, 0, 0;
    bk_ << 0, 0, g.k[0], g.k[1];
    abk_ = a_ - bk_;
    c_ << g.c[0], g.c[1];
    l_ << g.l[0], g.l[1];
    lc_ = l_ * c_;
    for (int i = 0; i < n_; ++i) {
      std::vector<int> nb;
      if (i > 0) nb.push_back(i - 1);
      if (i + 1 < n_) nb.push_back(i + 1);
      degree_.push_back(static_cast<double>(nb.size()) + (i == 0 ? 1.0 : 0.0));  // + a_10
      base_.push_back(dim_);
      dim_ += own() + kPerSlot * static_cast<int>(nb.size());
      nb_.push_back(std::move(nb));
    }
  }

  // The dominant mode over one period of n sampling instants, among the modes of frequency up
  // to max_hz (the slow consensus modes: max_hz = 0.1).
  Mode dominant(int n, double max_hz = 1e9) const {
    // The maps are sparse and the flow is block-diagonal per follower: cheap enough for the
    // sanitizer build (Debug), where dense products of this size take seconds each.
    const Eigen::MatrixXd flow = continuous();
    Eigen::MatrixXd step = Eigen::MatrixXd::Zero(dim_, dim_);
    for (int i = 0; i < n_; ++i) {
      const int size = (i + 1 < n_ ? base_[i + 1] : dim_) - base_[i];
      step.block(base_[i], base_[i], size, size) = (flow.block(base_[i], base_[i], size, size) * h_).exp();
    }
    using Sparse = Eigen::SparseMatrix<double>;
    const Sparse step_s = step.sparseView();
    const Sparse other = Sparse(deliver(false).sparseView()) * step_s;
    Eigen::MatrixXd phi = Sparse(deliver(true).sparseView()) * step_s;
    for (int k = 1; k < n; ++k) phi = other * phi;
    phi = Sparse(decide(n * h_).sparseView()) * phi;
    Eigen::EigenSolver<Eigen::MatrixXd> es(phi, false);
    const double period = n * h_;
    Mode best{-1e300, 0.0};
    for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) {
      const std::complex<double> mu = es.eigenvalues()(k);
      if (std::abs(mu) == 0.0) continue;
      const Mode m{std::log(std::abs(mu)) / period, std::abs(std::arg(mu)) / (2 * std::numbers::pi * period)};
      if (m.frequency <= max_hz && m.rate > best.rate) best = m;
    }
    return best;
  }

 private:
  // slot (2), prediction [x̂_j; q_j] (3), j's sample (2), the slot as sent with the owner's
  // estimate (2, for self_refreshed)
  static constexpr int kPerSlot = 9;
  int own() const { return 4 + 2 * m_ + 5; }
  int xi(int i) const { return base_[i]; }
  int xh(int i) const { return base_[i] + 2; }
  int mem(int i, int q) const { return base_[i] + 4 + 2 * q; }  // θ(t_k), θ(t_{k-1}), ...
  int out_xh(int i) const { return base_[i] + 4 + 2 * m_; }     // the sent estimate ...
  int out_q(int i) const { return out_xh(i) + 2; }              // ... its correction input
  int out_xi(int i) const { return out_q(i) + 1; }              // ... and the sent sample
  int slot(int i, int s) const { return base_[i] + own() + kPerSlot * s; }
  int pred(int i, int s) const { return slot(i, s) + 2; }
  int sample(int i, int s) const { return slot(i, s) + 5; }
  int out_slot(int i, int s) const { return slot(i, s) + 7; }
  int slot_of(int j, int i) const {  // j's slot for i
    return nb_[j][0] == i ? 0 : 1;
  }
  bool current_estimates() const { return p_ == Prediction::paper || p_ == Prediction::exact_estimates; }

  Eigen::MatrixXd continuous() const {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(dim_, dim_);
    for (int i = 0; i < n_; ++i) {
      m.block<2, 2>(xi(i), xi(i)) = a_;
      m.block<2, 2>(xi(i), xh(i)) = -bk_;
      m.block<2, 2>(xh(i), xh(i)) = abk_ - degree_[i] * lc_;
      for (int q = 0; q < m_; ++q) m.block<2, 2>(xh(i), mem(i, q)) = weights_[q] * lc_;
      for (std::size_t s = 0; s < nb_[i].size(); ++s) {
        m.block<2, 2>(xh(i), slot(i, static_cast<int>(s))) = lc_;
        m.block<2, 2>(slot(i, static_cast<int>(s)), slot(i, static_cast<int>(s))) = abk_;
      }
    }
    return m;
  }

  // e^{G_j h} of the prediction state [x̂_j; q_j] (trains::NeighbourPredictor::step).
  Eigen::Matrix3d predictor_h(int j) const {
    Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
    g.topLeftCorner<2, 2>() = abk_;
    if (p_ == Prediction::closed_loop || p_ == Prediction::self_refreshed) {
      g.topLeftCorner<2, 2>() -= degree_[j] * lc_;
      g.block<2, 1>(0, 2) = l_;
    }
    return (g * h_).exp();
  }

  // At an instant: the messages of the previous instant applied (fresh) or the predictions
  // stepped by h; then the slots set from them.
  Eigen::MatrixXd deliver(bool fresh) const {
    Eigen::MatrixXd apply = Eigen::MatrixXd::Identity(dim_, dim_);
    Eigen::MatrixXd set = Eigen::MatrixXd::Identity(dim_, dim_);
    for (int i = 0; i < n_; ++i) {
      for (std::size_t k = 0; k < nb_[i].size(); ++k) {
        const int s = static_cast<int>(k);
        const int j = nb_[i][k];
        const Eigen::Matrix3d e = predictor_h(j);
        apply.middleRows(pred(i, s), 3).setZero();
        if (p_ == Prediction::self_refreshed) {
          // pred = [x̂_j; q_j − C x̂_i^{(j)}], stepped with q = pred_q + C x̂_i(t).
          const Eigen::Matrix2d eq_c = e.block<2, 1>(0, 2) * c_;
          if (fresh) {
            const int sj = slot_of(j, i);
            apply.block<2, 2>(pred(i, s), out_xh(j)) = e.topLeftCorner<2, 2>();
            apply.block<2, 1>(pred(i, s), out_q(j)) = e.block<2, 1>(0, 2);
            apply.block<2, 2>(pred(i, s), out_slot(j, sj)) = -eq_c;
            apply(pred(i, s) + 2, out_q(j)) = 1.0;
            apply.block<1, 2>(pred(i, s) + 2, out_slot(j, sj)) = -c_;
          } else {
            apply.block<2, 2>(pred(i, s), pred(i, s)) = e.topLeftCorner<2, 2>();
            apply.block<2, 1>(pred(i, s), pred(i, s) + 2) = e.block<2, 1>(0, 2);
            apply(pred(i, s) + 2, pred(i, s) + 2) = 1.0;
          }
          apply.block<2, 2>(pred(i, s), xh(i)) = eq_c;
        } else if (fresh) {
          apply.block<3, 2>(pred(i, s), out_xh(j)) = e.leftCols<2>();
          apply.block<3, 1>(pred(i, s), out_q(j)) = e.col(2);
        } else {
          apply.block<3, 3>(pred(i, s), pred(i, s)) = e;
        }
        if (fresh) {
          apply.middleRows(sample(i, s), 2).setZero();
          apply.block<2, 2>(sample(i, s), out_xi(j)).setIdentity();
        }
        set.middleRows(slot(i, s), 2).setZero();
        set.block<2, 2>(slot(i, s), current_estimates() ? xh(j) : pred(i, s)).setIdentity();
      }
    }
    return set * apply;
  }

  // Every follower triggers: θ_i into the memory, then the messages. `age`: of the samples.
  Eigen::MatrixXd decide(double age) const {
    const Eigen::Matrix2d ea = (a_ * age).exp();  // the leader model's x + v τ, a = 0
    Eigen::MatrixXd store = Eigen::MatrixXd::Identity(dim_, dim_);
    Eigen::MatrixXd send = Eigen::MatrixXd::Identity(dim_, dim_);
    for (int i = 0; i < n_; ++i) {
      for (int q = m_ - 1; q >= 0; --q) store.middleRows(mem(i, q), 2).setZero();
      for (int q = m_ - 1; q >= 1; --q) store.block<2, 2>(mem(i, q), mem(i, q - 1)).setIdentity();
      store.block<2, 2>(mem(i, 0), xi(i)) = degree_[i] * Eigen::Matrix2d::Identity();
      for (std::size_t k = 0; k < nb_[i].size(); ++k) {
        const int s = static_cast<int>(k);
        if (p_ == Prediction::paper) {
          store.block<2, 2>(mem(i, 0), xi(nb_[i][k])) -= Eigen::Matrix2d::Identity();
        } else {
          store.block<2, 2>(mem(i, 0), sample(i, s)) -= ea;
        }
      }
      send.middleRows(out_xh(i), 5).setZero();
      send.block<2, 2>(out_xh(i), xh(i)).setIdentity();
      send.block<2, 2>(out_xi(i), xi(i)).setIdentity();
      for (int q = 0; q < m_; ++q) send.block<1, 2>(out_q(i), mem(i, q)) = weights_[q] * c_;
      for (std::size_t k = 0; k < nb_[i].size(); ++k) {
        const int s = static_cast<int>(k);
        send.block<1, 2>(out_q(i), slot(i, s)) = c_;
        send.middleRows(out_slot(i, s), 2).setZero();
        send.block<2, 2>(out_slot(i, s), slot(i, s)).setIdentity();
      }
    }
    return send * store;
  }

  int n_;
  Prediction p_;
  double h_;
  std::vector<double> weights_;
  int m_ = 0;
  int dim_ = 0;
  Eigen::Matrix2d a_, bk_, abk_, lc_;
  Eigen::RowVector2d c_;
  Eigen::Vector2d l_;
  std::vector<std::vector<int>> nb_;
  std::vector<double> degree_;
  std::vector<int> base_;
};

// Under the sanitizers (Debug) each model evaluation takes seconds: fewer cases there.
constexpr bool kSanitized = test::kSanitizedBuild;

constexpr double kH = 0.1;      // the scale benchmark's platoons
constexpr double kSlow = 0.1;   // Hz: the consensus modes, not the period-2T modes of large T

Mode slow(int followers, Prediction p, double period_s) {
  return ChainModel(followers, p, kH).dominant(static_cast<int>(std::lround(period_s / kH)), kSlow);
}

TEST(ChainStability, WithATriggerAtEveryInstantEveryPredictionIsStableOnChainsUpToTwelve) {
  for (Prediction p : {Prediction::closed_loop, Prediction::nominal, Prediction::paper}) {
    for (int n : kSanitized ? std::vector<int>{3, 9} : std::vector<int>{1, 3, 6, 9, 12}) {
      const Mode m = ChainModel(n, p, kH).dominant(1);
      EXPECT_LT(m.rate, 0.0) << "prediction " << static_cast<int>(p) << ", N = " << n;
    }
  }
}

TEST(ChainStability, MessagesHalfASecondApartMakeTheClosedLoopPredictionUnstableOnNineFollowers) {
  // The slow mode of the 9-follower platoon (railcosim: train 1 grows at +0.0055 /s, 58 s period).
  const Mode cl = slow(9, Prediction::closed_loop, 0.5);
  EXPECT_GT(cl.rate, 0.0);
  EXPECT_GT(1.0 / cl.frequency, 30.0);
  EXPECT_LT(1.0 / cl.frequency, 100.0);
  EXPECT_LT(slow(9, Prediction::nominal, 0.5).rate, 0.0);
  EXPECT_LT(slow(9, Prediction::paper, 0.5).rate, 0.0);
  // The samples' prediction of θ_i is not the cause: with exact neighbour estimates it is stable.
  EXPECT_LT(slow(9, Prediction::exact_estimates, 0.5).rate, 0.0);
  // The paper's three followers stay stable.
  EXPECT_LT(slow(3, Prediction::closed_loop, 0.5).rate, 0.0);
}

TEST(ChainStability, TheHeldCopyOfTheReceiversOwnEstimateInQjIsWhatDestabilises) {
  // closed_loop with only that term refreshed is stable where closed_loop is not.
  for (double t : kSanitized ? std::vector<double>{1.0} : std::vector<double>{0.5, 1.0}) {
    EXPECT_GT(slow(9, Prediction::closed_loop, t).rate, 0.0) << "T = " << t;
    EXPECT_LT(slow(9, Prediction::self_refreshed, t).rate, 0.0) << "T = " << t;
  }
}

TEST(ChainStability, TheLongerTheHoldTheShorterTheChainThatTheClosedLoopPredictionDestabilises) {
  EXPECT_LT(slow(6, Prediction::closed_loop, 0.3).rate, 0.0);
  EXPECT_GT(slow(6, Prediction::closed_loop, 1.0).rate, 0.0);
  EXPECT_LT(slow(6, Prediction::nominal, 1.0).rate, 0.0);
}

// Train 1's position error in a railcosim fleet: the scale benchmark's platoon without gusts
// (9 followers 2 km apart at 80 m/s, every third 0.5 m/s faster, h = 0.1 s), a trigger at nearly
// every instant (fixed threshold 1e-6). Returns the decay rate of the half-cycle peaks and the
// period from the zero crossings over 100-500 s.
Mode fleet_slow_mode(EstimatePrediction prediction) {
  FleetConfig c;
  const int n = 9;
  c.topology = net::Topology::chain(n);
  c.spacing = 2000.0;
  c.leader.initial_position = 2000.0 * n + 1000.0;
  c.leader.initial_velocity = 80.0;
  for (int i = 1; i <= n; ++i) {
    FollowerConfig f;
    f.initial_position = 2000.0 * (n - i) + 1000.0;
    f.initial_velocity = i % 3 == 0 ? 80.5 : 80.0;
    f.harmonic.d0[0] = f.harmonic.d0[1] = 0.0;
    c.followers.push_back(f);
  }
  c.sampling_period = core::milliseconds(100);
  c.hybrid_period = core::milliseconds(250);  // ϑ as the scale benchmark scales it
  c.detector = false;
  c.record_period = core::Time::zero();
  c.amets.law = ThresholdLaw::fixed;
  c.amets.fixed_threshold = 1e-6;
  c.estimate_prediction = prediction;
  c.duration = core::whole_seconds(500);
  core::SimContext ctx(1);
  net::IdealNetwork network(ctx.scheduler, c.topology);
  Fleet fleet(ctx, network, c);
  std::vector<double> crossings, peak_t, peak_log;
  double prev = 0.0, peak = 0.0, at = 0.0;
  for (core::Time t = core::whole_seconds(100); t <= c.duration; t += c.sampling_period) {
    ctx.scheduler.run_until(t);
    const double e = fleet.state(1)(0) - (c.leader.initial_position + 80.0 * t.seconds());
    if (prev != 0.0 && (e > 0.0) != (prev > 0.0)) {
      if (!crossings.empty()) {  // a whole half-cycle: its peak
        peak_t.push_back(at);
        peak_log.push_back(std::log(peak));
      }
      crossings.push_back(t.seconds());
      peak = 0.0;
    }
    if (std::abs(e) > peak) {
      peak = std::abs(e);
      at = t.seconds();
    }
    prev = e;
  }
  if (peak_t.size() <= 10 || crossings.size() < 2) {
    ADD_FAILURE() << peak_t.size() << " half-cycle peaks, " << crossings.size() << " zero crossings: no oscillation to fit";
    return {std::nan(""), std::nan("")};
  }
  const double k = static_cast<double>(peak_t.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t q = 0; q < peak_t.size(); ++q) {
    sx += peak_t[q];
    sy += peak_log[q];
    sxx += peak_t[q] * peak_t[q];
    sxy += peak_t[q] * peak_log[q];
  }
  const double half = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  return {(k * sxy - sx * sy) / (k * sxx - sx * sx), 1.0 / (2.0 * half)};
}

TEST(ChainStability, TheModelGivesTheFleetsSlowModeWithATriggerAtEveryInstant) {
  for (auto [fleet_p, model_p] : {std::pair{EstimatePrediction::closed_loop, Prediction::closed_loop},
                                  std::pair{EstimatePrediction::nominal, Prediction::nominal}}) {
    const Mode sim = fleet_slow_mode(fleet_p);
    const Mode model = ChainModel(9, model_p, kH).dominant(1, kSlow);
    std::printf("%s: fleet %+.5f /s, %.1f s; model %+.5f /s, %.1f s\n", to_string(fleet_p), sim.rate,
                1.0 / sim.frequency, model.rate, 1.0 / model.frequency);
    EXPECT_NEAR(sim.rate, model.rate, 0.05 * std::abs(model.rate)) << to_string(fleet_p);
    EXPECT_NEAR(sim.frequency, model.frequency, 0.02 * model.frequency) << to_string(fleet_p);
  }
}

// The table of docs/model.md §2.3a: the shortest unstable chain N* (0: none up to 16) and the
// slow mode of N = 9, per prediction and trigger period T.
TEST(ChainStability, DISABLED_PrintTable) {
  const char* names[] = {"closed_loop", "nominal", "paper", "exact_estimates", "self_refreshed"};
  for (int p = 0; p < 5; ++p) {
    std::printf("%-16s", names[p]);
    for (double t : {0.1, 0.3, 0.5, 0.7, 1.0, 1.5}) {
      int critical = 0;
      for (int n = 1; n <= 16 && critical == 0; ++n) {
        if (slow(n, static_cast<Prediction>(p), t).rate > 0.0) critical = n;
      }
      const Mode m = slow(9, static_cast<Prediction>(p), t);
      std::printf(" | T=%.1f N*=%2d N=9: %+.4f/s %3.0f s", t, critical, m.rate, 1.0 / m.frequency);
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace railcosim::trains
