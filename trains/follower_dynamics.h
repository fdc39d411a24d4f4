#pragma once
// The closed-loop dynamics of ONE follower between two sampling instants, as one augmented
// linear system plus a nonlinear residual, and its propagation (see docs/model.md §2).
//
// AUGMENTED STATE z (layout in FollowerLayout):
//   x      plant state [S_i + i s, v_i] (eq. 4), the truth
//   d      harmonic gust state (eq. 6), the truth
//   x̂      observer estimate of the tracking error ξ_i = x_i - x_0 (eq. 15, corrected)
//   η      disturbance-observer state (eqs. 16-17)
//   x̂_j    this train's prediction of each neighbour's estimate (received as messages)
//   held   θ_mem (2), ψ (2), â_0 (1): piecewise-constant inputs, set at sampling instants
//   u_hold (1, only with sampled_control): the controller's output, computed at each sampling
//          instant (control_law) and held until the next (a digital controller; an external one)
// LINEAR PART (team sign conventions: u = -K x̂ - F d̂, observer correction +L C (θ_mem - θ̂)):
//   u      = -K x̂ - F d̂ + â_0                       (19), â_0 only with leader feed-forward
//            (sampled_control: u = u_hold, set to this law's value at every sampling instant)
//   d̂      = η + E x   (local DOB)  |  η + E ψ (paper's literal 16)  |  0 (no DOB)
//   ẋ      = A x + B u + D d                          (7)
//   ḋ      = χ̌ d                                      (6)
//   θ̂      = deg_i x̂ - Σ_j x̂_j                        (below 15)
//   x̂̇      = A x̂ + B (u - â_0) + D d̂ + L C (θ_mem - θ̂)   (15, corrected)
//   η̇      = χ̌ η + (χ̌E - EA) x - E B u - E D d̂      (local DOB: ė_d = (χ̌ - E D) e_d)
//          | χ̌ η + (χ̌E - EA) ψ + E B K θ̂            (17, literal)
//   x̂̇_j    = (A - B K) x̂_j                            (neighbour's closed-loop estimate, D = BF)
// NONLINEAR RESIDUAL g(z, t) (realistic train, 1-cos gust):
//   r = u_applied - u with u_applied = (clamp(m u + F̂_R, -F_brake(v), F_trac(v)) - F̂_R)/m;
//   r enters wherever u does (plant, observer, local DOB: the TCU knows the applied force);
//   the plant also gets (F̂_R - F_R)/m - G(t)/m.
// PROPAGATION: when g ≡ 0 (ideal train, no 1-cos gust) z(t+h) = e^{M h} z(t) exactly; otherwise
// a Lawson (integrating-factor) RK4 with fixed sub-steps: exact for the linear part, 4th order
// for g (docs/model.md §2, "Numerics").
#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "trains/amets.h"
#include "trains/train_model.h"

