#include "trains/follower_dynamics.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <unsupported/Eigen/MatrixFunctions>

namespace railcosim::trains {

const char* to_string(DobMode mode) {
  switch (mode) {
    case DobMode::none: return "none";
    case DobMode::local: return "local";
    case DobMode::literal: return "literal";
  }
  return "unknown";
}

Eigen::MatrixXd matrix_exponential(const Eigen::MatrixXd& m) { return m.exp(); }

namespace {

Eigen::Matrix2d to_eigen(const Mat2& a) {
  Eigen::Matrix2d out;
  out << a[0][0], a[0][1], a[1][0], a[1][1];
  return out;
}

}  // namespace

namespace {

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Every input of the linear part, as bit patterns (equal keys give identical parts).
std::vector<std::uint64_t> linear_key(const FollowerModelSpec& spec, bool linear, double step,
                                      double max_substep) {
  const ControlGains& g = spec.gains;
  std::vector<std::uint64_t> key = {
      bits(g.k[0]), bits(g.k[1]), bits(g.l[0]), bits(g.l[1]), bits(g.f[0]), bits(g.f[1]),
      bits(g.c[0]), bits(g.c[1]), bits(spec.chi), bits(spec.degree), bits(step),
      static_cast<std::uint64_t>(spec.dob), static_cast<std::uint64_t>(spec.n_neighbours),
      spec.feedforward ? 1u : 0u, linear ? 1u : 0u, linear ? 0u : bits(max_substep),
      spec.sampled_control ? 1u : 0u};
  for (const Mat2* m : {&g.d, &g.e}) {
    for (const auto& row : *m) {
      for (double v : row) key.push_back(bits(v));
    }
  }
  return key;
}

FollowerLinearPart build_linear_part(const FollowerModelSpec& spec, const FollowerLayout& ly,
                                     bool linear, double step, double max_substep) {
  FollowerLinearPart p;
  const int n = ly.size();
  Eigen::Matrix2d a;
  a << 0.0, 1.0, 0.0, 0.0;
  const Eigen::Vector2d b(0.0, 1.0);
  const Eigen::RowVector2d k(spec.gains.k[0], spec.gains.k[1]);
  const Eigen::RowVector2d f(spec.gains.f[0], spec.gains.f[1]);
  const Eigen::Vector2d l(spec.gains.l[0], spec.gains.l[1]);
  const Eigen::RowVector2d c(spec.gains.c[0], spec.gains.c[1]);
  const Eigen::Matrix2d d = to_eigen(spec.gains.d);
  const Eigen::Matrix2d e = to_eigen(spec.gains.e);
  Eigen::Matrix2d chi;
  chi << 0.0, spec.chi, -spec.chi, 0.0;

  // d̂ = dhat z.
  p.dhat = Eigen::MatrixXd::Zero(2, n);
  if (spec.dob == DobMode::local) {
    p.dhat.block(0, ly.eta, 2, 2) = Eigen::Matrix2d::Identity();
    p.dhat.block(0, ly.x, 2, 2) = e;
  } else if (spec.dob == DobMode::literal) {
    p.dhat.block(0, ly.eta, 2, 2) = Eigen::Matrix2d::Identity();
    p.dhat.block(0, ly.psi(), 2, 2) = e;
  }
  // u = -K x̂ - F d̂ + â_0.
  p.u_row = Eigen::RowVectorXd::Zero(n);
  p.u_row.segment(ly.xhat, 2) = -k;
  p.u_row -= f * p.dhat;
  Eigen::RowVectorXd ufb = p.u_row;
  if (spec.feedforward) p.u_row(ly.a0()) += 1.0;
  if (spec.sampled_control) {
    // The held value acts instead of the law; the observer still takes out the feed-forward.
    p.u_row = Eigen::RowVectorXd::Zero(n);
    p.u_row(ly.u_hold()) = 1.0;
    ufb = p.u_row;
    if (spec.feedforward) ufb(ly.a0()) -= 1.0;
  }
  // θ̂ = deg x̂ - Σ_j x̂_j.
  Eigen::MatrixXd theta_hat = Eigen::MatrixXd::Zero(2, n);
  theta_hat.block(0, ly.xhat, 2, 2) = spec.degree * Eigen::Matrix2d::Identity();
  for (int j = 0; j < ly.n_neighbours; ++j) {
    theta_hat.block(0, ly.neighbour(j), 2, 2) = -Eigen::Matrix2d::Identity();
  }
  Eigen::MatrixXd theta_mem = Eigen::MatrixXd::Zero(2, n);
  theta_mem.block(0, ly.theta_mem(), 2, 2) = Eigen::Matrix2d::Identity();

  Eigen::MatrixXd& m = p.m;
  m = Eigen::MatrixXd::Zero(n, n);
  // Plant (7).
  m.block(ly.x, ly.x, 2, 2) += a;
  m.block(ly.x, 0, 2, n) += b * p.u_row;
  m.block(ly.x, ly.d, 2, 2) += d;
  // Gust (6).
  m.block(ly.d, ly.d, 2, 2) = chi;
  // Observer (15), corrected.
  m.block(ly.xhat, ly.xhat, 2, 2) += a;
  m.block(ly.xhat, 0, 2, n) += b * ufb + d * p.dhat + l * c * (theta_mem - theta_hat);
  // Disturbance observer.
  if (spec.dob == DobMode::local) {
    m.block(ly.eta, ly.eta, 2, 2) += chi;
    m.block(ly.eta, ly.x, 2, 2) += chi * e - e * a;
    m.block(ly.eta, 0, 2, n) += -(e * b) * p.u_row - e * d * p.dhat;
  } else if (spec.dob == DobMode::literal) {
    m.block(ly.eta, ly.eta, 2, 2) += chi;
    m.block(ly.eta, ly.psi(), 2, 2) += chi * e - e * a;
    m.block(ly.eta, 0, 2, n) += (e * b * k) * theta_hat;
  }
  // Neighbours' estimates, predicted with their nominal closed loop.
  for (int j = 0; j < ly.n_neighbours; ++j) {
    m.block(ly.neighbour(j), ly.neighbour(j), 2, 2) = a - b * k;
  }

  p.b_r = Eigen::VectorXd::Zero(n);
  p.b_r.segment(ly.x, 2) = b;
  p.b_r.segment(ly.xhat, 2) = b;
  if (spec.dob == DobMode::local) p.b_r.segment(ly.eta, 2) = -(e * b);
  p.b_p = Eigen::VectorXd::Zero(n);
  p.b_p.segment(ly.x, 2) = b;

  p.e_step = matrix_exponential(m * step);
  p.e_step_rows = SparseRows::of(p.e_step);
  p.dhat_rows = SparseRows::of(p.dhat);
  if (!linear) {
    p.substeps = std::max(1, static_cast<int>(std::ceil(step / max_substep - 1e-9)));
    const double dt = step / p.substeps;
    p.e_sub = matrix_exponential(m * dt);
    p.e_half = matrix_exponential(m * (0.5 * dt));
  }
  return p;
}

}  // namespace

namespace {
// Two doubles in one SSE2 register (GCC/Clang vector extension): lane-wise IEEE products and
// sums, the very operations of the scalar code.
typedef double Packet2 __attribute__((vector_size(16)));

// Two rows over one set of columns, two at a time. N > 0: exactly N columns, the loop unrolled away (the sums
// stay in column order: without -ffast-math the compiler cannot reassociate them); N = 0: any.
template <int N>
void pair_kernel(const int* c, const double* v, int count, const double* x, double* y) {
  const int n = N > 0 ? N : count;
  Packet2 acc = {0.0, 0.0};
#pragma GCC unroll 32
  for (int k = 0; k < n; ++k) {
    Packet2 vk;
    std::memcpy(&vk, v + 2 * k, sizeof vk);
    const double xk = x[c[k]];
    const Packet2 xx = {xk, xk};
    acc += vk * xx;
  }
  y[0] = acc[0] + 0.0;
  y[1] = acc[1] + 0.0;
}

template <int N>
void row_kernel(const int* c, const double* v, int count, const double* x, double* y) {
  const int n = N > 0 ? N : count;
  double acc = 0.0;
#pragma GCC unroll 32
  for (int k = 0; k < n; ++k) acc += v[k] * x[c[k]];
  y[0] = acc + 0.0;
}

template <int... N>
constexpr std::array<SparseRows::Kernel, sizeof...(N)> pair_kernels(std::integer_sequence<int, N...>) {
  return {&pair_kernel<N>...};
}
template <int... N>
constexpr std::array<SparseRows::Kernel, sizeof...(N)> row_kernels(std::integer_sequence<int, N...>) {
  return {&row_kernel<N>...};
}
// Index = the column count; entry 0 is the loop for any count.
constexpr auto kPairKernels = pair_kernels(std::make_integer_sequence<int, SparseRows::kUnrolledColumns + 1>{});
constexpr auto kRowKernels = row_kernels(std::make_integer_sequence<int, SparseRows::kUnrolledColumns + 1>{});

}  // namespace

SparseRows SparseRows::of(const Eigen::MatrixXd& a) {
  SparseRows s;
  s.n_rows = static_cast<int>(a.rows());
  // +0 and -0 are skipped (but in a pair, the other row's): their products are ±0 (see the header).
  const auto nonzeros = [&a](Eigen::Index i) {
    Eigen::Index n = 0;
    for (Eigen::Index j = 0; j < a.cols(); ++j) n += a(i, j) != 0.0;
    return n;
  };
  const auto in_either = [&a](Eigen::Index i) {
    Eigen::Index n = 0;
    for (Eigen::Index j = 0; j < a.cols(); ++j) n += a(i, j) != 0.0 || a(i + 1, j) != 0.0;
    return n;
  };
  // Two adjacent rows go in one block over the columns where either has a non-zero (the other's
  // zeros are multiplied too: ±0 products, see the header) where that is cheaper, by the
  // instructions counted (callgrind, x86-64, doubled): a block's call 28, a single row's column
  // 7, a pair's column 10. The cheapest choice of pairs, by dynamic programming from the last
  // row: rows of one pattern pair, and so do the paper follower's single-entry rows (its held
  // states, 5 of its 15 rows: 527 -> 516 M instructions in the paper case's event loop).
  const Eigen::Index n = a.rows();
  std::vector<Eigen::Index> cost(static_cast<std::size_t>(n) + 2, 0);
  std::vector<bool> paired(static_cast<std::size_t>(n) + 1, false);
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    cost[k] = 28 + 7 * nonzeros(i) + cost[k + 1];
    if (i + 1 < n && 28 + 10 * in_either(i) + cost[k + 2] < cost[k]) {
      cost[k] = 28 + 10 * in_either(i) + cost[k + 2];
      paired[k] = true;
    }
  }
  for (Eigen::Index i = 0; i < n;) {
    Block b;
    b.row = static_cast<int>(i);
    b.rows = paired[static_cast<std::size_t>(i)] ? 2 : 1;
    b.first = static_cast<int>(s.col.size());
    b.value = static_cast<int>(s.val.size());
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      bool used = false;
      for (int r = 0; r < b.rows; ++r) used = used || a(i + r, j) != 0.0;
      if (!used) continue;
      s.col.push_back(static_cast<int>(j));
      for (int r = 0; r < b.rows; ++r) s.val.push_back(a(i + r, j));
    }
    b.count = static_cast<int>(s.col.size()) - b.first;
    const auto& kernels = b.rows == 2 ? kPairKernels : kRowKernels;
    b.kernel = kernels[b.count <= kUnrolledColumns ? static_cast<std::size_t>(b.count) : 0];
    s.blocks.push_back(b);
    i += b.rows;
  }
  return s;
}

