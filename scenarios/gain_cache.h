#pragma once
// Gain synthesis and verification results shared between the runs of a campaign. Synthesis (CSDP,
// behind a process-wide lock: synthesis/csdp_solver.h) costs far more than a short run, and the
// Theorem 1 check a run record carries (synthesis::verify, ~50 ms) more than many; most runs of a
// campaign pose the same gain problem with the same gains: the cache computes each distinct
// GainProblem (and each distinct problem with its L, K) once, the first caller computing it while
// others asking for the same wait, and different ones never wait on each other except at the
// CSDP lock. Thread-safe; a value, not a global.
#include <cstddef>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "synthesis/gain_synthesis.h"

namespace railcosim::scenarios {

class GainCache {
 public:
  // The synthesis of `problem` within the bounds of `options`. If it throws, every waiter gets the
  // exception and the next call tries again.
  std::shared_ptr<const synthesis::SynthesisResult> synthesize(const synthesis::GainProblem& problem,
                                                               const synthesis::SynthesisOptions& options = {});
  // Distinct problems solved so far (successfully or not).
  std::size_t solved() const;
  // synthesis::verify(problem, L, K), with the same sharing and the same rule for exceptions.
  std::shared_ptr<const synthesis::VerifyResult> verify(const synthesis::GainProblem& problem, const Eigen::MatrixXd& L,
                                                        const Eigen::MatrixXd& K);
  // Distinct (problem, L, K) verified so far (successfully or not).
  std::size_t verified() const;

 private:
  template <class T>
  struct Memo {
    std::map<std::string, std::shared_future<std::shared_ptr<const T>>> entries;
    std::size_t computed = 0;
  };
  // The value of `key` in `memo`, computing it with `compute` if no caller has.
  template <class T, class Compute>
  std::shared_ptr<const T> get(Memo<T>& memo, const std::string& key, const Compute& compute);

  mutable std::mutex mutex_;
  Memo<synthesis::SynthesisResult> syntheses_;
  Memo<synthesis::VerifyResult> verifications_;
};

// Every number of the problem, bit for bit: two problems share a key exactly when synthesis
// would get the same input.
std::string gain_problem_key(const synthesis::GainProblem& problem);
// The same for a problem and the bounds of its design search (what synthesize depends on).
std::string gain_design_key(const synthesis::GainProblem& problem, const synthesis::SynthesisOptions& options);
// The same for a problem with given gains (what verify depends on).
std::string gain_check_key(const synthesis::GainProblem& problem, const Eigen::MatrixXd& L, const Eigen::MatrixXd& K);

}  // namespace railcosim::scenarios
