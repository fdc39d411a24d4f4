#include "campaigns/golden_cache.h"

#include <chrono>

namespace railcosim::campaigns {

std::shared_ptr<const GoldenRun> GoldenCache::get(const std::string& id, const std::function<GoldenRun()>& compute) {
  std::promise<std::shared_ptr<const GoldenRun>> promise;
  Future future;
  bool mine = false;
  {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(id);
    if (it != entries_.end()) {
      uses_.splice(uses_.begin(), uses_, it->second.use);
      future = it->second.future;
    } else {
      future = promise.get_future().share();
      uses_.push_front(id);
      entries_.emplace(id, Entry{future, uses_.begin()});
      ++computed_;
      mine = true;
      // Drop the least recently used finished entries beyond capacity (never one being computed).
      for (auto u = std::prev(uses_.end()); entries_.size() > capacity_ && u != uses_.begin();) {
        auto e = entries_.find(*u);
        auto prev = std::prev(u);
        if (e->second.future.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
          entries_.erase(e);
          uses_.erase(u);
        }
        u = prev;
      }
    }
  }
  if (mine) {
    try {
      promise.set_value(std::make_shared<const GoldenRun>(compute()));
    } catch (...) {
      promise.set_exception(std::current_exception());  // every waiter sees it, none hangs
    }
  }
  return future.get();
}

std::uint64_t GoldenCache::computed() const {
  std::lock_guard lock(mutex_);
  return computed_;
}

}  // namespace railcosim::campaigns