namespace railcosim::trains {

using Mat2 = std::array<std::array<double, 2>, 2>;

enum class DobMode {
  none,     // d̂ = 0 ("without the disturbance observer", Figs. 4-5)
  local,    // d̂ = η + E x: needs only the train's own state and input
  literal,  // the paper's eqs. (16)-(18): d̂ = η + E ψ, driven by θ̂
};
const char* to_string(DobMode mode);

// The model matrices A, B are the double integrator of eq. (3); C is in AmetsParams.
struct ControlGains {
  Vec2 k = {0.25, 1.0};               // K (1x2), u = -K x̂: A - BK Hurwitz
  Vec2 l = {2.0, 2.0};                // L (2x1): A - λ L C Hurwitz for every eigenvalue λ of L̄
  Vec2 f = {-0.6, -0.6};              // F (1x2), D = B F (Assumption 3); paper section 4
  Mat2 d = {{{0.0, 0.0}, {-0.6, -0.6}}};   // D, paper section 4
  Mat2 e = {{{0.0, 0.0}, {-0.3, -0.3}}};   // E, paper section 4
  Vec2 c = {1.0, 1.0};                // C, paper section 4
};

struct FollowerLayout {
  static constexpr int x = 0, d = 2, xhat = 4, eta = 6, neighbours = 8;
  int n_neighbours = 0;
  bool held_control = false;  // FollowerModelSpec::sampled_control
  int theta_mem() const { return neighbours + 2 * n_neighbours; }
  int psi() const { return theta_mem() + 2; }
  int a0() const { return psi() + 2; }
  int u_hold() const { return a0() + 1; }  // only with held_control
  int size() const { return a0() + 1 + (held_control ? 1 : 0); }
  int neighbour(int j) const { return neighbours + 2 * j; }
};

struct FollowerModelSpec {
  ControlGains gains;
  DobMode dob = DobMode::local;
  double chi = 0.0;       // χ_i, the gust frequency the DOB is built for
  double degree = 1.0;    // deg_i = Σ_j a_ij + a_i0 (diagonal of L̄)
  int n_neighbours = 0;   // followers j with a_ij = 1
  bool feedforward = true;
  // The controller's output is sampled at each sampling instant and held (zero-order hold)
  // instead of acting continuously (controller.hold: sampled; needed by an external controller).
  bool sampled_control = false;
  // Nonlinear residual.
  TrainMode mode = TrainMode::ideal;
  TrainParams train;
  const LineProfile* line = nullptr;  // must outlive the model when mode == realistic
  double offset = 0.0;                // i * s: S_i = x[0] - offset
  std::vector<CosineGust> cosine_gusts;
};

// A matrix as the non-zeros of each row, for the per-step products: the paper's 15-state step
// matrix has 77 non-zeros of 225, and its rows come in pairs with the same pattern (the two
// components of x, d, x̂, η, x̂_j), which times() computes two at a time in one SSE2 packet;
// adjacent rows of other patterns share a packet too where that is cheaper (SparseRows::of), the
// other row's zeros multiplied as well (±0 products, as below).
// Each row's products are summed left to right from +0, which is exactly what Eigen's dense
// matrix-vector product computes (a column-major sweep that adds A(i,j) x(j) for j = 0, 1, ...
// to a zero accumulator, then adds that to a zeroed result): the skipped products are ±0, and
// adding ±0 to a sum changes at most the sign of a zero, which the final "+ 0.0" makes +0 in
// both; a packet does the same multiplications and additions per lane. So the results are
// bit-identical for finite x (0 · inf would be NaN densely; a non-finite state ends the run:
// Agent::observe).
// times() runs each block through a kernel chosen when the block is built: for up to
// kUnrolledColumns columns, one compiled for that count (no loop left: the paper case's step
// fell from 2 430 to 1 600 instructions per instant), beyond that the loop.
struct SparseRows {
  static constexpr int kUnrolledColumns = 24;
  using Kernel = void (*)(const int* col, const double* val, int count, const double* x, double* y);
  // Rows [row, row + rows) (rows = 1, or 2 over the columns where either has a non-zero, the
  // other's zeros stored too): the columns col[first, first + count), the values
  // val[value, value + rows * count) (two rows interleaved column by column).
  struct Block {
    int row = 0, rows = 1, first = 0, count = 0, value = 0;
    Kernel kernel = nullptr;
  };
  std::vector<Block> blocks;
  std::vector<int> col;
  std::vector<double> val;
  int n_rows = 0;
  static SparseRows of(const Eigen::MatrixXd& a);
  int rows() const { return n_rows; }
  // y = A x (y must not alias x).
  void times(const double* x, double* y) const;
};

// The linear part of a follower's model (M, e^{M h}, the output rows): everything that depends
// only on the gains, the DOB, χ, deg_i, the number of neighbours, feed-forward and the step.
// Followers with equal such inputs share one (a chain's middle followers all do): a 17-state
// model holds four 17x17 matrices, 9 KiB, which would be most of a train's memory at 10^4 trains.
struct FollowerLinearPart {
  Eigen::MatrixXd m;
  Eigen::RowVectorXd u_row;
  Eigen::MatrixXd dhat;  // 2 x n: d̂ = dhat z
  Eigen::VectorXd b_r;   // where the saturation residual enters
  Eigen::VectorXd b_p;   // where an extra plant acceleration enters
  int substeps = 1;
  Eigen::MatrixXd e_step;  // e^{M step}
  Eigen::MatrixXd e_sub;   // e^{M dt} (nonlinear models only)
  Eigen::MatrixXd e_half;  // e^{M dt/2} (nonlinear models only)
  SparseRows e_step_rows;  // e_step's non-zeros (linear models' step)
  SparseRows dhat_rows;    // dhat's non-zeros
};

// How a follower predicts one neighbour's estimate x̂_j between j's messages (closed-loop
// prediction, trains::Agent): G_j = [[A − BK − l̄_jj LC, L], [0, 0]] on [x̂_j; q_j] and e^{G_j h}.
// It depends only on K, L, C, l̄_jj and h, so a chain's followers share a handful: shared, the
// matrices stay in cache at 10^4 trains instead of being 144 B per neighbour per train.
struct NeighbourPredictor {
  Eigen::Matrix3d generator;
  Eigen::Matrix3d step;  // e^{generator h}
  static NeighbourPredictor of(const ControlGains& gains, double source_degree, double h);
};

// Shares linear parts between followers, keyed by the bit patterns of their inputs (so a shared
// part is exactly the one a follower would have computed alone): the followers of one fleet, or
// of all the platoons of one simulation (trains::Fleet's model_cache). Not thread-safe: one cache
// per simulation, used only while its fleets are built (a part, once built, is immutable).
class FollowerModelCache {
 public:
  std::shared_ptr<const FollowerLinearPart> find(const std::vector<std::uint64_t>& key) const;
  void insert(std::vector<std::uint64_t> key, std::shared_ptr<const FollowerLinearPart> part);
  std::size_t size() const { return parts_.size(); }
  // NeighbourPredictor::of(gains, source_degree, h), built once per distinct input.
  std::shared_ptr<const NeighbourPredictor> predictor(const ControlGains& gains, double source_degree, double h);

