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

std::shared_ptr<const synthesis::SynthesisResult> GainCache::synthesize(const synthesis::GainProblem& problem) {
  const std::string key = gain_problem_key(problem);
  std::promise<std::shared_ptr<const synthesis::SynthesisResult>> promise;
  Entry entry;
  {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(key);
    if (it != entries_.end()) {
      entry = it->second;
    } else {
      entries_.emplace(key, promise.get_future().share());
      ++solved_;
    }
  }
  if (entry.valid()) return entry.get();  // solved or being solved by another caller
  try {
    auto result = std::make_shared<const synthesis::SynthesisResult>(synthesis::synthesize(problem));
    promise.set_value(result);
    return result;
  } catch (...) {
    promise.set_exception(std::current_exception());
    std::lock_guard lock(mutex_);
    entries_.erase(key);  // the next caller tries again
    throw;
  }
}

std::size_t GainCache::solved() const {
  std::lock_guard lock(mutex_);
  return solved_;
}

}  // namespace railcosim::scenarios
