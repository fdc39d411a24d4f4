#include "synthesis/gain_synthesis.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace railcosim::synthesis {

namespace {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

Mat eye(Eigen::Index n) { return Mat::Identity(n, n); }

Mat kron(const Mat& a, const Mat& b) {
  Mat r(a.rows() * b.rows(), a.cols() * b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) r.block(i * b.rows(), j * b.cols(), b.rows(), b.cols()) = a(i, j) * b;
  return r;
}

AffineMatrix cst(const Mat& m) { return AffineMatrix(m); }

// s (1x1 affine) times a constant matrix m.
AffineMatrix times(const AffineMatrix& s, const Mat& m) {
  AffineMatrix r(Mat(s.constant()(0, 0) * m));
  for (const auto& [k, c] : s.terms()) r.add_term(k, c(0, 0) * m);
  return r;
}

AffineMatrix sym_part(const AffineMatrix& m) { return 0.5 * (m + m.transpose()); }

std::string fmt(double v, int prec = 6) {
  std::ostringstream o;
  o << std::setprecision(prec) << v;
  return o.str();
}

std::string fmt_mat(const Mat& m, int prec = 6) {
  std::ostringstream o;
  o << "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) o << (j ? " " : "") << std::setprecision(prec) << m(i, j);
    if (i + 1 < m.rows()) o << "; ";
  }
  o << "]";
  return o.str();
}

void check_dimensions(const GainProblem& p) {
  const auto n = p.A.rows();
  auto bad = [](const std::string& what) { throw std::invalid_argument("GainProblem: " + what); };
  if (n == 0 || p.A.cols() != n) bad("A must be square and non-empty");
  if (p.B.rows() != n || p.B.cols() == 0) bad("B must have as many rows as A");
  if (p.C.cols() != n || p.C.rows() == 0) bad("C must have as many columns as A");
  const auto N = p.laplacian.rows();
  if (N == 0 || p.laplacian.cols() != N) bad("the Laplacian must be square and non-empty");
  if ((p.laplacian - p.laplacian.transpose()).cwiseAbs().maxCoeff() > 1e-12)
    bad("the Laplacian must be symmetric (the λmin/λmax analysis of Theorem 1 needs real eigenvalues)");
  if (!p.A.allFinite() || !p.B.allFinite() || !p.C.allFinite() || !p.laplacian.allFinite())
    bad("non-finite entries");
}

// Weights (Young scalars) either fixed or free decision variables, as 1x1 expressions.
struct Weights {
  AffineMatrix x1, x2, h1, h2, r1, r2;
  std::vector<int> vars;  // free variable indices (empty when fixed)
};

Weights fixed_weights(const GainProblem& p) {
  auto s = [](double v) { return cst(Mat::Constant(1, 1, v)); };
  return {s(p.X1), s(p.X2), s(p.H1), s(p.H2), s(p.rho1), s(p.rho2), {}};
}

// A margin problem: maximise t subject to  M_j + tI ⪯ 0  and  lo·I ⪯ P ⪯ hi·I.
struct MarginProblem {
  LmiProblem lmi;
  int t;
  std::vector<std::pair<std::string, AffineMatrix>> conds;
  std::vector<AffineMatrix> posdef;
  MarginProblem() : t(lmi.add_scalar("t")) {}
  void negative(const std::string& name, const AffineMatrix& m) {
    const AffineMatrix s = sym_part(m);
    conds.emplace_back(name, s);
    AffineMatrix tm(s.rows(), s.cols());
    tm.add_term(t, eye(s.rows()));
    lmi.add_lmi_nsd(s + tm, name);
  }
  AffineMatrix symmetric(const std::string& name, int n, double lo, double hi) {
    AffineMatrix p = lmi.add_symmetric(name, n);
    posdef.push_back(p);
    lmi.add_lmi_nsd(cst(lo * eye(n)) - p, name + " >= lo");
    lmi.add_lmi_nsd(p - cst(hi * eye(n)), name + " <= hi");
    return p;
  }
  Weights free_weights(double wmin, double wmax) {
    Weights w;
    AffineMatrix* slots[] = {&w.x1, &w.x2, &w.h1, &w.h2, &w.r1, &w.r2};
    const char* names[] = {"X1", "X2", "H1", "H2", "rho1", "rho2"};
    for (int i = 0; i < 6; ++i) {
      const int v = lmi.add_scalar(names[i]);
      lmi.add_bounds(v, wmin, wmax);
      w.vars.push_back(v);
      *slots[i] = lmi.scalar(v);
    }
    return w;
  }
};

struct MarginSolution {
  bool solved = false;  // CSDP returned a solution
  bool holds = false;   // re-checked: every condition strictly negative, every P positive definite
  double t_solver = 0.0;
  double min_margin = -std::numeric_limits<double>::infinity();
  double min_p_eig = 0.0;
  std::vector<double> margins;
  Vec y;
  SdpStatus status = SdpStatus::InvalidProblem;
  std::string message;
};

MarginSolution solve_margin(MarginProblem& mp, double tmax = 1e6) {
  MarginSolution s;
  mp.lmi.add_bounds(mp.t, -tmax, tmax);
  mp.lmi.set_cost(mp.t, -1.0);
  const SdpSolution sol = solve_lmi(mp.lmi);
  s.status = sol.status;
  s.message = sol.message;
  if (!sol.solved()) return s;
  s.solved = true;
  s.y = sol.y;
  s.t_solver = sol.y(mp.t);
  s.min_margin = std::numeric_limits<double>::infinity();
  for (const auto& [name, m] : mp.conds) {
    const double mg = -max_eigenvalue_sym(m.evaluate(s.y));
    s.margins.push_back(mg);
    s.min_margin = std::min(s.min_margin, mg);
  }
  s.min_p_eig = std::numeric_limits<double>::infinity();
  for (const auto& p : mp.posdef) s.min_p_eig = std::min(s.min_p_eig, -max_eigenvalue_sym(-p.evaluate(s.y)));
  s.holds = s.min_margin > 1e-9 && s.min_p_eig > 0.0;
  return s;
}

