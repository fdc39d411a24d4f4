#include "campaigns/golden_order.h"

#include <algorithm>
#include <exception>
#include <string>
#include <unordered_map>
#include <utility>

#include "scenarios/yaml_emitter.h"

namespace railcosim::campaigns {

std::vector<std::vector<std::size_t>> golden_groups(const CampaignContext& context,
                                                    const std::vector<const PlannedRun*>& runs) {
  std::vector<std::vector<std::size_t>> groups;
  std::unordered_map<std::string, std::size_t> group_of;  // golden id -> its group
  std::optional<std::pair<std::uint32_t, std::uint32_t>> made;  // the (point, sample) of `yaml`
  std::optional<std::string> yaml;                               // none: the assignments do not apply
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PlannedRun& run = *runs[i];
    if (made != std::make_pair(run.point, run.sample)) {
      made = std::make_pair(run.point, run.sample);
      try {
        yaml = scenarios::emit_yaml(golden_tree_of(context, run));
      } catch (const std::exception&) {
        yaml.reset();
      }
    }
    if (!yaml) {
      groups.push_back({i});
      continue;
    }
    const auto [it, added] = group_of.try_emplace(golden_id(*yaml, run.seed), groups.size());
    if (added) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return groups;
}

std::vector<std::size_t> interleaved(const std::vector<std::vector<std::size_t>>& groups, std::size_t window) {
  window = std::max<std::size_t>(window, 1);
  std::vector<std::size_t> order;
  for (std::size_t first = 0; first < groups.size(); first += window) {
    const std::size_t last = std::min(groups.size(), first + window);
    for (std::size_t k = 0, left = 1; left > 0; ++k) {
      left = 0;
      for (std::size_t g = first; g < last; ++g) {
        if (k < groups[g].size()) order.push_back(groups[g][k]);
        left += k + 1 < groups[g].size();
      }
    }
  }
  return order;
}

GoldenDispatcher::GoldenDispatcher(std::vector<std::vector<std::size_t>> groups)
    : groups_(std::move(groups)), handed_(groups_.size(), 0) {}

std::optional<std::size_t> GoldenDispatcher::next(int worker) {
  auto left = [&](std::size_t g) { return groups_[g].size() - handed_[g]; };
  auto hand = [&](std::size_t g) {
    current_[worker] = g;
    return groups_[g][handed_[g]++];
  };
  if (const auto it = current_.find(worker); it != current_.end() && left(it->second) > 0) return hand(it->second);
  if (fresh_ < groups_.size()) return hand(fresh_++);
  // Every group started: only those a worker is on can have runs left.
  std::optional<std::size_t> most;
  for (const auto& [w, g] : current_) {
    if (left(g) > 0 && (!most || left(g) > left(*most) || (left(g) == left(*most) && g < *most))) most = g;
  }
  if (!most) return std::nullopt;
  return hand(*most);
}

}  // namespace railcosim::campaigns