 private:
  std::map<std::vector<std::uint64_t>, std::shared_ptr<const FollowerLinearPart>> parts_;
  std::map<std::vector<std::uint64_t>, std::shared_ptr<const NeighbourPredictor>> predictors_;
};

class FollowerModel {
 public:
  // With a cache, the linear part is taken from it when an equal one was built before.
  FollowerModel(FollowerModelSpec spec, double step, double max_substep,
                FollowerModelCache* cache = nullptr);
  // The same, reading `spec` where its owner keeps it instead of holding a copy (296 B per
  // follower at 10^4 trains: trains::Agent keeps it in its AgentParams). The owner must outlive
  // the model and, when it moves the spec, call rebind() with the new place.
  struct Borrowed {};
  FollowerModel(Borrowed, const FollowerModelSpec& spec, double step, double max_substep,
                FollowerModelCache* cache = nullptr);
  FollowerModel(Borrowed, const FollowerModelSpec&& spec, double, double, FollowerModelCache* = nullptr) = delete;
  void rebind(const FollowerModelSpec& spec);
  const FollowerModelSpec& spec() const { return *spec_; }

  const FollowerLayout& layout() const { return layout_; }
  const Eigen::MatrixXd& system_matrix() const { return lin_->m; }
  bool linear() const { return linear_; }
  int substeps() const { return lin_->substeps; }

  // u = -K x̂ - F d̂ (+ â_0): the controller's demand (linear in z); with sampled_control the
  // value held since the last sampling instant.
  double demand(const Eigen::VectorXd& z) const { return lin_->u_row.dot(z); }
  // The control law (19) evaluated on z now, as the scalar expression
  //   -(k0 x̂0 + k1 x̂1) - (f0 d̂0 + f1 d̂1) (+ â_0),
  // in this order of operations, so that another implementation of the law (the external
  // controller of live/, tools/examples/external_controller.py) can reproduce it bit for bit.
  double control_law(const Eigen::VectorXd& z) const;
  Eigen::Vector2d disturbance_estimate(const Eigen::VectorXd& z) const {
    Eigen::Vector2d out;
    lin_->dhat_rows.times(z.data(), out.data());  // = dhat * z, bit for bit (SparseRows)
    return out;
  }
  // The applied acceleration (F - F̂_R)/m after the force limits (= demand in ideal mode) and
  // the force F itself (ideal mode: m u + F̂_R).
  double applied(const Eigen::VectorXd& z, double* force = nullptr) const { return applied(z, demand(z), force); }
  // The same with the demand u = demand(z) already computed (the fleet's per-instant statistics
  // need both).
  double applied(const Eigen::VectorXd& z, double u, double* force = nullptr) const;

  // Advances z from t to t + step (the sampling period given at construction).
  void step(Eigen::VectorXd& z, double t) const;
  // The same with classical RK4 on the full right-hand side with n sub-steps (test reference).
  void step_rk4_reference(Eigen::VectorXd& z, double t, int n) const;
  // ż = M z + g(z, t).
  Eigen::VectorXd derivative(const Eigen::VectorXd& z, double t) const;

 private:
  Eigen::VectorXd residual(const Eigen::VectorXd& z, double t) const;

  void build(double step, double max_substep, FollowerModelCache* cache);

  std::unique_ptr<const FollowerModelSpec> owned_;  // null when borrowed
  const FollowerModelSpec* spec_ = nullptr;          // owned_ or the owner's
  FollowerLayout layout_;
  bool linear_ = true;
  double step_ = 0.0;
  std::shared_ptr<const FollowerLinearPart> lin_;
};

// e^{M} by Eigen's scaling-and-squaring Padé approximant (unsupported/MatrixFunctions).
Eigen::MatrixXd matrix_exponential(const Eigen::MatrixXd& m);

}  // namespace railcosim::trains