void SparseRows::times(const double* x, double* y) const {
  const int* c = col.data();
  const double* v = val.data();
  for (const Block& b : blocks) b.kernel(c + b.first, v + b.value, b.count, x, y + b.row);
}

std::shared_ptr<const FollowerLinearPart> FollowerModelCache::find(
    const std::vector<std::uint64_t>& key) const {
  const auto it = parts_.find(key);
  return it == parts_.end() ? nullptr : it->second;
}

void FollowerModelCache::insert(std::vector<std::uint64_t> key,
                                std::shared_ptr<const FollowerLinearPart> part) {
  parts_.emplace(std::move(key), std::move(part));
}

NeighbourPredictor NeighbourPredictor::of(const ControlGains& g, double source_degree, double h) {
  NeighbourPredictor p;
  p.generator = Eigen::Matrix3d::Zero();
  p.generator(0, 1) = 1.0;  // A − BK: A = [[0, 1], [0, 0]], B = [0; 1]
  p.generator(1, 0) -= g.k[0];
  p.generator(1, 1) -= g.k[1];
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 2; ++c) p.generator(r, c) -= source_degree * g.l[r] * g.c[c];
    p.generator(r, 2) = g.l[r];
  }
  p.step = matrix_exponential(Eigen::MatrixXd(p.generator * h));
  return p;
}

