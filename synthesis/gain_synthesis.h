// Observer / controller gain synthesis and verification for the paper's consensus scheme
// (Theorem 1, conditions (27)–(31); Theorem 2, LMIs (51)–(52)).
//
// Sign conventions (shared with the train agents; do not change):
//   controller       u = −K x̂ (− F d̂)           -> A − BK must be Hurwitz
//   state observer   … + L C (θ_mem − θ̂)         -> stacked error e_x evolves with I⊗A − L̄⊗LC,
//                                                   i.e. A − λ L C for every eigenvalue λ of L̄.
// All functions are pure (no global state besides the documented CSDP lock in csdp_solver.cpp).
#pragma once

#include "synthesis/csdp_solver.h"

#include <Eigen/Dense>

#include <complex>
#include <string>
#include <vector>

namespace railcosim::synthesis {

// Data of Theorems 1 and 2. Dimensions: A n×n, B n×p, C q×n, D n×r, E r×n, F p×r, L̄ N×N.
struct GainProblem {
  Eigen::MatrixXd A, B, C, D, E, F;
  Eigen::MatrixXd laplacian;         // L̄ = L + diag(a_i0); must be symmetric here (see docs)
  Eigen::VectorXd gust_frequencies;  // χ_i per follower (disturbance-observer check); may be empty
  // Young / Lyapunov scalars of Theorems 1–2 (names as in the paper).
  double X1 = 1.0, X2 = 21.0, H1 = 10.0, H2 = 1.65;
  double epsilon = 0.25;   // ε, decay rate of V in the attack-free case
  double phi = 0.001;      // φ of Lemma 3 / LMI (52)
  double rho_M = 0.3;      // ϱ_M, upper bound of the adaptive trigger threshold
  double Lambda = 5.0;     // Λ, growth bound of V under attack
  double sigma = 0.005;    // σ in (31)
  double rho1 = 1.0, rho2 = 1.0;  // ρ1, ρ2 of (30): NOT given in the paper (our default 1, 1)
  double vartheta = 0.04;  // ϑ, retry period under attack (14)
};

// The section-4 example with the paper's printed scalars (λ's are recomputed from L̄).
GainProblem paper_example();
// The gains printed in section 4: L = [−1.2269; 0.2324], K = [−864.8314  −767.2462].
Eigen::MatrixXd paper_printed_L();
Eigen::MatrixXd paper_printed_K();

// Eigenvalues of the symmetric L̄, ascending (0.19806, 1.55496, 3.24698 for the example).
Eigen::VectorXd laplacian_eigenvalues(const GainProblem& problem);

// One checked condition. `margin` > 0 means it holds: for an LMI "M ≺ 0" it is −λmax(M) at the
// certificate found (re-computed with Eigen, not CSDP's own number); for scalar conditions it is
// the slack of the inequality.
struct ConditionReport {
  std::string name;    // e.g. "(29) per mode"
  bool holds = false;
  double margin = 0.0;
  std::string detail;
};

struct EigenCheck {
  std::string name;  // e.g. "A - BK"
  std::vector<std::complex<double>> eigenvalues;
  double max_real = 0.0;
  bool hurwitz = false;
  bool required = true;  // false: reported for information (e.g. the open-loop predictor)
};

struct Theorem2Result {
  bool feasible = false;
  double margin = 0.0;      // t* of  max t: (51) ⪯ −tI, (52) ⪯ −tI  (bounded variables)
  SdpStatus status = SdpStatus::InvalidProblem;
  std::string solver_message;
  // Structural obstruction: A(:,1) = 0 and B(1,:) = 0  =>  Γ̆₂(1,1) = X₂ϱ_Mλmax²(CᵀC)₁₁ + ε p₁₁.
  bool structural_obstruction = false;
  double gamma2_11_lower_bound = 0.0;  // X₂ϱ_Mλmax²(CᵀC)₁₁ (ε p₁₁ > 0 is added for any P₂ ≻ 0)
  double gamma2_11_at_solution = 0.0;  // Γ̆₂(1,1) evaluated at the solver's (P₂, Z)
  std::string reason;
  Eigen::MatrixXd L, K;  // only when feasible: L = P₁⁻¹Qᵀ, K = M⁻¹Z
  [[nodiscard]] std::string to_text() const;
};

// LMIs (51)–(52) exactly as printed, solved with CSDP.
Theorem2Result theorem2(const GainProblem& problem);

struct VerifyResult {
  Eigen::VectorXd laplacian_eigenvalues;
  // Data-only conditions (independent of L, K): (27), (28), (31), disturbance-error dynamics.
  std::vector<ConditionReport> data_conditions;
  // Gain conditions: (29) and (30) as printed and corrected, and the joint certificate.
  std::vector<ConditionReport> gain_conditions;
  std::vector<EigenCheck> eigen_checks;
  Eigen::MatrixXd P1, P2;  // joint certificate of the corrected (29)+(30), if found
  bool gains_accepted = false;         // corrected (29)+(30) jointly hold and all required checks Hurwitz
  bool data_conditions_hold = false;   // (27), (28), (31)
  std::string summary;
  [[nodiscard]] std::string to_text() const;
};

// Check given gains against Theorem 1. For fixed L, K conditions (29)/(30) are LMIs in P1, P2;
// they are solved maximising the margin, then re-checked with Eigen.
VerifyResult verify(const GainProblem& problem, const Eigen::MatrixXd& L, const Eigen::MatrixXd& K);

struct SynthesisOptions {
  // Physical cap on K: the demanded acceleration |K ξ| for |Δs| ≤ position_ref and
  // |Δv| ≤ velocity_ref must not exceed accel_max (a real high-speed train manages ~1 m/s²).
  double accel_max = 1.0;       // m/s²
  double velocity_ref = 5.0;    // m/s
  double position_ref = 20.0;   // m
  int grid = 7;                 // K candidates per axis (log-spaced inside the cap)
  double min_epsilon = 0.005;   // ε is halved from problem.epsilon down to this if needed
  double rho_safety = 0.5;      // the certified problem uses ϱ_M = rho_safety · ϱ_M*(K)
  double weight_min = 1e-3, weight_max = 1e5;  // bounds of the free Young weights
};

struct SynthesisResult {
  bool feasible = false;
  Eigen::MatrixXd L, K;
  GainProblem certified;        // the scalars under which (L, K) are certified (ε, ϱ_M, X's, ρ's, Λ)
  double max_certified_rho_M = 0.0;  // bisection on ϱ_M with these L, K (Young weights free)
  double paper_rho_M = 0.0;          // the input problem's ϱ_M, for comparison
  double peak_accel_bound = 0.0;     // |k1|·position_ref + |k2|·velocity_ref
  int candidates_tried = 0;
  VerifyResult verification;    // verify(certified, L, K) — must accept for feasible == true
  std::string message;
  [[nodiscard]] std::string to_text() const;
};

// Corrected synthesis (derivation in docs/model.md §3): search K on a capped log grid; for
// each K the corrected condition (29) (observer block at λmin and λmax, trigger term with λ²)
// is an LMI in P1, P2, Q = P1·L and the Young weights; pick the K with the largest certifiable
// ϱ_M, recover L = P1⁻¹Q, then certify (29)+(30) jointly and re-verify with Eigen.
SynthesisResult synthesize(const GainProblem& problem, const SynthesisOptions& options = {});

}  // namespace railcosim::synthesis
