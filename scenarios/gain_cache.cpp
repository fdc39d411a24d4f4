#include "scenarios/gain_cache.h"

#include <cstring>

namespace railcosim::scenarios {
namespace {

void append(std::string& key, double v) {
  char bytes[sizeof v];
  std::memcpy(bytes, &v, sizeof v);
  key.append(bytes, sizeof v);
}

void append(std::string& key, const Eigen::MatrixXd& m) {
  append(key, static_cast<double>(m.rows()));
  append(key, static_cast<double>(m.cols()));
  for (Eigen::Index i = 0; i < m.size(); ++i) append(key, m.data()[i]);
}

}  // namespace

std::string gain_problem_key(const synthesis::GainProblem& p) {
  std::string key;
  for (const Eigen::MatrixXd* m : {&p.A, &p.B, &p.C, &p.D, &p.E, &p.F, &p.laplacian}) append(key, *m);
  append(key, Eigen::MatrixXd(p.gust_frequencies));
  for (double v : {p.X1, p.X2, p.H1, p.H2, p.epsilon, p.phi, p.rho_M, p.Lambda, p.sigma, p.rho1, p.rho2, p.vartheta}) {
    append(key, v);
  }
  return key;
}

std::string gain_design_key(const synthesis::GainProblem& p, const synthesis::SynthesisOptions& o) {
  std::string key = gain_problem_key(p);
  append(key, o.accel_max ? 1.0 : 0.0);
  append(key, o.accel_max.value_or(0.0));
  for (double v : {o.position_ref, o.velocity_ref, o.pole_max, o.observer_gain_max, o.min_epsilon, o.rho_safety,
                   o.weight_min, o.weight_max, o.Lambda_max}) {
    append(key, v);
  }
  append(key, static_cast<double>(o.grid));
  append(key, static_cast<double>(o.refinements));
  return key;
}

std::string gain_check_key(const synthesis::GainProblem& p, const Eigen::MatrixXd& L, const Eigen::MatrixXd& K) {
  std::string key = gain_problem_key(p);
  append(key, L);
  append(key, K);
  return key;
}

template <class T, class Compute>
std::shared_ptr<const T> GainCache::get(Memo<T>& memo, const std::string& key, const Compute& compute) {
  std::promise<std::shared_ptr<const T>> promise;
  std::shared_future<std::shared_ptr<const T>> entry;
  {
    std::lock_guard lock(mutex_);
    auto it = memo.entries.find(key);
    if (it != memo.entries.end()) {
      entry = it->second;
    } else {
      memo.entries.emplace(key, promise.get_future().share());
      ++memo.computed;
    }
  }
  if (entry.valid()) return entry.get();  // computed or being computed by another caller
  try {
    auto result = std::make_shared<const T>(compute());
    promise.set_value(result);
    return result;
  } catch (...) {
    promise.set_exception(std::current_exception());
    std::lock_guard lock(mutex_);
    memo.entries.erase(key);  // the next caller tries again
    throw;
  }
}

std::shared_ptr<const synthesis::SynthesisResult> GainCache::synthesize(const synthesis::GainProblem& problem,
                                                                        const synthesis::SynthesisOptions& options) {
  return get(syntheses_, gain_design_key(problem, options), [&] { return synthesis::synthesize(problem, options); });
}

std::size_t GainCache::solved() const {
  std::lock_guard lock(mutex_);
  return syntheses_.computed;
}

std::shared_ptr<const synthesis::VerifyResult> GainCache::verify(const synthesis::GainProblem& problem,
                                                                 const Eigen::MatrixXd& L, const Eigen::MatrixXd& K) {
  return get(verifications_, gain_check_key(problem, L, K), [&] { return synthesis::verify(problem, L, K); });
}

std::size_t GainCache::verified() const {
  std::lock_guard lock(mutex_);
  return verifications_.computed;
}

}  // namespace railcosim::scenarios