std::shared_ptr<const NeighbourPredictor> FollowerModelCache::predictor(const ControlGains& g, double source_degree,
                                                                        double h) {
  std::vector<std::uint64_t> key = {bits(g.k[0]), bits(g.k[1]), bits(g.l[0]), bits(g.l[1]),
                                    bits(g.c[0]), bits(g.c[1]), bits(source_degree), bits(h)};
  auto it = predictors_.find(key);
  if (it == predictors_.end()) {
    it = predictors_.emplace(std::move(key), std::make_shared<const NeighbourPredictor>(
                                                 NeighbourPredictor::of(g, source_degree, h))).first;
  }
  return it->second;
}

FollowerModel::FollowerModel(FollowerModelSpec spec, double step, double max_substep,
                             FollowerModelCache* cache)
    : owned_(std::make_unique<const FollowerModelSpec>(std::move(spec))), spec_(owned_.get()) {
  build(step, max_substep, cache);
}

FollowerModel::FollowerModel(Borrowed, const FollowerModelSpec& spec, double step, double max_substep,
                             FollowerModelCache* cache)
    : spec_(&spec) {
  build(step, max_substep, cache);
}

void FollowerModel::rebind(const FollowerModelSpec& spec) {
  if (owned_ == nullptr) spec_ = &spec;
}

