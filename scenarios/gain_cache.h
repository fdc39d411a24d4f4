#pragma once
// Gain synthesis results shared between the runs of a campaign. Synthesis (CSDP, behind a
// process-wide lock: synthesis/csdp_solver.h) costs far more than a short run, and most runs of a
// campaign pose the same gain problem: the cache solves each distinct GainProblem once, the first
// caller computing it while others asking for the same problem wait, and different problems
// never wait on each other except at the CSDP lock. Thread-safe; a value, not a global.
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
  // The synthesis of `problem`. If it throws, every waiter gets the exception and the next call
  // tries again.
  std::shared_ptr<const synthesis::SynthesisResult> synthesize(const synthesis::GainProblem& problem);
  // Distinct problems solved so far (successfully or not).
  std::size_t solved() const;

 private:
  using Entry = std::shared_future<std::shared_ptr<const synthesis::SynthesisResult>>;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  std::size_t solved_ = 0;
};

// Every number of the problem, bit for bit: two problems share a key exactly when synthesis
// would get the same input.
std::string gain_problem_key(const synthesis::GainProblem& problem);

}  // namespace railcosim::scenarios
