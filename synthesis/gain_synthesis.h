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
#include <optional>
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

// Bounds and resolution of the design search (synthesize). K = [k1 k2] of the 2-state train.
struct SynthesisOptions {
  // Optional explicit bound on the demanded acceleration: |k1|·position_ref + |k2|·velocity_ref
  // <= accel_max, i.e. |K ξ| <= accel_max for |Δs| <= position_ref and |Δv| <= velocity_ref.
  // None (the default): only pole_max bounds K.
  std::optional<double> accel_max;  // m/s²
  double position_ref = 20.0;       // m
  double velocity_ref = 5.0;        // m/s
  // Always applied: both eigenvalues of A − BK satisfy |s| <= pole_max. Without it the search has
  // no maximum: the certifiable ϱ_M keeps growing (slowly, towards ≈ 0.015 on the paper example)
  // along k1 ≈ k2 → ∞, while the demanded acceleration grows in proportion to K. 5 /s: on the
  // paper example ϱ_M* is 0.0098 there and 0.0106 at 10 /s, for half the demanded acceleration.
  double pole_max = 5.0;  // 1/s
  // Always applied to the synthesized L: ‖L‖₂ <= observer_gain_max. Unbounded, the search returns
  // L in the tens of thousands (observer poles far beyond what a 1 ms sampling grid resolves),
  // and (30) then needs a Λ beyond any bound.
  double observer_gain_max = 50.0;
  int grid = 6;            // K candidates per axis of the coarse log grid
  int refinements = 3;     // local refinements around the best grid point (step halved each time)
  double min_epsilon = 0.005;   // ε is halved from problem.epsilon down to this if no K is feasible
  double rho_safety = 0.5;      // L is recovered at ϱ_M = rho_safety · (best certifiable ϱ_M)
  double weight_min = 1e-3, weight_max = 1e5;  // bounds of the free Young weights X1, X2, H1, H2, ρ1, ρ2
  double Lambda_max = 1e5;      // largest Λ the smallest-Λ bisection tries
  bool operator==(const SynthesisOptions&) const = default;
};

// (31): the admissible retry rate n(t0,t)/(t−t0) <= (ε−σ)/((ε+Λ)ϑ) (1/s) and the share of time
// under attack it admits, n·ϑ/(t−t0) <= (ε−σ)/(ε+Λ).
struct AttackBound {
  double retries_per_s = 0.0;
  double time_share = 0.0;  // 0..1
};
AttackBound attack_rate_bound(double epsilon, double sigma, double Lambda, double vartheta);

// What Theorem 1 (corrected, free Young weights) certifies for fixed L, K with the problem's ε,
// σ, ϑ, graph and data; the input to the (29)/(30)/(31) trade-off.
struct Certificate {
  bool certified = false;         // joint (29)+(30) at rho_M and Lambda_min, and verify accepts
  double rho_M = 0.0;             // ϱ_M of the certificate
  double max_rho_M = 0.0;         // largest ϱ_M for which (29) alone holds with these L, K
  double max_epsilon = 0.0;       // largest decay rate ε for which (29) holds at rho_M
  double Lambda_min = 0.0;        // smallest Λ for which the joint (29)+(30) holds at rho_M (bisection)
  AttackBound attack;             // (31) with Lambda_min
  GainProblem scalars;            // the problem with every scalar of the certificate (weights, Λ, ϱ_M)
  std::string message;
  [[nodiscard]] std::string to_text() const;
};

// Whether the corrected (29)+(30) (every eigenvalue of L̄, common P1, P2) hold for L, K with the
// problem's ε, ϱ_M and Λ and some Young weights in [weight_min, weight_max]; the weights found go
// into *weights (if given).
bool joint_certificate_exists(const GainProblem& problem, const Eigen::MatrixXd& L, const Eigen::MatrixXd& K,
                              const SynthesisOptions& options = {}, GainProblem* weights = nullptr);

// The certificate of L, K at rho_M = min(problem.rho_M, largest certifiable ϱ_M) with the
// problem's ε: the largest ϱ_M and ε, the smallest Λ and its (31) bound.
Certificate certify(const GainProblem& problem, const Eigen::MatrixXd& L, const Eigen::MatrixXd& K,
                    const SynthesisOptions& options = {});

// Largest ϱ_M for which the corrected (29) holds for K with L free at decay rate eps (0: none).
double max_certifiable_rho_M(const GainProblem& problem, const Eigen::MatrixXd& K, double eps,
                             const SynthesisOptions& options = {});

struct SynthesisResult {
  bool feasible = false;
  Eigen::MatrixXd L, K;
  GainProblem certified;        // the scalars under which (L, K) are certified (ε, ϱ_M, X's, ρ's, Λ)
  double best_rho_M = 0.0;           // largest certifiable ϱ_M over the K family (L free): the design limit
  double max_certified_rho_M = 0.0;  // largest ϱ_M certifiable with the chosen L, K (Young weights free)
  double paper_rho_M = 0.0;          // the input problem's ϱ_M, for comparison
  double peak_accel_bound = 0.0;     // |k1|·position_ref + |k2|·velocity_ref
  Certificate certificate;      // ϱ_M, largest ε, smallest Λ and (31) of the chosen gains
  SynthesisOptions options;     // the bounds the search used
  int candidates_tried = 0;
  VerifyResult verification;    // verify(certified, L, K) — must accept for feasible == true
  std::string message;
  // with_verification: append verification.to_text() (the full verify report).
  [[nodiscard]] std::string to_text(bool with_verification = true) const;
};

// Corrected synthesis (derivation and search in docs/model.md §3.5): search K on a log grid inside
// the bounds of `options` (then refine locally); for each K the corrected condition (29) (observer
// block at λmin and λmax, trigger term with λ²) is an LMI in P1, P2, Q = P1·L and the Young
// weights; pick the K with the largest certifiable ϱ_M at the problem's ε (halved if no K is
// feasible), recover L = P1⁻¹Q at rho_safety of it, then certify: largest ϱ_M and ε, smallest Λ
// for (30), (31) with that Λ, and re-verify with Eigen.
SynthesisResult synthesize(const GainProblem& problem, const SynthesisOptions& options = {});

}  // namespace railcosim::synthesis