void FollowerModel::build(double step, double max_substep, FollowerModelCache* cache) {
  const FollowerModelSpec& spec = *spec_;
  if (!(step > 0.0)) throw std::invalid_argument("FollowerModel: the step must be > 0 s");
  if (spec.mode == TrainMode::realistic && spec.line == nullptr) {
    throw std::invalid_argument("FollowerModel: the realistic mode needs a line profile");
  }
  layout_.n_neighbours = spec.n_neighbours;
  layout_.held_control = spec.sampled_control;
  linear_ = spec.mode == TrainMode::ideal && spec.cosine_gusts.empty();
  step_ = step;
  if (cache == nullptr) {
    lin_ = std::make_shared<const FollowerLinearPart>(
        build_linear_part(spec, layout_, linear_, step, max_substep));
    return;
  }
  std::vector<std::uint64_t> key = linear_key(spec, linear_, step, max_substep);
  lin_ = cache->find(key);
  if (lin_ == nullptr) {
    lin_ = std::make_shared<const FollowerLinearPart>(
        build_linear_part(spec, layout_, linear_, step, max_substep));
    cache->insert(std::move(key), lin_);
  }
}

double FollowerModel::control_law(const Eigen::VectorXd& z) const {
  const Vec2& k = spec_->gains.k;
  const Vec2& f = spec_->gains.f;
  const Eigen::Vector2d dhat = disturbance_estimate(z);
  double u = -(k[0] * z(FollowerLayout::xhat) + k[1] * z(FollowerLayout::xhat + 1)) - (f[0] * dhat(0) + f[1] * dhat(1));
  if (spec_->feedforward) u += z(layout_.a0());
  return u;
}

