#pragma once
// AMETS — the memory-based adaptive event-triggered scheme of section 3.2 (eqs. 10-14).
//
// For follower i with the local neighbourhood error θ_i (eq. 10) and the memory of its last m
// stored samples θ_i(t_k), θ_i(t_{k-1}), ..., θ_i(t_{k-m+1}) (newest first):
//   e_q(t)  = θ_i(t_{k-q+1}) - θ_i(t)                                      (11)
//   h_i(t)  = (Σ ω_q e_q)ᵀ Θ (Σ ω_q e_q) - ϱ_i(t) θ_iᵀ Θ θ_i,   Θ = CᵀC     (12)
//   ϱ_i(t)  = ϱ_i tanh(γ‖θ_i‖²) + ϱ_M (1 - tanh(γ‖θ_i‖²))  ∈ [ϱ_i, ϱ_M]   (13)
//   t_{k+1} = first grid instant with h_i > 0 while β_i = 0;  t_k + ϑ while β_i = 1   (14)
// Since Σ ω_q = 1, Σ ω_q e_q = θ_mem - θ_i(t) with θ_mem = Σ ω_q θ_i(t_{k-q+1}).
// h_i is evaluated on a sampling grid of period h (the paper does not give h): the grid is the
// minimum inter-event time, so Zeno behaviour is excluded by construction.
//
// The memory starts full: at t = 0 the first sample is always taken and copied into all m
// slots (the paper does not say how the memory is initialised). While β_i = 1 the memory is
// frozen at the last successful trigger t_s (eqs. 15 and 18): periodic attempts are broadcast
// but not stored.
#include <array>
#include <cstdint>
#include <vector>

namespace railcosim::trains {

using Vec2 = std::array<double, 2>;

enum class ThresholdLaw {
  adaptive,  // eq. (13)
  fixed,     // Table 2: ϱ_i(t) = fixed_threshold (paper: (ϱ_i + ϱ_M)/2)
};
const char* to_string(ThresholdLaw law);

struct AmetsParams {
  std::vector<double> weights = {0.85, 0.10, 0.05};  // ω_1..ω_m (paper section 4), Σ = 1
  double rho_min = 0.05;  // ϱ_i
  double rho_max = 0.3;   // ϱ_M
  double gamma = 0.1;     // γ
  ThresholdLaw law = ThresholdLaw::adaptive;
  double fixed_threshold = 0.175;  // used by ThresholdLaw::fixed; paper: (0.05 + 0.3)/2
  Vec2 c = {1.0, 1.0};             // C, Θ = CᵀC (paper section 4: C = [1 1])

  std::size_t memory() const { return weights.size(); }
  // Throws std::invalid_argument naming the parameter (weights must be positive and sum to 1
  // within 1e-9; 0 < ϱ_i <= ϱ_M <= 1; γ > 0; 0 < fixed_threshold <= 1).
  void validate() const;
};

// ϱ_i(t) of eq. (13) for the given θ (or the fixed threshold).
double trigger_threshold(const AmetsParams& params, const Vec2& theta);
// The adaptive law of eq. (13) itself, in trigger_threshold's order of operations.
double adaptive_threshold(double rho_min, double rho_max, double gamma, const Vec2& theta);
// A lower bound of the adaptive law's ϱ_i(t) as trigger_threshold computes it, below it by a
// relative margin of at least 9e-14, found without its tanh (0 <= tanh x <= min(x, 1) for x >= 0,
// and libm's tanh is within a few ulp). 0 when there is no positive bound.
double adaptive_threshold_lower_bound(double rho_min, double rho_max, double gamma, const Vec2& theta);

// The trigger memory of one follower: what changes during a run.
class TriggerMemory {
 public:
  explicit TriggerMemory(std::size_t m = 1) : slots_(m, Vec2{0.0, 0.0}) {}
  // Stores θ as the newest sample (the oldest one is dropped). The first store fills all slots.
  void store(const Vec2& theta);
  bool empty() const { return stored_ == 0; }
  std::uint64_t stored() const { return stored_; }
  // θ_mem = Σ ω_q θ(t_{k-q+1}); weights.size() must equal the memory size.
  Vec2 weighted(const std::vector<double>& weights) const;
  const Vec2& newest() const { return slots_[head_]; }
  // Sample q (0 = newest).
  const Vec2& sample(std::size_t q) const { return slots_[(head_ + q) % slots_.size()]; }
  std::size_t size() const { return slots_.size(); }
  // The same history in a memory of m slots (a change of the weights during a run): the newest
  // min(m, size()) samples are kept; a larger memory repeats the oldest kept sample, as the first
  // store() fills every slot.
  TriggerMemory resized(std::size_t m) const;

 private:
  std::vector<Vec2> slots_;
  std::size_t head_ = 0;
  std::uint64_t stored_ = 0;
};

struct TriggerEvaluation {
  double h = 0.0;          // h_i(t) of eq. (12)
  double threshold = 0.0;  // ϱ_i(t)
  bool fire = false;       // h_i > 0
  // evaluate_trigger_quiet_first only: the trigger is certainly quiet, and h and the threshold
  // were not computed (0).
  bool deferred = false;
};

// Evaluates eq. (12) against the memory.
TriggerEvaluation evaluate_trigger(const AmetsParams& params, const TriggerMemory& memory,
                                   const Vec2& theta);
// The same, but when (C e)² <= ϱ_lo (C θ)² with ϱ_lo = adaptive_threshold_lower_bound, the
// trigger is quiet whatever ϱ_i(t) is, and nothing more is computed (deferred). The margin of
// ϱ_lo (>= 9e-14 relative) is far beyond the rounding of (12)'s three products (a few 1e-16),
// so evaluate_trigger would find h_i <= 0 too: the decision is the same, bit for bit. Otherwise
// it is evaluate_trigger. Both as written: the build turns off FMA contraction
// (-ffp-contract=off, CMakeLists.txt), which would evaluate one product of (12) differently here
// and there.
TriggerEvaluation evaluate_trigger_quiet_first(const AmetsParams& params, const TriggerMemory& memory,
                                               const Vec2& theta);
// Both with θ_mem = memory.weighted(params.weights) already known (an agent keeps it: it changes
// only when the memory or the weights do).
TriggerEvaluation evaluate_trigger(const AmetsParams& params, const Vec2& theta_mem, const Vec2& theta);
TriggerEvaluation evaluate_trigger_quiet_first(const AmetsParams& params, const Vec2& theta_mem,
                                               const Vec2& theta);

}  // namespace railcosim::trains
