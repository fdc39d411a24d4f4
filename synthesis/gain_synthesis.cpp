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
  const AffineMatrix Qt = b.L_free ? mp.lmi.add_matrix("Qt", n, q) : P1 * L;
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
    const double rhs = (p.epsilon - p.sigma) / ((p.epsilon + p.Lambda) * p.vartheta);
    c.holds = p.sigma > 0 && p.sigma < p.epsilon && p.vartheta > 0;
    c.margin = rhs;
    c.detail = "admissible retry rate n/(t-t0) <= " + fmt(rhs) + " 1/s, i.e. at most " + fmt(100.0 * rhs * p.vartheta) +
               " % of the time under communication-interruption attack";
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

namespace {

// (29) at λmin and λmax (per mode) with free Young weights; L free (Qt variable) or fixed.
BuiltSolution decrease_condition(const GainProblem& p, const Mat& L, const Mat& K, double eps, double rho_M,
                                 bool L_free, const SynthesisOptions& o) {
  Build b;
  b.modes29 = modes_ends(laplacian_eigenvalues(p));
  b.eps = eps;
  b.rho_M = rho_M;
  b.free_weights = true;
  b.p_lo = 1.0;  // the problem is homogeneous in (P, Q, weights): normalise P ⪰ I
  b.p_hi = 1e4;
  b.w_min = o.weight_min;
  b.w_max = o.weight_max;
  b.L_free = L_free;
  return build_and_solve(p, L, K, b);
}

double max_rho(const GainProblem& p, const Mat& L, const Mat& K, double eps, bool L_free, const SynthesisOptions& o) {
  double lo = 1e-6;
  if (!decrease_condition(p, L, K, eps, lo, L_free, o).sol.holds) return 0.0;
  double hi = 1.0;
  if (decrease_condition(p, L, K, eps, hi, L_free, o).sol.holds) return hi;
  for (int it = 0; it < 14; ++it) {
    const double mid = std::sqrt(lo * hi);
    if (decrease_condition(p, L, K, eps, mid, L_free, o).sol.holds)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

}  // namespace

SynthesisResult synthesize(const GainProblem& problem, const SynthesisOptions& o) {
  check_dimensions(problem);
  SynthesisResult r;
  r.paper_rho_M = problem.rho_M;
  if (problem.B.cols() != 1 || problem.A.rows() != 2)
    throw std::invalid_argument("synthesize: the K search is written for the 2-state, 1-input train model");
  const double k1max = o.accel_max / o.position_ref, k2max = o.accel_max / o.velocity_ref;
  std::vector<Mat> candidates;
  const int g = std::max(2, o.grid);
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      const double k1 = k1max * std::pow(10.0, -3.0 * (g - 1 - i) / (g - 1));
      const double k2 = k2max * std::pow(10.0, -1.5 * (g - 1 - j) / (g - 1));
      if (k1 * o.position_ref + k2 * o.velocity_ref > o.accel_max * (1 + 1e-12)) continue;
      Mat K(1, 2);
      K << k1, k2;
      candidates.push_back(K);
    }

  double eps = problem.epsilon;
  Mat bestK;
  double best_rho = 0.0;
  const Mat noL = Mat::Zero(2, problem.C.rows());
  for (; eps >= o.min_epsilon; eps *= 0.5) {
    for (const Mat& K : candidates) {
      ++r.candidates_tried;
      const double rho = max_rho(problem, noL, K, eps, true, o);
      if (rho > best_rho) {
        best_rho = rho;
        bestK = K;
      }
    }
    if (best_rho > 0.0) break;
  }
  if (best_rho <= 0.0) {
    r.message = "no K in the capped family certifies (29) for any rho_M >= 1e-6 and epsilon >= " + fmt(o.min_epsilon);
    return r;
  }
  // Gains at ϱ_c = safety · ϱ*(K).
  const double rho_c = o.rho_safety * best_rho;
  const BuiltSolution withL = decrease_condition(problem, noL, bestK, eps, rho_c, true, o);
  r.K = bestK;
  r.L = withL.L;
  r.peak_accel_bound = std::abs(bestK(0, 0)) * o.position_ref + std::abs(bestK(0, 1)) * o.velocity_ref;
  r.max_certified_rho_M = max_rho(problem, r.L, r.K, eps, false, o);

  // Joint (29)+(30) certificate with L, K fixed; weights (X's, ρ's) free; Λ raised if needed.
  Build b;
  const Vec lam = laplacian_eigenvalues(problem);
  b.modes29 = modes_ends(lam);
  b.modes30 = modes_ends(lam);
  b.with30 = true;
  b.eps = eps;
  b.rho_M = rho_c;
  b.free_weights = true;
  b.p_lo = 1.0;
  b.p_hi = 1e4;
  b.w_min = o.weight_min;
  b.w_max = o.weight_max;
  BuiltSolution joint;
  double Lambda = problem.Lambda;
  for (; Lambda <= 1e3; Lambda *= 2.0) {
    b.Lambda = Lambda;
    joint = build_and_solve(problem, r.L, r.K, b);
    if (joint.sol.holds) break;
  }
  r.certified = joint.weights;
  r.certified.epsilon = eps;
  r.certified.rho_M = rho_c;
  r.certified.Lambda = Lambda;
  r.verification = verify(r.certified, r.L, r.K);
  r.feasible = joint.sol.holds && r.verification.gains_accepted;
  std::ostringstream msg;
  msg << (r.feasible ? "certified" : "NOT certified") << ": epsilon = " << fmt(eps) << ", rho_M = " << fmt(rho_c)
      << " (max certifiable with these gains " << fmt(r.max_certified_rho_M) << ", paper uses " << fmt(problem.rho_M)
      << "), Lambda = " << fmt(Lambda);
  r.message = msg.str();
  return r;
}

std::string SynthesisResult::to_text() const {
  std::ostringstream o;
  o << "synthesize: " << message << "\n";
  if (K.size() > 0) {
    o << "  K = " << fmt_mat(K) << "   (u = -K*xhat; demanded |K*xi| <= " << fmt(peak_accel_bound) << " m/s^2 in the reference box)\n";
    o << "  L = " << fmt_mat(L) << "   (correction + L*C*(theta_mem - theta_hat))\n";
    o << "  certified scalars: eps = " << fmt(certified.epsilon) << ", rho_M = " << fmt(certified.rho_M)
      << ", Lambda = " << fmt(certified.Lambda) << ", X1 = " << fmt(certified.X1) << ", X2 = " << fmt(certified.X2)
      << ", H1 = " << fmt(certified.H1) << ", H2 = " << fmt(certified.H2) << ", rho1 = " << fmt(certified.rho1)
      << ", rho2 = " << fmt(certified.rho2) << "\n";
    o << "  largest certified rho_M for these gains: " << fmt(max_certified_rho_M) << " (paper: " << fmt(paper_rho_M) << ")\n";
    o << "  K candidates tried: " << candidates_tried << "\n";
    o << verification.to_text();
  }
  return o.str();
}

}  // namespace railcosim::synthesis
