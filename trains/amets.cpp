#include "trains/amets.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace railcosim::trains {

const char* to_string(ThresholdLaw law) {
  switch (law) {
    case ThresholdLaw::adaptive: return "adaptive";
    case ThresholdLaw::fixed: return "fixed";
  }
  return "unknown";
}

void AmetsParams::validate() const {
  if (weights.empty()) throw std::invalid_argument("amets.weights: at least one weight (m >= 1)");
  double sum = 0.0;
  for (double w : weights) {
    if (!(w > 0.0)) throw std::invalid_argument("amets.weights: every ω_q must be > 0");
    sum += w;
  }
  if (std::abs(sum - 1.0) > 1e-9) {
    throw std::invalid_argument("amets.weights: the ω_q must sum to 1 (they sum to " +
                                std::to_string(sum) + ")");
  }
  if (!(rho_min > 0.0) || !(rho_max >= rho_min) || rho_max > 1.0) {
    throw std::invalid_argument("amets: need 0 < rho_min <= rho_max <= 1 (eq. 13)");
  }
  if (!(gamma > 0.0)) throw std::invalid_argument("amets.gamma must be > 0");
  if (law == ThresholdLaw::fixed && (!(fixed_threshold > 0.0) || fixed_threshold > 1.0)) {
    throw std::invalid_argument("amets.fixed_threshold must be in (0, 1]");
  }
}

double trigger_threshold(const AmetsParams& params, const Vec2& theta) {
  if (params.law == ThresholdLaw::fixed) return params.fixed_threshold;
  return adaptive_threshold(params.rho_min, params.rho_max, params.gamma, theta);
}

double adaptive_threshold(double rho_min, double rho_max, double gamma, const Vec2& theta) {
  const double n2 = theta[0] * theta[0] + theta[1] * theta[1];
  const double t = std::tanh(gamma * n2);
  return rho_min * t + rho_max * (1.0 - t);
}

double adaptive_threshold_lower_bound(double rho_min, double rho_max, double gamma, const Vec2& theta) {
  // t_hi >= the t adaptive_threshold computes: its x = γ‖θ‖² is this one within a few ulp, and
  // libm's tanh is within a few ulp of tanh x, which is <= x and <= 1 (std::min gives 1 for a
  // NaN x; a NaN θ then fails the caller's comparison). So ϱ = ϱ_M - (ϱ_M - ϱ_i) t >=
  // ϱ_M - (ϱ_M - ϱ_i) t_hi, and both evaluations err by a few ulp of ϱ_M at most: subtracting
  // 1e-13 ϱ_M covers them with room to spare, a relative margin of at least 9e-14 of ϱ <= ϱ_M.
  // With a subnormal ϱ_M the margin vanishes beside the roundings, which are absolute there (one
  // subnormal ulp each): no bound then (0 is always one).
  if (!(rho_max >= 0x1p-960)) return 0.0;
  const double x = gamma * (theta[0] * theta[0] + theta[1] * theta[1]);
  const double t_hi = std::min(1.0, x * (1.0 + 1e-13));
  const double lo = rho_max - (rho_max - rho_min) * t_hi - 1e-13 * rho_max;
  return lo > 0.0 ? lo : 0.0;
}

void TriggerMemory::store(const Vec2& theta) {
  if (stored_ == 0) {
    for (Vec2& s : slots_) s = theta;
    head_ = 0;
  } else {
    head_ = (head_ + slots_.size() - 1) % slots_.size();
    slots_[head_] = theta;
  }
  ++stored_;
}

TriggerMemory TriggerMemory::resized(std::size_t m) const {
  TriggerMemory out(m);
  if (stored_ == 0) return out;
  for (std::size_t q = 0; q < m; ++q) out.slots_[q] = sample(std::min(q, slots_.size() - 1));
  out.head_ = 0;
  out.stored_ = stored_;
  return out;
}

Vec2 TriggerMemory::weighted(const std::vector<double>& weights) const {
  // Evaluated at every sampling instant of every follower: the ring is walked with a wrapping
  // index rather than sample(q)'s division per sample (the same sums in the same order).
  Vec2 out{0.0, 0.0};
  const std::size_t m = slots_.size();
  std::size_t i = head_;
  for (std::size_t q = 0; q < m; ++q) {
    const Vec2& s = slots_[i];
    out[0] += weights[q] * s[0];
    out[1] += weights[q] * s[1];
    if (++i == m) i = 0;
  }
  return out;
}

namespace {

// C(θ_mem - θ) and Cθ of eq. (12).
struct ProjectedErrors {
  double ce = 0.0, ct = 0.0;
};

ProjectedErrors projected_errors(const AmetsParams& params, const Vec2& mem, const Vec2& theta) {
  return {params.c[0] * (mem[0] - theta[0]) + params.c[1] * (mem[1] - theta[1]),
          params.c[0] * theta[0] + params.c[1] * theta[1]};
}

TriggerEvaluation evaluate(const AmetsParams& params, const Vec2& theta, const ProjectedErrors& e) {
  TriggerEvaluation ev;
  ev.threshold = trigger_threshold(params, theta);
  ev.h = e.ce * e.ce - ev.threshold * e.ct * e.ct;
  ev.fire = ev.h > 0.0;
  return ev;
}

}  // namespace

TriggerEvaluation evaluate_trigger(const AmetsParams& params, const TriggerMemory& memory,
                                   const Vec2& theta) {
  return evaluate_trigger(params, memory.weighted(params.weights), theta);
}

TriggerEvaluation evaluate_trigger_quiet_first(const AmetsParams& params, const TriggerMemory& memory,
                                               const Vec2& theta) {
  return evaluate_trigger_quiet_first(params, memory.weighted(params.weights), theta);
}

TriggerEvaluation evaluate_trigger(const AmetsParams& params, const Vec2& theta_mem, const Vec2& theta) {
  return evaluate(params, theta, projected_errors(params, theta_mem, theta));
}

TriggerEvaluation evaluate_trigger_quiet_first(const AmetsParams& params, const Vec2& theta_mem,
                                               const Vec2& theta) {
  const ProjectedErrors e = projected_errors(params, theta_mem, theta);
  if (params.law == ThresholdLaw::adaptive) {
    const double lo = adaptive_threshold_lower_bound(params.rho_min, params.rho_max, params.gamma, theta);
    if (e.ce * e.ce <= lo * e.ct * e.ct) {
      TriggerEvaluation ev;
      ev.deferred = true;
      return ev;
    }
  }
  return evaluate(params, theta, e);
}

}  // namespace railcosim::trains