double FollowerModel::applied(const Eigen::VectorXd& z, double u, double* force) const {
  if (spec_->mode == TrainMode::ideal) {
    if (force != nullptr) {
      *force = spec_->line == nullptr
                   ? spec_->train.mass * u
                   : spec_->train.mass * u +
                         spec_->train.modelled_resistance(*spec_->line, z(0) - spec_->offset, z(1));
    }
    return u;
  }
  const double s = z(0) - spec_->offset;
  const double v = z(1);
  const double m = spec_->train.mass;
  const double fr_hat = spec_->train.modelled_resistance(*spec_->line, s, v);
  const double f = std::clamp(m * u + fr_hat, -spec_->train.limits.braking_limit(v, m),
                              spec_->train.limits.traction_limit(v));
  if (force != nullptr) *force = f;
  return (f - fr_hat) / m;
}

Eigen::VectorXd FollowerModel::residual(const Eigen::VectorXd& z, double t) const {
  double extra = 0.0;
  for (const CosineGust& g : spec_->cosine_gusts) extra -= g.force(t) / spec_->train.mass;
  double r = 0.0;
  if (spec_->mode == TrainMode::realistic) {
    const double s = z(0) - spec_->offset;
    const double v = z(1);
    r = applied(z) - demand(z);
    extra += (spec_->train.modelled_resistance(*spec_->line, s, v) -
              spec_->train.resistance(*spec_->line, s, v)) /
             spec_->train.mass;
  }
  return lin_->b_r * r + lin_->b_p * extra;
}

Eigen::VectorXd FollowerModel::derivative(const Eigen::VectorXd& z, double t) const {
  Eigen::VectorXd dz = lin_->m * z;
  if (!linear_) dz += residual(z, t);
  return dz;
}

void FollowerModel::step(Eigen::VectorXd& z, double t) const {
  if (linear_) {
    // z = e_step z without a temporary on the heap (the paper's follower has 15 states).
    constexpr int kOnStack = 64;
    const int n = static_cast<int>(z.size());
    double on_stack[kOnStack];
    std::vector<double> on_heap(n > kOnStack ? static_cast<std::size_t>(n) : 0);
    double* y = n > kOnStack ? on_heap.data() : on_stack;
    lin_->e_step_rows.times(z.data(), y);
    std::copy(y, y + n, z.data());
    return;
  }
  const FollowerLinearPart& p = *lin_;
  const double dt = step_ / p.substeps;
  for (int s = 0; s < p.substeps; ++s) {
    const double t0 = t + dt * s;
    const Eigen::VectorXd g1 = residual(z, t0);
    const Eigen::VectorXd ez_half = p.e_half * z;
    const Eigen::VectorXd g2 = residual(ez_half + (0.5 * dt) * (p.e_half * g1), t0 + 0.5 * dt);
    const Eigen::VectorXd g3 = residual(ez_half + (0.5 * dt) * g2, t0 + 0.5 * dt);
    const Eigen::VectorXd g4 = residual(p.e_sub * z + dt * (p.e_half * g3), t0 + dt);
    z = p.e_sub * z + (dt / 6.0) * (p.e_sub * g1 + 2.0 * (p.e_half * (g2 + g3)) + g4);
  }
}

void FollowerModel::step_rk4_reference(Eigen::VectorXd& z, double t, int n) const {
  const double dt = step_ / n;
  for (int s = 0; s < n; ++s) {
    const double t0 = t + dt * s;
    const Eigen::VectorXd k1 = derivative(z, t0);
    const Eigen::VectorXd k2 = derivative(z + 0.5 * dt * k1, t0 + 0.5 * dt);
    const Eigen::VectorXd k3 = derivative(z + 0.5 * dt * k2, t0 + 0.5 * dt);
    const Eigen::VectorXd k4 = derivative(z + dt * k3, t0 + dt);
    z += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

}  // namespace railcosim::trains
