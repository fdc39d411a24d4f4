#pragma once
// ϱ_i(t) of eq. (13) at a follower's last AMETS evaluation, computed when first read. At most
// sampling instants nothing reads it: the trigger is shown quiet without it
// (evaluate_trigger_quiet_first, amets.h), and only the time series (at its record period) and
// the events of sent samples print it. Its tanh was a tenth of the paper case's simulation time.
// The value, once computed, is bit for bit what trigger_threshold gives for the same θ_i and
// parameters, whenever it is read. value() caches what it computes: like the agent that holds it,
// not to be read from two threads at once.
#include "trains/amets.h"

namespace railcosim::trains {

class LazyThreshold {
 public:
  // The value itself (computed at the evaluation).
  void set(double value) {
    value_ = value;
    pending_ = false;
  }
  // ϱ_i for θ under `params`' law, to be computed on first read (the parameters are copied: they
  // may change before then).
  void defer(const AmetsParams& params, const Vec2& theta) {
    if (params.law == ThresholdLaw::fixed) return set(params.fixed_threshold);
    rho_min_ = params.rho_min;
    rho_max_ = params.rho_max;
    gamma_ = params.gamma;
    theta_ = theta;
    pending_ = true;
  }
  double value() const {
    if (pending_) {
      value_ = adaptive_threshold(rho_min_, rho_max_, gamma_, theta_);
      pending_ = false;
    }
    return value_;
  }

 private:
  mutable double value_ = 0.0;
  mutable bool pending_ = false;
  double rho_min_ = 0.0, rho_max_ = 0.0, gamma_ = 0.0;
  Vec2 theta_{0.0, 0.0};
};

}  // namespace railcosim::trains
