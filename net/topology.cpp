#include "net/topology.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace railcosim::net {

Topology::Topology(std::vector<std::vector<int>> adjacency) {
  const std::size_t n = adjacency.size();
  source_begin_.assign(1, 0);
  source_begin_.reserve(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<int>& row = adjacency[i];
    if (row.size() != n + 1) {
      throw std::invalid_argument("topology: row " + std::to_string(i + 1) + " has " +
                                  std::to_string(row.size()) + " entries; expected " +
                                  std::to_string(n + 1) + " (leader column plus N followers)");
    }
    if (row[i + 1] != 0) {
      throw std::invalid_argument("topology: follower " + std::to_string(i + 1) +
                                  " listens to itself");
    }
    for (std::size_t j = 0; j <= n; ++j) {
      if (row[j] != 0 && row[j] != 1) throw std::invalid_argument("topology: entries must be 0 or 1");
      if (row[j] != 0) sources_.push_back(static_cast<NodeId>(j));
    }
    source_begin_.push_back(sources_.size());
  }
  index_listeners();
}

Topology::Topology(std::size_t followers, const std::vector<Edge>& edges) {
  const std::size_t nodes = followers + 1;
  for (const Edge& e : edges) {
    if (e.from >= nodes || e.to >= nodes || e.to == kLeader || e.from == e.to) {
      throw std::invalid_argument("topology: edge " + std::to_string(e.from) + " -> " +
                                  std::to_string(e.to) + " is not a pair of distinct trains with " +
                                  "a follower (1.." + std::to_string(followers) + ") listening");
    }
  }
  // Two stable counting sorts (by `from`, then by `to`) leave every follower's sources ascending.
  std::vector<std::size_t> begin(nodes + 1, 0);
  for (const Edge& e : edges) ++begin[e.from + 1];
  for (std::size_t j = 0; j < nodes; ++j) begin[j + 1] += begin[j];
  std::vector<Edge> by_from(edges.size());
  for (const Edge& e : edges) by_from[begin[e.from]++] = e;
  source_begin_.assign(nodes, 0);  // follower i's list starts at source_begin_[i - 1]
  for (const Edge& e : by_from) ++source_begin_[e.to];
  for (std::size_t i = 1; i < nodes; ++i) source_begin_[i] += source_begin_[i - 1];
  std::vector<std::size_t> next(source_begin_.begin(), source_begin_.end() - 1);
  sources_.resize(edges.size());
  for (const Edge& e : by_from) sources_[next[e.to - 1]++] = e.from;
  for (std::size_t i = 1; i < nodes; ++i) {
    const auto s = sources(static_cast<NodeId>(i));
    const auto dup = std::adjacent_find(s.begin(), s.end());
    if (dup != s.end()) {
      throw std::invalid_argument("topology: edge " + std::to_string(*dup) + " -> " +
                                  std::to_string(i) + " is listed twice");
    }
  }
  index_listeners();
}

Topology::Topology(Topology&& other) noexcept { *this = std::move(other); }

Topology& Topology::operator=(Topology&& other) noexcept {
  source_begin_.swap(other.source_begin_);
  sources_.swap(other.sources_);
  listener_begin_.swap(other.listener_begin_);
  listeners_.swap(other.listeners_);
  return *this;
}

void Topology::index_listeners() {
  const std::size_t nodes = source_begin_.size();
  listener_begin_.assign(nodes + 1, 0);
  for (NodeId j : sources_) ++listener_begin_[j + 1];
  for (std::size_t j = 0; j < nodes; ++j) listener_begin_[j + 1] += listener_begin_[j];
  std::vector<std::size_t> next(listener_begin_.begin(), listener_begin_.end() - 1);
  listeners_.resize(sources_.size());
  for (std::size_t i = 1; i < nodes; ++i) {  // ascending i: every listener list ends up sorted
    for (NodeId j : sources(static_cast<NodeId>(i))) listeners_[next[j]++] = static_cast<NodeId>(i);
  }
}

Topology Topology::chain(std::size_t followers) {
  Topology t;
  t.source_begin_.reserve(followers + 1);
  t.sources_.reserve(followers == 0 ? 0 : 2 * followers - 1);
  for (std::size_t i = 1; i <= followers; ++i) {
    t.sources_.push_back(static_cast<NodeId>(i - 1));  // the leader for i = 1
    if (i < followers) t.sources_.push_back(static_cast<NodeId>(i + 1));
    t.source_begin_.push_back(t.sources_.size());
  }
  t.index_listeners();
  return t;
}

Topology Topology::star(std::size_t followers) {
  Topology t;
  t.sources_.assign(followers, kLeader);
  t.source_begin_.resize(followers + 1);
  for (std::size_t i = 0; i <= followers; ++i) t.source_begin_[i] = i;
  t.index_listeners();
  return t;
}

bool Topology::listens(NodeId i, NodeId j) const {
  if (i < 1) return false;
  const auto s = sources(i);
  return std::binary_search(s.begin(), s.end(), j);
}

std::span<const NodeId> Topology::sources(NodeId follower) const {
  return {sources_.data() + source_begin_[follower - 1], sources_.data() + source_begin_[follower]};
}

std::span<const NodeId> Topology::listeners(NodeId node) const {
  return {listeners_.data() + listener_begin_[node], listeners_.data() + listener_begin_[node + 1]};
}

std::vector<NodeId> Topology::listeners_of(NodeId node) const {
  const auto l = listeners(node);
  return {l.begin(), l.end()};
}

std::vector<NodeId> Topology::sources_of(NodeId follower) const {
  const auto s = sources(follower);
  return {s.begin(), s.end()};
}

std::optional<std::size_t> Topology::edge_index(NodeId from, NodeId to) const {
  const auto l = listeners(from);
  const auto it = std::lower_bound(l.begin(), l.end(), to);
  if (it == l.end() || *it != to) return std::nullopt;
  return listener_begin_[from] + static_cast<std::size_t>(it - l.begin());
}

double Topology::leader_degree(NodeId follower) const {
  return static_cast<double>(source_begin_[follower] - source_begin_[follower - 1]);
}

// Breadth-first search from the leader over listener lists: hop counts, -1 where unreachable.
std::vector<int> Topology::distances() const {
  const std::size_t n = followers();
  std::vector<int> dist(n + 1, -1);
  std::vector<NodeId> queue;
  queue.reserve(n + 1);
  dist[kLeader] = 0;
  queue.push_back(kLeader);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const NodeId j = queue[head];
    for (NodeId i : listeners(j)) {
      if (dist[i] < 0) {
        dist[i] = dist[j] + 1;
        queue.push_back(i);
      }
    }
  }
  return dist;
}

std::vector<int> Topology::hops_from_leader() const {
  std::vector<int> hops = distances();
  for (int& h : hops) {
    if (h < 0) h = static_cast<int>(followers());
  }
  return hops;
}

std::vector<double> Topology::leader_laplacian() const {
  const std::size_t n = followers();
  std::vector<double> l(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto follower = static_cast<NodeId>(i + 1);
    for (NodeId j : sources(follower)) {
      if (j != kLeader) l[i * n + (j - 1)] = -1.0;
    }
    l[i * n + i] = leader_degree(follower);
  }
  return l;
}

std::string Topology::unreachable_followers() const {
  const std::vector<int> dist = distances();
  std::string out;
  for (std::size_t i = 1; i < dist.size(); ++i) {
    if (dist[i] < 0) out += (out.empty() ? "" : ", ") + std::to_string(i);
  }
  return out;
}

}  // namespace railcosim::net
