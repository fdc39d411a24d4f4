#include "synthesis/sdp_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace railcosim::synthesis {

namespace {

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

// Relative symmetry test: CSDP itself compares C(i,j) == C(j,i) exactly and exit()s otherwise;
// we accept rounding-level asymmetry here and symmetrise when the data is handed to CSDP.
bool is_symmetric(const Eigen::MatrixXd& m) {
  if (m.rows() != m.cols()) return false;
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * scale;
}

bool has_offdiagonal(const Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (i != j && m(i, j) != 0.0) return true;
  return false;
}

}  // namespace

int SdpProblem::dimension() const {
  int n = 0;
  for (const auto& b : blocks) n += b.size;
  return n;
}

std::optional<std::string> SdpProblem::validate() const {
  std::ostringstream why;
  if (blocks.empty()) return "SDP has no blocks";
  if (c.size() != blocks.size()) {
    why << "C has " << c.size() << " blocks but the structure has " << blocks.size();
    return why.str();
  }
  for (size_t b = 0; b < blocks.size(); ++b) {
    const auto& blk = blocks[b];
    if (blk.size <= 0) {
      why << "block " << b << " has non-positive size " << blk.size;
      return why.str();
    }
    if (c[b].rows() != blk.size || c[b].cols() != blk.size) {
      why << "C block " << b << " is " << c[b].rows() << "x" << c[b].cols() << ", expected " << blk.size;
      return why.str();
    }
    if (!all_finite(c[b])) {
      why << "C block " << b << " has a non-finite entry";
      return why.str();
    }
    if (!is_symmetric(c[b])) {
      why << "C block " << b << " is not symmetric";
      return why.str();
    }
    if (blk.kind == SdpBlockKind::Diagonal && has_offdiagonal(c[b])) {
      why << "C block " << b << " is declared diagonal but has off-diagonal entries";
      return why.str();
    }
  }
  if (constraints.empty()) return "SDP has no constraints (CSDP needs at least one)";
  for (size_t i = 0; i < constraints.size(); ++i) {
    const auto& con = constraints[i];
    if (!std::isfinite(con.rhs)) {
      why << "constraint " << i << " has a non-finite right-hand side";
      return why.str();
    }
    std::set<int> seen;
    bool any_nonzero = false;
    for (const auto& [b, m] : con.blocks) {
      if (b < 0 || b >= static_cast<int>(blocks.size())) {
        why << "constraint " << i << " refers to block " << b << " out of range";
        return why.str();
      }
      if (!seen.insert(b).second) {
        why << "constraint " << i << " lists block " << b << " twice";
        return why.str();
      }
      const auto& blk = blocks[static_cast<size_t>(b)];
      if (m.rows() != blk.size || m.cols() != blk.size) {
        why << "constraint " << i << " block " << b << " is " << m.rows() << "x" << m.cols()
            << ", expected " << blk.size;
        return why.str();
      }
      if (!all_finite(m)) {
        why << "constraint " << i << " block " << b << " has a non-finite entry";
        return why.str();
      }
      if (!is_symmetric(m)) {
        why << "constraint " << i << " block " << b << " is not symmetric";
        return why.str();
      }
      if (blk.kind == SdpBlockKind::Diagonal && has_offdiagonal(m)) {
        why << "constraint " << i << " block " << b << " has off-diagonal entries in a diagonal block";
        return why.str();
      }
      if ((m.array() != 0.0).any()) any_nonzero = true;
    }
    if (!any_nonzero) {
      why << "constraint " << i << " has no nonzero entry (CSDP exit()s on empty constraints)";
      return why.str();
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------

AffineMatrix::AffineMatrix(int rows, int cols) : constant_(Eigen::MatrixXd::Zero(rows, cols)) {}

AffineMatrix::AffineMatrix(Eigen::MatrixXd constant) : constant_(std::move(constant)) {}

void AffineMatrix::add_term(int variable, const Eigen::MatrixXd& coefficient) {
  if (coefficient.rows() != constant_.rows() || coefficient.cols() != constant_.cols())
    throw std::invalid_argument("AffineMatrix::add_term: coefficient has the wrong shape");
  auto it = std::lower_bound(terms_.begin(), terms_.end(), variable,
                             [](const auto& t, int v) { return t.first < v; });
  if (it != terms_.end() && it->first == variable)
    it->second += coefficient;
  else
    terms_.insert(it, {variable, coefficient});
}

Eigen::MatrixXd AffineMatrix::evaluate(const Eigen::VectorXd& y) const {
  Eigen::MatrixXd m = constant_;
  for (const auto& [k, coef] : terms_) m += y(k) * coef;
  return m;
}

AffineMatrix AffineMatrix::transpose() const {
  AffineMatrix t(Eigen::MatrixXd(constant_.transpose()));
  for (const auto& [k, coef] : terms_) t.terms_.emplace_back(k, coef.transpose());
  return t;
}

AffineMatrix& AffineMatrix::operator+=(const AffineMatrix& other) {
  if (other.rows() != rows() || other.cols() != cols())
    throw std::invalid_argument("AffineMatrix: adding expressions of different shapes");
  constant_ += other.constant_;
  for (const auto& [k, coef] : other.terms_) add_term(k, coef);
  return *this;
}

AffineMatrix& AffineMatrix::operator-=(const AffineMatrix& other) {
  if (other.rows() != rows() || other.cols() != cols())
    throw std::invalid_argument("AffineMatrix: subtracting expressions of different shapes");
  constant_ -= other.constant_;
  for (const auto& [k, coef] : other.terms_) add_term(k, -coef);
  return *this;
}

AffineMatrix& AffineMatrix::operator*=(double s) {
  constant_ *= s;
  for (auto& t : terms_) t.second *= s;
  return *this;
}

AffineMatrix operator*(const Eigen::MatrixXd& left, const AffineMatrix& a) {
  if (left.cols() != a.rows()) throw std::invalid_argument("AffineMatrix: left product shape mismatch");
  AffineMatrix r(Eigen::MatrixXd(left * a.constant_));
  for (const auto& [k, coef] : a.terms_) r.terms_.emplace_back(k, left * coef);
  return r;
}

AffineMatrix operator*(const AffineMatrix& a, const Eigen::MatrixXd& right) {
  if (a.cols() != right.rows()) throw std::invalid_argument("AffineMatrix: right product shape mismatch");
  AffineMatrix r(Eigen::MatrixXd(a.constant_ * right));
  for (const auto& [k, coef] : a.terms_) r.terms_.emplace_back(k, coef * right);
  return r;
}

AffineMatrix block_matrix(const std::vector<std::vector<AffineMatrix>>& grid) {
  const size_t nr = grid.size();
  if (nr == 0) return {};
  const size_t nc = grid.front().size();
  std::vector<int> rh(nr, -1), cw(nc, -1);
  for (size_t i = 0; i < nr; ++i) {
    if (grid[i].size() != nc) throw std::invalid_argument("block_matrix: ragged grid");
    for (size_t j = 0; j < nc; ++j) {
      const auto& e = grid[i][j];
      if (e.rows() == 0 && e.cols() == 0) continue;
      if ((rh[i] >= 0 && rh[i] != e.rows()) || (cw[j] >= 0 && cw[j] != e.cols()))
        throw std::invalid_argument("block_matrix: inconsistent block sizes");
      rh[i] = e.rows();
      cw[j] = e.cols();
    }
  }
  int rows = 0, cols = 0;
  for (int h : rh) {
    if (h < 0) throw std::invalid_argument("block_matrix: a block row has no sized entry");
    rows += h;
  }
  for (int w : cw) {
    if (w < 0) throw std::invalid_argument("block_matrix: a block column has no sized entry");
    cols += w;
  }
  AffineMatrix out(rows, cols);
  int r0 = 0;
  for (size_t i = 0; i < nr; ++i) {
    int c0 = 0;
    for (size_t j = 0; j < nc; ++j) {
      const auto& e = grid[i][j];
      if (e.rows() > 0 || e.cols() > 0) {
        AffineMatrix placed(rows, cols);
        Eigen::MatrixXd c = Eigen::MatrixXd::Zero(rows, cols);
        c.block(r0, c0, e.rows(), e.cols()) = e.constant();
        placed += AffineMatrix(c);
        for (const auto& [k, coef] : e.terms()) {
          Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
          m.block(r0, c0, e.rows(), e.cols()) = coef;
          placed.add_term(k, m);
        }
        out += placed;
      }
      c0 += cw[j];
    }
    r0 += rh[i];
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

int LmiProblem::add_scalar(std::string name) {
  names_.push_back(std::move(name));
  cost_.push_back(0.0);
  return static_cast<int>(names_.size()) - 1;
}

AffineMatrix LmiProblem::scalar(int variable) const {
  AffineMatrix s(1, 1);
  s.add_term(variable, Eigen::MatrixXd::Ones(1, 1));
  return s;
}

AffineMatrix LmiProblem::add_symmetric(const std::string& name, int n) {
  AffineMatrix m(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) {
      const int k = add_scalar(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")");
      Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, n);
      e(i, j) = 1.0;
      e(j, i) = 1.0;
      m.add_term(k, e);
    }
  return m;
}

AffineMatrix LmiProblem::add_matrix(const std::string& name, int rows, int cols) {
  AffineMatrix m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) {
      const int k = add_scalar(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")");
      Eigen::MatrixXd e = Eigen::MatrixXd::Zero(rows, cols);
      e(i, j) = 1.0;
      m.add_term(k, e);
    }
  return m;
}

int LmiProblem::add_lmi_nsd(const AffineMatrix& m, std::string label) {
  if (m.rows() != m.cols() || m.rows() == 0)
    throw std::invalid_argument("LmiProblem::add_lmi_nsd: '" + label + "' is not a non-empty square matrix");
  lmis_.emplace_back(m, std::move(label));
  return static_cast<int>(lmis_.size()) - 1;
}

void LmiProblem::add_bounds(int variable, double lower, double upper) {
  if (variable < 0 || variable >= variable_count())
    throw std::invalid_argument("LmiProblem::add_bounds: unknown variable");
  bounds_.push_back({variable, lower, upper});
}

void LmiProblem::set_cost(int variable, double cost) {
  if (variable < 0 || variable >= variable_count())
    throw std::invalid_argument("LmiProblem::set_cost: unknown variable");
  cost_[static_cast<size_t>(variable)] = cost;
}

std::optional<std::string> LmiProblem::to_sdp(SdpProblem& out) const {
  out = SdpProblem{};
  const int nv = variable_count();
  if (nv == 0) return "LMI problem has no variables";
  out.constraints.assign(static_cast<size_t>(nv), SdpConstraint{});
  for (int k = 0; k < nv; ++k) out.constraints[static_cast<size_t>(k)].rhs = cost_[static_cast<size_t>(k)];

  // Dual form: Z = Σ y_k A_k − C ⪰ 0. For  M0 + Σ y_k M_k ⪯ 0:  A_k = −M_k, C = M0.
  for (const auto& [m, label] : lmis_) {
    if (!is_symmetric(m.constant())) return "LMI '" + label + "' has a non-symmetric constant part";
    const int b = static_cast<int>(out.blocks.size());
    out.blocks.push_back({SdpBlockKind::Dense, m.rows()});
    out.c.push_back(0.5 * (m.constant() + m.constant().transpose()));
    for (const auto& [k, coef] : m.terms()) {
      if (!is_symmetric(coef))
        return "LMI '" + label + "' is not symmetric in variable " + names_[static_cast<size_t>(k)];
      if ((coef.array() != 0.0).any())
        out.constraints[static_cast<size_t>(k)].blocks.emplace_back(b, -0.5 * (coef + coef.transpose()));
    }
  }
  // Bounds: one diagonal block, entries y − lower ≥ 0 and upper − y ≥ 0.
  std::vector<std::pair<int, double>> rows;  // (variable, sign) ; C entry = sign*bound
  std::vector<double> cvals;
  for (const auto& bd : bounds_) {
    if (std::isfinite(bd.lower)) {
      rows.emplace_back(bd.variable, 1.0);
      cvals.push_back(bd.lower);
    }
    if (std::isfinite(bd.upper)) {
      rows.emplace_back(bd.variable, -1.0);
      cvals.push_back(-bd.upper);
    }
  }
  if (!rows.empty()) {
    const int b = static_cast<int>(out.blocks.size());
    const int n = static_cast<int>(rows.size());
    out.blocks.push_back({SdpBlockKind::Diagonal, n});
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
    for (int r = 0; r < n; ++r) c(r, r) = cvals[static_cast<size_t>(r)];
    out.c.push_back(c);
    std::vector<Eigen::MatrixXd> per_var(static_cast<size_t>(nv));
    for (int r = 0; r < n; ++r) {
      auto& m = per_var[static_cast<size_t>(rows[static_cast<size_t>(r)].first)];
      if (m.size() == 0) m = Eigen::MatrixXd::Zero(n, n);
      m(r, r) += rows[static_cast<size_t>(r)].second;
    }
    for (int k = 0; k < nv; ++k)
      if (per_var[static_cast<size_t>(k)].size() != 0)
        out.constraints[static_cast<size_t>(k)].blocks.emplace_back(b, per_var[static_cast<size_t>(k)]);
  }
  for (int k = 0; k < nv; ++k)
    if (out.constraints[static_cast<size_t>(k)].blocks.empty())
      return "variable '" + names_[static_cast<size_t>(k)] + "' appears in no constraint";
  return out.validate();
}

double max_eigenvalue_sym(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return -std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd s = 0.5 * (m + m.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(s, Eigen::EigenvaluesOnly);
  return es.eigenvalues().maxCoeff();
}

}  // namespace railcosim::synthesis
