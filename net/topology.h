#pragma once
// The communication topology of section 2.1: who listens to whom. listens(i, j) == true means
// follower i receives what train j sends (a_ij = 1; j == 0 is the leader, a_i0). The RBC relays a
// train's messages to exactly its listeners.
//
// Stored sparse, as two adjacency lists in compressed (CSR) form: the sources of every follower
// and the listeners of every node, each sorted by node id. Memory and construction are O(N + E)
// (E = number of pairs i listens to j); no per-train or set-up query touches N*N entries.
// Edge index: the edges j -> i are numbered 0..E-1 in listener order (by j, then i);
// listener_edges_begin(j) + k is the edge to listeners(j)[k]. Networks index per-edge state by it.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "net/message.h"

namespace railcosim::net {

class Topology {
 public:
  // `to` listens to `from` (a_{to,from} = 1): to in 1..N, from in 0..N, to != from.
  struct Edge {
    NodeId from = 0;
    NodeId to = 0;
  };

  Topology() = default;
  Topology(const Topology&) = default;
  Topology& operator=(const Topology&) = default;
  // A moved-from Topology is left valid (no followers after move construction), as the dense
  // matrix used to be, so followers() never underflows.
  Topology(Topology&& other) noexcept;
  Topology& operator=(Topology&& other) noexcept;
  // followers N; adjacency[i-1][j] for i in 1..N, j in 0..N (column 0 is the leader). Dense rows,
  // as written in a scenario's YAML; O(N^2) to read by nature, stored sparse.
  explicit Topology(std::vector<std::vector<int>> adjacency);
  // followers N and the list of pairs; any order. Throws std::invalid_argument for a node out of
  // range, a self-loop, an edge into the leader or a repeated edge.
  Topology(std::size_t followers, const std::vector<Edge>& edges);
  // The paper's section 4 example: train 1 hears the leader; followers form the path 1-2-3
  // (both directions). Generalised to N followers.
  static Topology chain(std::size_t followers);
  // Every follower hears the leader and no one else.
  static Topology star(std::size_t followers);

  std::size_t followers() const { return source_begin_.size() - 1; }
  std::size_t nodes() const { return followers() + 1; }  // leader + followers
  std::size_t edges() const { return sources_.size(); }
  // O(log deg(i)).
  bool listens(NodeId i, NodeId j) const;

  // Stored lists (no copy): nodes that `follower` hears (its neighbours N_i, and 0 first if
  // a_i0 = 1), and followers that receive what `node` sends; both ascending.
  std::span<const NodeId> sources(NodeId follower) const;
  std::span<const NodeId> listeners(NodeId node) const;
  // Copies of the lists above, for callers that keep a vector.
  std::vector<NodeId> listeners_of(NodeId node) const;
  std::vector<NodeId> sources_of(NodeId follower) const;

  // Edge indices (see the top): listeners(j)[k] is edge listener_edges_begin(j) + k.
  std::size_t listener_edges_begin(NodeId node) const { return listener_begin_[node]; }
  // The index of edge from -> to, nullopt if `to` does not listen to `from`. O(log deg(from)).
  std::optional<std::size_t> edge_index(NodeId from, NodeId to) const;

  // The diagonal entry of L̄ = L + diag(a_i0) for `follower`: its number of sources, the leader
  // included. O(1).
  double leader_degree(NodeId follower) const;
  // Relays between the leader and every node, indexed by NodeId (entry 0 is 0; 1 for a_i0 = 1);
  // followers() for a follower the leader cannot reach. One breadth-first search, O(N + E).
  std::vector<int> hops_from_leader() const;
  // L̄ = L + diag(a_i0) as a row-major N*N vector. O(N^2) time and memory: for the LMI gain
  // synthesis and tests on small fleets only; per-train code uses leader_degree() and sources().
  std::vector<double> leader_laplacian() const;
  // Empty when every follower is reachable from the leader; otherwise names the unreachable ones.
  // O(N + E).
  std::string unreachable_followers() const;

 private:
  // Builds the listener lists from the source lists (which must be ascending per follower).
  void index_listeners();
  // Hop counts from the leader by one breadth-first search; -1 where unreachable.
  std::vector<int> distances() const;

  // sources_[source_begin_[i-1] .. source_begin_[i]) are the sources of follower i.
  std::vector<std::size_t> source_begin_ = {0};
  std::vector<NodeId> sources_;
  // listeners_[listener_begin_[j] .. listener_begin_[j+1]) are the listeners of node j.
  std::vector<std::size_t> listener_begin_ = {0, 0};
  std::vector<NodeId> listeners_;
};

}  // namespace railcosim::net