// Corrected / printed condition (29) for one mode (λ in the observer block, lam_sq in the
// trigger term). Qt = P1·L (n×q).
AffineMatrix lmi29(const GainProblem& p, const Mat& K, const AffineMatrix& P1, const AffineMatrix& P2,
                   const AffineMatrix& Qt, const Weights& w, double lambda, double lam_sq, double eps,
                   double rho_M) {
  const auto n = p.A.rows(), q = p.C.rows(), m = p.B.cols();
  const Mat Acl = p.A - p.B * K;
  const Mat CtC = p.C.transpose() * p.C;
  const AffineMatrix g1 = p.A.transpose() * P1 + P1 * p.A - lambda * (Qt * p.C + p.C.transpose() * Qt.transpose()) + eps * P1;
  const AffineMatrix g2 = Acl.transpose() * P2 + P2 * Acl + times(w.x2, rho_M * lam_sq * CtC) + eps * P2;
  const AffineMatrix cross = K.transpose() * p.B.transpose() * P2;
  const AffineMatrix P2B = P2 * p.B;
  const AffineMatrix Z;
  return block_matrix({{g1, cross, P1, Qt, Z, Z},
                       {cross.transpose(), g2, Z, Z, P2, P2B},
                       {P1, Z, -times(w.x1, eye(n)), Z, Z, Z},
                       {Qt.transpose(), Z, Z, -times(w.x2, eye(q)), Z, Z},
                       {Z, P2, Z, Z, -times(w.h1, eye(n)), Z},
                       {Z, P2B.transpose(), Z, Z, Z, -times(w.h2, eye(m))}});
}

// Condition (30), first matrix, one mode (ρ P1LLᵀP1 = (1/ρ1 + 1/ρ2) Qt Qtᵀ by two Schur blocks).
AffineMatrix lmi30a(const GainProblem& p, const Mat& K, const AffineMatrix& P1, const AffineMatrix& P2,
                    const AffineMatrix& Qt, const Weights& w, double lambda, double lam_sq, double Lambda) {
  const auto n = p.A.rows(), q = p.C.rows(), m = p.B.cols();
  const Mat Acl = p.A - p.B * K;
  const Mat CtC = p.C.transpose() * p.C;
  const AffineMatrix g3 = p.A.transpose() * P1 + P1 * p.A - lambda * (Qt * p.C + p.C.transpose() * Qt.transpose()) - Lambda * P1;
  const AffineMatrix g4 = Acl.transpose() * P2 + P2 * Acl + times(w.r2, 2.0 * lam_sq * CtC) - Lambda * P2;
  const AffineMatrix cross = K.transpose() * p.B.transpose() * P2;
  const AffineMatrix P2B = P2 * p.B;
  const AffineMatrix Z;
  return block_matrix({{g3, cross, P1, Qt, Qt, Z, Z},
                       {cross.transpose(), g4, Z, Z, Z, P2, P2B},
                       {P1, Z, -times(w.x1, eye(n)), Z, Z, Z, Z},
                       {Qt.transpose(), Z, Z, -times(w.r1, eye(q)), Z, Z, Z},
                       {Qt.transpose(), Z, Z, Z, -times(w.r2, eye(q)), Z, Z},
                       {Z, P2, Z, Z, Z, -times(w.h1, eye(n)), Z},
                       {Z, P2B.transpose(), Z, Z, Z, Z, -times(w.h2, eye(m))}});
}

// Condition (30), second inequality: (ρ1ϱ_M + 2ρ2) λ² CᵀC − Λ P ⪯ 0 (P = P1 as printed).
AffineMatrix lmi30b(const GainProblem& p, const AffineMatrix& P, const Weights& w, double lam_sq, double rho_M,
                    double Lambda) {
  const Mat CtC = p.C.transpose() * p.C;
  return times(w.r1, rho_M * lam_sq * CtC) + times(w.r2, 2.0 * lam_sq * CtC) - Lambda * P;
}

std::vector<std::pair<double, double>> modes_all(const Vec& lam) {
  std::vector<std::pair<double, double>> r;
  for (Eigen::Index k = 0; k < lam.size(); ++k) r.emplace_back(lam(k), lam(k) * lam(k));
  return r;
}
std::vector<std::pair<double, double>> modes_ends(const Vec& lam) {
  const double a = lam.minCoeff(), b = lam.maxCoeff();
  return {{a, a * a}, {b, b * b}};
}
std::vector<std::pair<double, double>> modes_printed(const Vec& lam) {
  const double b = lam.maxCoeff();
  return {{lam.minCoeff(), b * b}};
}

EigenCheck eig_check(const std::string& name, const Mat& m, bool required = true) {
  EigenCheck c;
  c.name = name;
  c.required = required;
  Eigen::EigenSolver<Mat> es(m, false);
  c.max_real = -std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    c.eigenvalues.push_back(es.eigenvalues()(i));
    c.max_real = std::max(c.max_real, es.eigenvalues()(i).real());
  }
  c.hurwitz = c.max_real < 0.0;
  return c;
}

Mat harmonic(double chi) {
  Mat m(2, 2);
  m << 0, chi, -chi, 0;
  return m;
}

