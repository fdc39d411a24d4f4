#pragma once
// Golden runs shared between the attacked runs that need them (every Monte-Carlo sample and
// attack variant of a point and seed has the same golden run). The first caller computes a golden
// run while others asking for the same id wait; at most `capacity` finished ones are kept, the
// least recently used dropped first (a dropped one is recomputed if asked again: a golden run is a
// deterministic function of its id, so this changes no result, only time). A campaign starts the
// runs sharing a golden run together (golden_order.h), so that a few suffice. Thread-safe.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "campaigns/campaign_results.h"
#include "campaigns/outcome.h"
#include "campaigns/trace.h"
#include "outputs/run_record.h"

namespace railcosim::campaigns {

struct GoldenRun {
  GoldenRow row;
  GoldenFacts facts;
  Trace trace;
  // The golden run's record: an attack-free point is its own golden run and reuses it.
  std::optional<outputs::RunRecord> record;
};

class GoldenCache {
 public:
  explicit GoldenCache(std::size_t capacity) : capacity_(capacity) {}
  // The golden run `id`, computed by `compute` if no one has it. compute must not throw (a
  // failed golden run is a GoldenRun whose row says so).
  std::shared_ptr<const GoldenRun> get(const std::string& id, const std::function<GoldenRun()>& compute);
  // Golden runs computed so far (recomputations after eviction included).
  std::uint64_t computed() const;

 private:
  using Future = std::shared_future<std::shared_ptr<const GoldenRun>>;
  struct Entry {
    Future future;
    std::list<std::string>::iterator use;
  };
  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::map<std::string, Entry> entries_;
  std::list<std::string> uses_;  // most recent first
  std::uint64_t computed_ = 0;
};

}  // namespace railcosim::campaigns
