// SDP / LMI problem description (value types, no solver, no global state).
//
// Two layers:
//  * SdpProblem — the standard block-diagonal form that CSDP solves:
//        primal:  maximise tr(C X)   s.t.  tr(A_i X) = a_i (i = 1..m),  X ⪰ 0
//        dual:    minimise aᵀ y      s.t.  Z = Σ_i y_i A_i − C ⪰ 0
//    X, Z, C and every A_i share one block-diagonal structure (dense or diagonal blocks).
//  * LmiProblem — a builder for control-style problems: scalar decision variables, affine
//    matrix expressions in them, constraints "expression ⪯ 0" and a linear cost to minimise.
//    It maps onto the *dual* form above (y = decision variables, one block per LMI), which
//    is why no auxiliary variables are needed.
#pragma once

#include <Eigen/Dense>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace railcosim::synthesis {

enum class SdpBlockKind { Dense, Diagonal };

struct SdpBlock {
  SdpBlockKind kind = SdpBlockKind::Dense;
  int size = 0;
};

// One A_i: the nonzero blocks only (block index into SdpProblem::blocks, full symmetric matrix).
struct SdpConstraint {
  std::vector<std::pair<int, Eigen::MatrixXd>> blocks;
  double rhs = 0.0;  // a_i
};

struct SdpProblem {
  std::vector<SdpBlock> blocks;
  std::vector<Eigen::MatrixXd> c;  // C, one full symmetric matrix per block
  std::vector<SdpConstraint> constraints;

  // Total dimension n = Σ block sizes.
  [[nodiscard]] int dimension() const;
  // Every structural problem that would make CSDP misbehave (exit(), crash, garbage):
  // no blocks, empty or mis-sized blocks, non-symmetric or non-finite data, off-diagonal data
  // in a diagonal block, constraint without a nonzero entry, bad or duplicate block indices.
  // Returns std::nullopt when the problem is well formed, otherwise a human-readable reason.
  [[nodiscard]] std::optional<std::string> validate() const;
};

// ---------------------------------------------------------------------------------------------
// LMI layer.

// An affine matrix expression  M(y) = M0 + Σ_k y_k M_k  in the scalar decision variables y.
class AffineMatrix {
 public:
  AffineMatrix() = default;
  AffineMatrix(int rows, int cols);
  explicit AffineMatrix(Eigen::MatrixXd constant);

  [[nodiscard]] int rows() const { return static_cast<int>(constant_.rows()); }
  [[nodiscard]] int cols() const { return static_cast<int>(constant_.cols()); }
  [[nodiscard]] const Eigen::MatrixXd& constant() const { return constant_; }
  // Coefficient matrices, sorted by variable index, no duplicates.
  [[nodiscard]] const std::vector<std::pair<int, Eigen::MatrixXd>>& terms() const { return terms_; }

  void add_term(int variable, const Eigen::MatrixXd& coefficient);
  [[nodiscard]] Eigen::MatrixXd evaluate(const Eigen::VectorXd& y) const;
  [[nodiscard]] AffineMatrix transpose() const;

  AffineMatrix& operator+=(const AffineMatrix& other);
  AffineMatrix& operator-=(const AffineMatrix& other);
  AffineMatrix& operator*=(double s);

  friend AffineMatrix operator+(AffineMatrix a, const AffineMatrix& b) { return a += b; }
  friend AffineMatrix operator-(AffineMatrix a, const AffineMatrix& b) { return a -= b; }
  friend AffineMatrix operator-(AffineMatrix a) { return a *= -1.0; }
  friend AffineMatrix operator*(double s, AffineMatrix a) { return a *= s; }
  friend AffineMatrix operator*(const Eigen::MatrixXd& left, const AffineMatrix& a);
  friend AffineMatrix operator*(const AffineMatrix& a, const Eigen::MatrixXd& right);

 private:
  Eigen::MatrixXd constant_;
  std::vector<std::pair<int, Eigen::MatrixXd>> terms_;
};

// Block matrix from a grid of expressions; an empty (0x0) entry means a zero block whose size
// is taken from its row and column. Every row and column of the grid needs one sized entry.
AffineMatrix block_matrix(const std::vector<std::vector<AffineMatrix>>& grid);

class LmiProblem {
 public:
  // A new scalar variable; the expression is the 1x1 matrix [y_k].
  int add_scalar(std::string name);
  // A symmetric n×n matrix variable (n(n+1)/2 scalars).
  AffineMatrix add_symmetric(const std::string& name, int n);
  // A full rows×cols matrix variable.
  AffineMatrix add_matrix(const std::string& name, int rows, int cols);
  [[nodiscard]] AffineMatrix scalar(int variable) const;

  // Constraint  M(y) ⪯ 0  (M must be symmetric in every coefficient). `label` names it in
  // reports. Returns the constraint index.
  int add_lmi_nsd(const AffineMatrix& m, std::string label);
  // Constraint  lower ≤ y_k ≤ upper  (kept in one diagonal block).
  void add_bounds(int variable, double lower, double upper);
  // Objective: minimise Σ cost_k y_k (default 0: pure feasibility).
  void set_cost(int variable, double cost);

  [[nodiscard]] int variable_count() const { return static_cast<int>(names_.size()); }
  [[nodiscard]] const std::string& variable_name(int k) const { return names_.at(static_cast<size_t>(k)); }
  [[nodiscard]] int lmi_count() const { return static_cast<int>(lmis_.size()); }
  [[nodiscard]] const AffineMatrix& lmi(int i) const { return lmis_.at(static_cast<size_t>(i)).first; }
  [[nodiscard]] const std::string& lmi_label(int i) const { return lmis_.at(static_cast<size_t>(i)).second; }

  // Standard form (dual of CSDP): blocks = the LMIs (−M ⪰ 0) followed by one diagonal block
  // holding the bounds. Fails (returns a reason) if a variable appears in no constraint, or an
  // LMI is not symmetric.
  [[nodiscard]] std::optional<std::string> to_sdp(SdpProblem& out) const;

 private:
  std::vector<std::string> names_;
  std::vector<double> cost_;
  std::vector<std::pair<AffineMatrix, std::string>> lmis_;
  struct Bound {
    int variable;
    double lower;
    double upper;
  };
  std::vector<Bound> bounds_;
};

// Largest eigenvalue of the symmetric part of m (−inf for an empty matrix).
double max_eigenvalue_sym(const Eigen::MatrixXd& m);

}  // namespace railcosim::synthesis