// Scalar options for building (29)/(30) problems.
struct Build {
  bool with29 = true, with30 = false;
  std::vector<std::pair<double, double>> modes29, modes30;
  bool printed30 = true;  // (30)'s second inequality against P1 (as printed)
  double eps = 0.25, rho_M = 0.3, Lambda = 5.0;
  bool free_weights = false;
  double p_lo = 1e-6, p_hi = 1e6, w_min = 1e-3, w_max = 1e5;
  bool L_free = false;
  double qt_max = std::numeric_limits<double>::infinity();  // |entries of Qt = P1·L| (L free only)
};

struct BuiltSolution {
  MarginSolution sol;
  Mat P1, P2, L;
  GainProblem weights;  // problem with the weights found (free) or given (fixed)
};

BuiltSolution build_and_solve(const GainProblem& p, const Mat& L, const Mat& K, const Build& b) {
  const auto n = static_cast<int>(p.A.rows()), q = static_cast<int>(p.C.rows());
  MarginProblem mp;
  const AffineMatrix P1 = mp.symmetric("P1", n, b.p_lo, b.p_hi);
  const AffineMatrix P2 = mp.symmetric("P2", n, b.p_lo, b.p_hi);
  const int first_qt = mp.lmi.variable_count();
  const AffineMatrix Qt = b.L_free ? mp.lmi.add_matrix("Qt", n, q) : P1 * L;
  if (b.L_free && std::isfinite(b.qt_max))
    for (int v = first_qt; v < mp.lmi.variable_count(); ++v) mp.lmi.add_bounds(v, -b.qt_max, b.qt_max);
  const Weights w = b.free_weights ? mp.free_weights(b.w_min, b.w_max) : fixed_weights(p);
  if (b.with29)
    for (const auto& [lam, lsq] : b.modes29)
      mp.negative("(29) lambda=" + fmt(lam), lmi29(p, K, P1, P2, Qt, w, lam, lsq, b.eps, b.rho_M));
  if (b.with30)
    for (const auto& [lam, lsq] : b.modes30) {
      mp.negative("(30a) lambda=" + fmt(lam), lmi30a(p, K, P1, P2, Qt, w, lam, lsq, b.Lambda));
      mp.negative("(30b) lambda=" + fmt(lam), lmi30b(p, b.printed30 ? P1 : P2, w, lsq, b.rho_M, b.Lambda));
    }
  BuiltSolution out;
  // ρ1, ρ2 only occur in (30); without it they would be unconstrained variables.
  if (b.free_weights && !b.with30) {
    mp.lmi.add_bounds(w.vars[4], 1.0, 1.0);
    mp.lmi.add_bounds(w.vars[5], 1.0, 1.0);
  }
  out.sol = solve_margin(mp);
  out.weights = p;
  if (out.sol.solved) {
    out.P1 = P1.evaluate(out.sol.y);
    out.P2 = P2.evaluate(out.sol.y);
    out.L = b.L_free ? Mat(out.P1.ldlt().solve(Qt.evaluate(out.sol.y))) : L;
    if (b.free_weights) {
      const auto& y = out.sol.y;
      out.weights.X1 = y(w.vars[0]);
      out.weights.X2 = y(w.vars[1]);
      out.weights.H1 = y(w.vars[2]);
      out.weights.H2 = y(w.vars[3]);
      if (b.with30) {
        out.weights.rho1 = y(w.vars[4]);
        out.weights.rho2 = y(w.vars[5]);
      }
    }
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

GainProblem paper_example() {
  GainProblem p;
  p.A = Mat(2, 2);
  p.A << 0, 1, 0, 0;
  p.B = Mat(2, 1);
  p.B << 0, 1;
  p.C = Mat(1, 2);
  p.C << 1, 1;
  p.D = Mat(2, 2);
  p.D << 0, 0, -0.6, -0.6;
  p.E = Mat(2, 2);
  p.E << 0, 0, -0.3, -0.3;
  p.F = Mat(1, 2);
  p.F << -0.6, -0.6;
  p.laplacian = Mat(3, 3);
  p.laplacian << 2, -1, 0, -1, 2, -1, 0, -1, 1;
  p.gust_frequencies = Vec(3);
  p.gust_frequencies << 1.2, 2.3, 3.1;
  return p;  // scalars: the defaults of GainProblem are the paper's section-4 values
}

Mat paper_printed_L() {
  Mat L(2, 1);
  L << -1.2269, 0.2324;
  return L;
}

Mat paper_printed_K() {
  Mat K(1, 2);
  K << -864.8314, -767.2462;
  return K;
}

Vec laplacian_eigenvalues(const GainProblem& problem) {
  Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (problem.laplacian + problem.laplacian.transpose()),
                                        Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

// ---------------------------------------------------------------------------------------------

Theorem2Result theorem2(const GainProblem& p) {
  check_dimensions(p);
  Theorem2Result r;
  const auto n = static_cast<int>(p.A.rows()), q = static_cast<int>(p.C.rows()), m = static_cast<int>(p.B.cols());
  const Vec lam = laplacian_eigenvalues(p);
  const double lmin = lam.minCoeff(), lmax = lam.maxCoeff();
  const Mat CtC = p.C.transpose() * p.C;

  MarginProblem mp;
  const double bound = 1e3;
  const AffineMatrix P1 = mp.symmetric("P1", n, 1e-6, bound);
  const AffineMatrix P2 = mp.symmetric("P2", n, 1e-6, bound);
  const AffineMatrix Q = mp.lmi.add_matrix("Q", q, n);   // Q = LᵀP1
  const AffineMatrix M = mp.lmi.add_matrix("M", m, m);   // P2B = BM
  const AffineMatrix Zv = mp.lmi.add_matrix("Z", m, n);  // Z = MK
  for (int v = 0; v < mp.lmi.variable_count(); ++v) {
    const std::string& nm = mp.lmi.variable_name(v);
    if (nm[0] == 'Q' || nm[0] == 'M' || nm[0] == 'Z') mp.lmi.add_bounds(v, -bound, bound);
  }
  const AffineMatrix g1 = p.A.transpose() * P1 + P1 * p.A - lmin * (Q.transpose() * p.C + p.C.transpose() * Q) + p.epsilon * P1;
  const AffineMatrix BZ = p.B * Zv;
  const AffineMatrix g2 = p.A.transpose() * P2 + P2 * p.A - BZ - BZ.transpose() + cst(p.X2 * p.rho_M * lmax * lmax * CtC) + p.epsilon * P2;
  const AffineMatrix O;
  const AffineMatrix lmi51 = block_matrix({{g1, P1, Q.transpose(), BZ.transpose(), O, O},
                                           {P1, cst(-p.X1 * eye(n)), O, O, O, O},
                                           {Q, O, cst(-p.X2 * eye(q)), O, O, O},
                                           {BZ, O, O, g2, P2, P2 * p.B},
                                           {O, O, O, P2, cst(-p.H1 * eye(n)), O},
                                           {O, O, O, (P2 * p.B).transpose(), O, cst(-p.H2 * eye(m))}});
  const AffineMatrix W = P2 * p.B - p.B * M;  // n×m
  const AffineMatrix lmi52 = block_matrix({{cst(-p.phi * eye(m)), W.transpose()}, {W, cst(-p.phi * eye(n))}});
  mp.negative("(51)", lmi51);
  mp.negative("(52)", lmi52);
  const MarginSolution s = solve_margin(mp);
  r.status = s.status;
  r.solver_message = s.message;
  r.margin = s.solved ? s.min_margin : -std::numeric_limits<double>::infinity();

  r.structural_obstruction = p.A.col(0).isZero(0.0) && p.B.row(0).isZero(0.0) && (CtC(0, 0) > 0.0 || p.epsilon > 0.0);
  r.gamma2_11_lower_bound = p.X2 * p.rho_M * lmax * lmax * CtC(0, 0);
  if (s.solved) r.gamma2_11_at_solution = g2.evaluate(s.y)(0, 0);
  r.feasible = s.holds && !r.structural_obstruction;
  std::ostringstream why;
  if (r.structural_obstruction) {
    why << "infeasible for every parameter choice: the first column of A and the first row of B are zero, "
           "so the (1,1) entry of Gamma2 = A'P2 + P2A - BZ - Z'B' + X2*rho_M*lmax^2*C'C + eps*P2 equals "
           "X2*rho_M*lmax^2*(C'C)11 + eps*p2_11 = "
        << fmt(r.gamma2_11_lower_bound) << " + " << fmt(p.epsilon) << "*p2_11 > 0 for every P2 > 0 and every Z; "
        << "a diagonal entry of a matrix required to be negative definite is positive. ";
  }
  if (s.solved) {
    why << "CSDP margin t* = " << fmt(r.margin) << " (best achievable: (51) <= -t I, (52) <= -t I, 1e-6 I <= P1, P2 <= 1e3 I, |entries of Q, M, Z| <= 1e3; "
        << "Gamma2(1,1) at the solver's point = " << fmt(r.gamma2_11_at_solution) << ").";
  } else {
    why << "CSDP: " << s.message << ".";
  }
  if (r.feasible) {
    const Mat P1v = P1.evaluate(s.y);
    r.L = P1v.ldlt().solve(Mat(Q.evaluate(s.y).transpose()));
    r.K = M.evaluate(s.y).fullPivLu().solve(Zv.evaluate(s.y));
  }
  r.reason = why.str();
  return r;
}

std::string Theorem2Result::to_text() const {
  std::ostringstream o;
  o << "Theorem 2, LMIs (51)-(52) as printed: " << (feasible ? "FEASIBLE" : "INFEASIBLE") << "\n";
  o << "  margin t* = " << fmt(margin) << "  (solver status: " << to_string(status) << ")\n";
  o << "  Gamma2(1,1) >= X2*rho_M*lmax^2*(C'C)11 = " << fmt(gamma2_11_lower_bound) << "\n";
  o << "  reason: " << reason << "\n";
  if (feasible) o << "  L = " << fmt_mat(L) << "  K = " << fmt_mat(K) << "\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------------

VerifyResult verify(const GainProblem& p, const Mat& L, const Mat& K) {
  check_dimensions(p);
  const auto n = p.A.rows();
  if (L.rows() != n || L.cols() != p.C.rows()) throw std::invalid_argument("verify: L must be n x q");
  if (K.rows() != p.B.cols() || K.cols() != n) throw std::invalid_argument("verify: K must be p x n");
  VerifyResult r;
  const Vec lam = laplacian_eigenvalues(p);
  r.laplacian_eigenvalues = lam;
  const double lmin = lam.minCoeff();
  const auto N = p.laplacian.rows();

  // (27): G = diag(L̄⁻¹ 1), GL̄ + L̄ᵀG ≥ λmin I.
  {
    ConditionReport c;
    c.name = "(27) G*Lbar + Lbar'*G >= lambda_min*I";
    const Vec g = p.laplacian.fullPivLu().solve(Vec::Ones(N));
    const Mat G = g.asDiagonal();
    const double e = -max_eigenvalue_sym(-(G * p.laplacian + p.laplacian.transpose() * G));
    c.margin = std::min(e - lmin, g.minCoeff());
    c.holds = g.minCoeff() > 0 && e >= lmin;
    c.detail = "g = " + fmt_mat(g.transpose()) + ", lambda_min(GL+L'G) = " + fmt(e) + " vs lambda_min(Lbar) = " + fmt(lmin);
    r.data_conditions.push_back(c);
  }
  // (28): μ = −G⊗(χ̌ᵀ+χ̌) + λmin I⊗ED must be positive definite for ζ to exist.
  {
    ConditionReport c;
    c.name = "(28) mu > 0 (then zeta >= 1 + H2*lmax(F'F)/lmin(mu))";
    if (p.E.cols() == n && p.D.rows() == n && p.E.rows() == p.D.cols()) {
      const Mat ED = p.E * p.D;
      const Mat mu = lmin * kron(eye(N), ED);  // χ̌ skew: χ̌ᵀ + χ̌ = 0, so the G term vanishes
      const double mu_min = -max_eigenvalue_sym(-mu);
      c.margin = mu_min;
      c.holds = mu_min > 0;
      c.detail = "ED = " + fmt_mat(ED) + " is not symmetric; lambda_min(sym(mu)) = " + fmt(mu_min);
      if (c.holds) {
        const double FtF = max_eigenvalue_sym(p.F.transpose() * p.F);
        c.detail += ", zeta >= " + fmt(1.0 + p.H2 * FtF / mu_min);
      } else {
        c.detail += " <= 0: no zeta satisfies the proof's step (45) with V2 = e_d'(G x I)e_d";
      }
    } else {
      c.detail = "E, D dimensions do not allow E*D";
    }
    r.data_conditions.push_back(c);
  }
  // (31): n(t0,t)/(t−t0) ≤ (ε−σ)/((ε+Λ)ϑ) — a bound on the attack, reported.
  {
    ConditionReport c;
    c.name = "(31) attack-rate bound";
    const AttackBound bound = attack_rate_bound(p.epsilon, p.sigma, p.Lambda, p.vartheta);
    c.holds = p.sigma > 0 && p.sigma < p.epsilon && p.vartheta > 0;
    c.margin = bound.retries_per_s;
    c.detail = "admissible retry rate n/(t-t0) <= " + fmt(bound.retries_per_s) + " 1/s, i.e. at most " +
               fmt(100.0 * bound.time_share) + " % of the time under communication-interruption attack";
    r.data_conditions.push_back(c);
  }
  // Disturbance-observer error dynamics (26) with per-train χ_i: blkdiag(χ̌_i) − L̄⊗ED.
  if (p.gust_frequencies.size() == N && p.E.rows() == 2 && p.D.cols() == 2 && p.E.cols() == n && p.D.rows() == n) {
    Mat Ad = -kron(p.laplacian, p.E * p.D);
    for (Eigen::Index i = 0; i < N; ++i) Ad.block(2 * i, 2 * i, 2, 2) += harmonic(p.gust_frequencies(i));
    r.eigen_checks.push_back(eig_check("disturbance error (26): blkdiag(chi_i) - Lbar x ED", Ad, false));
  }
  // Closed-loop eigenvalues.
  r.eigen_checks.push_back(eig_check("A - BK", p.A - p.B * K));
  for (Eigen::Index k = 0; k < lam.size(); ++k)
    r.eigen_checks.push_back(eig_check("A - lambda*L*C, lambda=" + fmt(lam(k)), p.A - lam(k) * L * p.C));
  // A cut-off train's observer (15) runs on its held memory sample and neighbour estimates, which
  // are constants, with its own control input u_i = −K x̂_i: the estimate's own dynamics are
  // A − BK − l̄_ii LC (not A − l̄_ii LC, which leaves out the input the train keeps applying).
  for (Eigen::Index i = 0; i < N; ++i)
    r.eigen_checks.push_back(eig_check("attacked train " + std::to_string(i + 1) +
                                           ": A - BK - lbar_ii*L*C (cut-off observer: memory sample and neighbour "
                                           "estimates held, own input u = -K xhat), lbar_ii=" +
                                           fmt(p.laplacian(i, i)),
                                       p.A - p.B * K - p.laplacian(i, i) * L * p.C));
  r.eigen_checks.push_back(eig_check("open-loop predictor A (cut-off observer without correction)", p.A, false));

  // LMI conditions with the problem's fixed scalars.
  Build b;
  b.eps = p.epsilon;
  b.rho_M = p.rho_M;
  b.Lambda = p.Lambda;
  auto report = [&](const std::string& name, const BuiltSolution& s, const std::string& what) {
    ConditionReport c;
    c.name = name;
    c.holds = s.sol.holds;
    c.margin = s.sol.solved ? s.sol.min_margin : -std::numeric_limits<double>::infinity();
    c.detail = what + (s.sol.solved ? "; solver t* = " + fmt(s.sol.t_solver) + ", min eig(P) = " + fmt(s.sol.min_p_eig)
                                    : "; " + s.sol.message);
    r.gain_conditions.push_back(c);
  };
  b.modes29 = modes_printed(lam);
  report("(29) as printed", build_and_solve(p, L, K, b), "observer block at lambda_min only, trigger term lambda_max^2");
  b.modes29 = modes_all(lam);
  const BuiltSolution s29 = build_and_solve(p, L, K, b);
  report("(29) per mode", s29, "every eigenvalue lambda_k of Lbar, trigger term lambda_k^2");
  b.with29 = false;
  b.with30 = true;
  b.modes30 = modes_printed(lam);
  report("(30) as printed", build_and_solve(p, L, K, b), "lambda_min in Gamma3, lambda_max^2, second inequality vs Lambda*P1");
  b.modes30 = modes_all(lam);
  report("(30) per mode", build_and_solve(p, L, K, b), "every lambda_k, lambda_k^2, second inequality vs Lambda*P1");
  b.with29 = true;
  const BuiltSolution joint = build_and_solve(p, L, K, b);
  report("(29)+(30) per mode, common P1, P2", joint, "the certificate Theorem 1 needs");
  if (joint.sol.solved) {
    r.P1 = joint.P1;
    r.P2 = joint.P2;
  }

  bool eig_ok = true;
  for (const auto& e : r.eigen_checks)
    if (e.required && !e.hurwitz) eig_ok = false;
  r.gains_accepted = joint.sol.holds && eig_ok;
  r.data_conditions_hold = true;
  for (size_t i = 0; i < 3 && i < r.data_conditions.size(); ++i)
    if (!r.data_conditions[i].holds) r.data_conditions_hold = false;

  std::ostringstream sum;
  sum << (r.gains_accepted ? "ACCEPTED" : "REJECTED") << ":";
  if (!joint.sol.holds) sum << " corrected (29)+(30) not certified (margin " << fmt(r.gain_conditions.back().margin) << ");";
  for (const auto& e : r.eigen_checks)
    if (e.required && !e.hurwitz) sum << " " << e.name << " not Hurwitz (max Re = " << fmt(e.max_real) << ");";
  if (r.gains_accepted) sum << " corrected (29)+(30) hold with margin " << fmt(r.gain_conditions.back().margin)
                            << " and every required closed loop is Hurwitz;";
  if (!r.data_conditions_hold) sum << " note: data condition(s) of Theorem 1 fail independently of L, K (see (27)/(28)/(31)).";
  r.summary = sum.str();
  return r;
}

std::string VerifyResult::to_text() const {
  std::ostringstream o;
  o << "verify: " << summary << "\n";
  o << "  eigenvalues of Lbar: " << fmt_mat(laplacian_eigenvalues.transpose()) << "\n";
  o << "  data conditions (independent of L, K):\n";
  for (const auto& c : data_conditions)
    o << "    " << (c.holds ? "[ok]   " : "[FAIL] ") << c.name << "  margin " << fmt(c.margin) << "  -- " << c.detail << "\n";
  o << "  gain conditions (LMIs in P1, P2 for the given L, K):\n";
  for (const auto& c : gain_conditions)
    o << "    " << (c.holds ? "[ok]   " : "[FAIL] ") << c.name << "  margin " << fmt(c.margin) << "  -- " << c.detail << "\n";
  o << "  closed-loop eigenvalues:\n";
  for (const auto& e : eigen_checks) {
    o << "    " << (e.hurwitz ? "[ok]   " : (e.required ? "[FAIL] " : "[info] ")) << e.name << ":";
    for (const auto& z : e.eigenvalues) o << " " << fmt(z.real(), 5) << (z.imag() >= 0 ? "+" : "") << fmt(z.imag(), 5) << "i";
    o << "\n";
  }
  if (P1.size() > 0) o << "  P1 = " << fmt_mat(P1) << "\n  P2 = " << fmt_mat(P2) << "\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------------

AttackBound attack_rate_bound(double epsilon, double sigma, double Lambda, double vartheta) {
  AttackBound b;
  b.time_share = (epsilon - sigma) / (epsilon + Lambda);
  b.retries_per_s = b.time_share / vartheta;
  return b;
}

namespace {

// Free Young weights and the normalisation P ⪰ I (the problems below are homogeneous in
// (P, Q, weights) when the weights are free).
Build synthesis_build(const GainProblem& p, const SynthesisOptions& o) {
  Build b;
  const Vec lam = laplacian_eigenvalues(p);
  // λmin and λmax imply every eigenvalue in between (docs/model.md §3.5.1), for (30) as for (29).
  b.modes29 = modes_ends(lam);
  b.modes30 = modes_ends(lam);
  b.eps = p.epsilon;
  b.rho_M = p.rho_M;
  b.Lambda = p.Lambda;
  b.free_weights = true;
  b.p_lo = 1.0;
  b.p_hi = 1e4;
  b.w_min = o.weight_min;
  b.w_max = o.weight_max;
  // P1 ⪰ I gives ‖L‖₂ = ‖P1⁻¹Qt‖₂ <= ‖Qt‖_F <= √(nq)·max|Qt_ij|: this keeps ‖L‖₂ <= observer_gain_max.
  b.qt_max = o.observer_gain_max / std::sqrt(static_cast<double>(p.A.rows() * p.C.rows()));
  return b;
}

// (29) at λmin and λmax with free Young weights; L free (Qt variable) or fixed.
BuiltSolution decrease_condition(const GainProblem& p, const Mat& L, const Mat& K, double eps, double rho_M,
                                 bool L_free, const SynthesisOptions& o) {
  Build b = synthesis_build(p, o);
  b.eps = eps;
  b.rho_M = rho_M;
  b.L_free = L_free;
  return build_and_solve(p, L, K, b);
}

// The largest x in [lo, hi] with ok(x), for ok true below some threshold and false above, by
// geometric bisection (`iterations` halvings of log(hi/lo)). 0 if ok(lo) fails.
template <class Ok>
double largest_feasible(const Ok& ok, double lo, double hi, int iterations) {
  if (!ok(lo)) return 0.0;
  if (ok(hi)) return hi;
  for (int it = 0; it < iterations; ++it) {
    const double mid = std::sqrt(lo * hi);
    (ok(mid) ? lo : hi) = mid;
  }
  return lo;
}

// Largest ϱ_M certified by (29); with `above` > 0 only if it exceeds `above` (else 0), which
// costs one solve for a candidate that cannot beat the best so far.
double max_rho(const GainProblem& p, const Mat& L, const Mat& K, double eps, bool L_free, const SynthesisOptions& o,
               double above = 0.0) {
  const auto ok = [&](double rho) { return decrease_condition(p, L, K, eps, rho, L_free, o).sol.holds; };
  return largest_feasible(ok, above > 0.0 ? above * (1.0 + 1e-3) : 1e-6, 1.0, 12);
}

bool admissible(const GainProblem& p, const Mat& K, const SynthesisOptions& o) {
  if (K(0, 0) <= 0.0 || K(0, 1) <= 0.0) return false;
  if (o.accel_max && std::abs(K(0, 0)) * o.position_ref + std::abs(K(0, 1)) * o.velocity_ref > *o.accel_max * (1 + 1e-12))
    return false;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Mat>(p.A - p.B * K, false).eigenvalues();
  return ev.cwiseAbs().maxCoeff() <= o.pole_max * (1 + 1e-12);
}

Mat gain(double log_k1, double log_k2) {
  Mat K(1, 2);
  K << std::pow(10.0, log_k1), std::pow(10.0, log_k2);
  return K;
}

struct SearchResult {
  Mat K;
  double rho = 0.0;
  int tried = 0;
};

// Coarse log grid over the bounded K family, then local refinement around the best point.
SearchResult search_K(const GainProblem& p, double eps, const SynthesisOptions& o) {
  double k1max = o.pole_max * o.pole_max, k2max = 2.0 * o.pole_max;  // |s| <= pole_max implies these
  if (o.accel_max) {
    k1max = std::min(k1max, *o.accel_max / o.position_ref);
    k2max = std::min(k2max, *o.accel_max / o.velocity_ref);
  }
  const int g = std::max(2, o.grid);
  const double span1 = 4.0, span2 = 2.5;  // decades below the largest k1, k2
  double d1 = span1 / (g - 1), d2 = span2 / (g - 1);
  const Mat noL = Mat::Zero(p.A.rows(), p.C.rows());
  SearchResult best;
  double u = 0.0, v = 0.0;  // log10 of the best K
  const auto consider = [&](double lu, double lv) {
    const Mat K = gain(lu, lv);
    if (!admissible(p, K, o)) return;
    ++best.tried;
    const double rho = max_rho(p, noL, K, eps, true, o, best.rho);
    if (rho > best.rho) best = {K, rho, best.tried}, u = lu, v = lv;
  };
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) consider(std::log10(k1max) - span1 + i * d1, std::log10(k2max) - span2 + j * d2);
  for (int r = 0; r < o.refinements && best.rho > 0.0; ++r) {
    d1 *= 0.5;
    d2 *= 0.5;
    const double cu = u, cv = v;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        if (i || j) consider(cu + i * d1, cv + j * d2);
  }
  return best;
}

}  // namespace

double max_certifiable_rho_M(const GainProblem& p, const Mat& K, double eps, const SynthesisOptions& o) {
  check_dimensions(p);
  return max_rho(p, Mat::Zero(p.A.rows(), p.C.rows()), K, eps, true, o);
}

bool joint_certificate_exists(const GainProblem& p, const Mat& L, const Mat& K, const SynthesisOptions& o,
                              GainProblem* weights) {
  check_dimensions(p);
  Build b = synthesis_build(p, o);
  b.with30 = true;
  const BuiltSolution s = build_and_solve(p, L, K, b);
  if (s.sol.holds && weights) *weights = s.weights;
  return s.sol.holds;
}

Certificate certify(const GainProblem& p, const Mat& L, const Mat& K, const SynthesisOptions& o) {
  check_dimensions(p);
  Certificate c;
  c.scalars = p;
  c.max_rho_M = max_rho(p, L, K, p.epsilon, false, o);
  if (c.max_rho_M <= 0.0) {
    c.message = "(29) does not hold with these gains at epsilon = " + fmt(p.epsilon) + " for any rho_M >= 1e-6";
    return c;
  }
  // Certified below the largest ϱ_M (where the margin is 0), never above the problem's ϱ_M.
  c.rho_M = std::min(p.rho_M, o.rho_safety * c.max_rho_M);
  GainProblem q = p;
  q.rho_M = c.rho_M;
  const auto ok_eps = [&](double eps) { return decrease_condition(q, L, K, eps, c.rho_M, false, o).sol.holds; };
  c.max_epsilon = largest_feasible(ok_eps, 1e-4, 1e3, 14);
  // Smallest Λ: (30) gets easier as Λ grows (−ΛP terms), so double until it holds, then bisect.
  const auto ok_lambda = [&](double Lambda, GainProblem* w) {
    q.Lambda = Lambda;
    return joint_certificate_exists(q, L, K, o, w);
  };
  double hi = 1e-2;
  while (hi <= o.Lambda_max && !ok_lambda(hi, nullptr)) hi *= 2.0;
  if (hi > o.Lambda_max) {
    c.message = "(29)+(30) do not hold jointly at rho_M = " + fmt(c.rho_M) + " for any Lambda <= " + fmt(o.Lambda_max);
    return c;
  }
  double lo = hi * 0.5;
  for (int it = 0; it < 16 && hi > 1e-2; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ok_lambda(mid, nullptr) ? hi : lo) = mid;
  }
  c.Lambda_min = hi;
  ok_lambda(hi, &c.scalars);
  c.scalars.rho_M = c.rho_M;
  c.scalars.Lambda = c.Lambda_min;
  c.attack = attack_rate_bound(p.epsilon, p.sigma, c.Lambda_min, p.vartheta);
  c.certified = verify(c.scalars, L, K).gains_accepted;
  std::ostringstream m;
  m << (c.certified ? "certified" : "NOT certified (verify rejects the certificate's scalars)") << ": rho_M = "
    << fmt(c.rho_M) << " (largest " << fmt(c.max_rho_M) << "), largest epsilon at that rho_M " << fmt(c.max_epsilon)
    << ", smallest Lambda for (30) " << fmt(c.Lambda_min) << " -> (31) admits " << fmt(c.attack.retries_per_s)
    << " retries/s, " << fmt(100.0 * c.attack.time_share) << " % of the time under attack";
  c.message = m.str();
  return c;
}

SynthesisResult synthesize(const GainProblem& problem, const SynthesisOptions& o) {
  check_dimensions(problem);
  SynthesisResult r;
  r.options = o;
  r.paper_rho_M = problem.rho_M;
  if (problem.B.cols() != 1 || problem.A.rows() != 2)
    throw std::invalid_argument("synthesize: the K search is written for the 2-state, 1-input train model");
  if (o.accel_max && !(*o.accel_max > 0.0)) throw std::invalid_argument("synthesize: accel_max must be positive");
  if (!(o.pole_max > 0.0)) throw std::invalid_argument("synthesize: pole_max must be positive");

  double eps = problem.epsilon;
  SearchResult best;
  for (; eps >= o.min_epsilon; eps *= 0.5) {
    best = search_K(problem, eps, o);
    r.candidates_tried += best.tried;
    if (best.rho > 0.0) break;
  }
  if (best.rho <= 0.0) {
    r.message = "no K within the bounds certifies (29) for any rho_M >= 1e-6 and epsilon >= " + fmt(o.min_epsilon);
    return r;
  }
  r.best_rho_M = best.rho;
  const double rho_c = o.rho_safety * best.rho;
  const Mat noL = Mat::Zero(2, problem.C.rows());
  r.K = best.K;
  r.L = decrease_condition(problem, noL, best.K, eps, rho_c, true, o).L;
  r.peak_accel_bound = std::abs(r.K(0, 0)) * o.position_ref + std::abs(r.K(0, 1)) * o.velocity_ref;

  GainProblem at = problem;
  at.epsilon = eps;
  at.rho_M = rho_c;
  r.certificate = certify(at, r.L, r.K, o);
  r.max_certified_rho_M = r.certificate.max_rho_M;
  r.certified = r.certificate.scalars;
  if (r.certificate.Lambda_min > 0.0) r.verification = verify(r.certified, r.L, r.K);
  r.feasible = r.certificate.Lambda_min > 0.0 && r.verification.gains_accepted;
  std::ostringstream msg;
  msg << (r.feasible ? "certified" : "NOT certified") << ": epsilon = " << fmt(eps) << ", rho_M = "
      << fmt(r.certified.rho_M) << " (largest with these gains " << fmt(r.max_certified_rho_M)
      << ", largest with any K in the bounds " << fmt(r.best_rho_M) << ", the problem asks " << fmt(problem.rho_M)
      << "), smallest Lambda for (30) = " << fmt(r.certificate.Lambda_min);
  r.message = msg.str();
  return r;
}

std::string Certificate::to_text() const {
  std::ostringstream o;
  o << "  (29): largest certified rho_M with these gains " << fmt(max_rho_M) << " at epsilon = " << fmt(scalars.epsilon)
    << "; certificate at rho_M = " << fmt(rho_M) << ", where the largest decay rate epsilon is " << fmt(max_epsilon) << "\n";
  if (Lambda_min > 0.0) {
    o << "  (30): smallest Lambda = " << fmt(Lambda_min) << " (bisection; the paper uses 5)\n";
    o << "  (31) with that Lambda: n/(t-t0) <= (eps-sigma)/((eps+Lambda)*vartheta) = " << fmt(attack.retries_per_s)
      << " retries/s, i.e. at most " << fmt(100.0 * attack.time_share, 4) << " % of the time under attack ("
      << fmt(attack.time_share * 100.0, 4) << " s per 100 s)\n";
    o << "  scalars: eps = " << fmt(scalars.epsilon) << ", rho_M = " << fmt(scalars.rho_M) << ", Lambda = "
      << fmt(scalars.Lambda) << ", X1 = " << fmt(scalars.X1) << ", X2 = " << fmt(scalars.X2) << ", H1 = "
      << fmt(scalars.H1) << ", H2 = " << fmt(scalars.H2) << ", rho1 = " << fmt(scalars.rho1) << ", rho2 = "
      << fmt(scalars.rho2) << ", sigma = " << fmt(scalars.sigma) << ", vartheta = " << fmt(scalars.vartheta) << "\n";
  }
  o << "  " << message << "\n";
  return o.str();
}

std::string SynthesisResult::to_text(bool with_verification) const {
  std::ostringstream o;
  o << "synthesize: " << message << "\n";
  o << "  bounds on K: poles of A - BK within |s| <= " << fmt(options.pole_max) << " 1/s";
  if (options.accel_max)
    o << ", |k1|*" << fmt(options.position_ref) << " m + |k2|*" << fmt(options.velocity_ref)
      << " m/s <= " << fmt(*options.accel_max) << " m/s^2";
  else
    o << ", no acceleration bound";
  o << "\n";
  if (K.size() > 0) {
    o << "  largest certifiable rho_M for this problem (any K in the bounds, L free): " << fmt(best_rho_M)
      << " (the problem asks " << fmt(paper_rho_M) << ")\n";
    o << "  K = " << fmt_mat(K) << "   (u = -K*xhat; |K*xi| <= " << fmt(peak_accel_bound) << " m/s^2 for |ds| <= "
      << fmt(options.position_ref) << " m, |dv| <= " << fmt(options.velocity_ref) << " m/s)\n";
    o << "  L = " << fmt_mat(L) << "   (correction + L*C*(theta_mem - theta_hat))\n";
    o << certificate.to_text();
    o << "  K candidates tried: " << candidates_tried << "\n";
    if (with_verification) o << verification.to_text();
  }
  return o.str();
}

}  // namespace railcosim::synthesis
