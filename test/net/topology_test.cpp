// The sparse communication topology: adjacency lists in both directions, hops, degrees, and
// agreement with a dense brute-force reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "net/topology.h"

namespace railcosim::net {
namespace {

using Ids = std::vector<NodeId>;

Ids ids(std::span<const NodeId> s) { return {s.begin(), s.end()}; }

TEST(Topology, ChainListsSourcesListenersHopsAndDegrees) {
  const Topology t = Topology::chain(4);
  EXPECT_EQ(t.followers(), 4u);
  EXPECT_EQ(t.nodes(), 5u);
  EXPECT_EQ(t.edges(), 7u);  // 0->1 and both directions of 1-2, 2-3, 3-4
  EXPECT_EQ(ids(t.sources(1)), (Ids{0, 2}));
  EXPECT_EQ(ids(t.sources(2)), (Ids{1, 3}));
  EXPECT_EQ(ids(t.sources(3)), (Ids{2, 4}));
  EXPECT_EQ(ids(t.sources(4)), (Ids{3}));
  EXPECT_EQ(ids(t.listeners(0)), (Ids{1}));
  EXPECT_EQ(ids(t.listeners(1)), (Ids{2}));
  EXPECT_EQ(ids(t.listeners(2)), (Ids{1, 3}));
  EXPECT_EQ(ids(t.listeners(3)), (Ids{2, 4}));
  EXPECT_EQ(ids(t.listeners(4)), (Ids{3}));
  EXPECT_EQ(t.sources_of(1), (Ids{0, 2}));  // the copying API says the same
  EXPECT_EQ(t.listeners_of(2), (Ids{1, 3}));
  EXPECT_EQ(t.hops_from_leader(), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(t.leader_degree(1), 2.0);
  EXPECT_EQ(t.leader_degree(2), 2.0);
  EXPECT_EQ(t.leader_degree(4), 1.0);
  EXPECT_TRUE(t.listens(1, 0));
  EXPECT_TRUE(t.listens(3, 4));
  EXPECT_FALSE(t.listens(2, 0));
  EXPECT_FALSE(t.listens(1, 3));
  EXPECT_FALSE(t.listens(0, 1));  // the leader listens to no one
  EXPECT_EQ(t.unreachable_followers(), "");
}

TEST(Topology, ChainOfOneFollowerOnlyHearsTheLeader) {
  const Topology t = Topology::chain(1);
  EXPECT_EQ(ids(t.sources(1)), (Ids{0}));
  EXPECT_EQ(ids(t.listeners(0)), (Ids{1}));
  EXPECT_TRUE(t.listeners(1).empty());
  EXPECT_EQ(t.hops_from_leader(), (std::vector<int>{0, 1}));
}

TEST(Topology, StarFollowersHearOnlyTheLeader) {
  const Topology t = Topology::star(3);
  EXPECT_EQ(t.edges(), 3u);
  for (NodeId i = 1; i <= 3; ++i) {
    EXPECT_EQ(ids(t.sources(i)), (Ids{0})) << i;
    EXPECT_TRUE(t.listeners(i).empty()) << i;
    EXPECT_EQ(t.leader_degree(i), 1.0) << i;
  }
  EXPECT_EQ(ids(t.listeners(0)), (Ids{1, 2, 3}));
  EXPECT_EQ(t.hops_from_leader(), (std::vector<int>{0, 1, 1, 1}));
}

TEST(Topology, EmptyTopologiesHaveOnlyTheLeader) {
  for (const Topology& t : {Topology(), Topology::chain(0), Topology::star(0),
                            Topology(std::vector<std::vector<int>>{})}) {
    EXPECT_EQ(t.followers(), 0u);
    EXPECT_EQ(t.edges(), 0u);
    EXPECT_TRUE(t.listeners(0).empty());
    EXPECT_EQ(t.hops_from_leader(), (std::vector<int>{0}));
    EXPECT_EQ(t.unreachable_followers(), "");
    EXPECT_TRUE(t.leader_laplacian().empty());
  }
}

TEST(Topology, MovedFromTopologyIsEmptyAndValid) {
  Topology a = Topology::chain(3);
  const Topology b = std::move(a);
  EXPECT_EQ(b.followers(), 3u);
  EXPECT_EQ(ids(b.listeners(2)), (Ids{1, 3}));
  EXPECT_EQ(a.followers(), 0u);  // NOLINT(bugprone-use-after-move): the documented state
  EXPECT_TRUE(a.listeners(0).empty());
  Topology c = Topology::star(2);
  c = b;
  EXPECT_EQ(ids(c.sources(1)), (Ids{0, 2}));
  EXPECT_EQ(b.followers(), 3u);
}

// 1 hears the leader, 2 hears 1, 3 hears 1 and 2, 4 hears 5, 5 hears 4: {4, 5} is an island.
std::vector<std::vector<int>> explicit_rows() {
  return {
      {1, 0, 0, 0, 0, 0},
      {0, 1, 0, 0, 0, 0},
      {0, 1, 1, 0, 0, 0},
      {0, 0, 0, 0, 0, 1},
      {0, 0, 0, 0, 1, 0},
  };
}

TEST(Topology, ExplicitAdjacencyListsHopsDegreesAndUnreachableFollowers) {
  const Topology t(explicit_rows());
  EXPECT_EQ(t.followers(), 5u);
  EXPECT_EQ(t.edges(), 6u);
  EXPECT_EQ(ids(t.sources(3)), (Ids{1, 2}));
  EXPECT_EQ(ids(t.listeners(1)), (Ids{2, 3}));
  EXPECT_EQ(ids(t.listeners(2)), (Ids{3}));
  EXPECT_TRUE(t.listeners(3).empty());
  EXPECT_EQ(ids(t.listeners(4)), (Ids{5}));
  EXPECT_EQ(ids(t.listeners(5)), (Ids{4}));
  EXPECT_EQ(t.leader_degree(1), 1.0);
  EXPECT_EQ(t.leader_degree(3), 2.0);
  // Unreachable followers count followers() hops, as the fleet's detector start expects.
  EXPECT_EQ(t.hops_from_leader(), (std::vector<int>{0, 1, 2, 2, 5, 5}));
  EXPECT_EQ(t.unreachable_followers(), "4, 5");
  const std::vector<double> expected = {
      1, 0, 0, 0, 0,    //
      -1, 1, 0, 0, 0,   //
      -1, -1, 2, 0, 0,  //
      0, 0, 0, 1, -1,   //
      0, 0, 0, -1, 1,
  };
  EXPECT_EQ(t.leader_laplacian(), expected);
}

TEST(Topology, EdgeListInAnyOrderEqualsTheDenseRows) {
  const Topology dense(explicit_rows());
  const Topology listed(5, {{4, 5}, {2, 3}, {5, 4}, {1, 3}, {0, 1}, {1, 2}});
  ASSERT_EQ(listed.edges(), dense.edges());
  for (NodeId n = 0; n <= 5; ++n) {
    EXPECT_EQ(ids(listed.listeners(n)), ids(dense.listeners(n))) << n;
    if (n >= 1) {
      EXPECT_EQ(ids(listed.sources(n)), ids(dense.sources(n))) << n;
    }
  }
  EXPECT_EQ(listed.hops_from_leader(), dense.hops_from_leader());
}

TEST(Topology, EdgeListRejectsBadEdges) {
  EXPECT_THROW(Topology(2, {{1, 1}}), std::invalid_argument);  // self-loop
  EXPECT_THROW(Topology(2, {{1, 0}}), std::invalid_argument);  // the leader listens to no one
  EXPECT_THROW(Topology(2, {{3, 1}}), std::invalid_argument);  // no train 3
  EXPECT_THROW(Topology(2, {{0, 3}}), std::invalid_argument);
  EXPECT_THROW(Topology(2, {{0, 1}, {2, 1}, {0, 1}}), std::invalid_argument);  // repeated
  EXPECT_NO_THROW(Topology(2, {{0, 1}, {1, 2}, {2, 1}}));
}

TEST(Topology, DenseRowsAreStillValidated) {
  using Rows = std::vector<std::vector<int>>;
  EXPECT_EQ(ids(Topology(Rows{{1, 0}}).sources(1)), (Ids{0}));
  EXPECT_THROW(Topology(Rows{{1, 0}, {1, 0, 0}}), std::invalid_argument);  // row 1 too short
  EXPECT_THROW(Topology(Rows{{1, 0, 0}, {1, 0}}), std::invalid_argument);
  EXPECT_THROW(Topology(Rows{{1, 1}}), std::invalid_argument);  // itself
  EXPECT_THROW(Topology(Rows{{2, 0}}), std::invalid_argument);  // 0/1 only
}

TEST(Topology, EdgeIndicesNumberTheListenerListsContiguously) {
  const Topology t(explicit_rows());
  std::size_t expected = 0;
  for (NodeId j = 0; j <= 5; ++j) {
    EXPECT_EQ(t.listener_edges_begin(j), expected) << j;
    const auto l = t.listeners(j);
    for (std::size_t k = 0; k < l.size(); ++k) {
      EXPECT_EQ(t.edge_index(j, l[k]), std::optional<std::size_t>(expected)) << j << "->" << l[k];
      ++expected;
    }
  }
  EXPECT_EQ(expected, t.edges());
  EXPECT_EQ(t.edge_index(0, 2), std::nullopt);
  EXPECT_EQ(t.edge_index(3, 1), std::nullopt);  // 1 does not listen to 3 (3 listens to 1)
  EXPECT_EQ(t.edge_index(2, 2), std::nullopt);
}

// Reference implementations on the dense matrix a[i-1][j]: the relaxation the fleet used
// (trains/fleet.cpp, hops_from_leader) and the fixed-point reachability of the old Topology.
std::vector<int> brute_force_hops(const std::vector<std::vector<int>>& a) {
  const std::size_t n = a.size();
  std::vector<int> dist(n + 1, -1);
  dist[0] = 0;
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t i = 1; i <= n; ++i) {
      for (std::size_t j = 0; j <= n; ++j) {
        if (a[i - 1][j] != 0 && dist[j] >= 0 && (dist[i] < 0 || dist[j] + 1 < dist[i])) {
          dist[i] = dist[j] + 1;
          grew = true;
        }
      }
    }
  }
  for (int& d : dist) {
    if (d < 0) d = static_cast<int>(n);
  }
  return dist;
}

std::string brute_force_unreachable(const std::vector<std::vector<int>>& a) {
  const std::size_t n = a.size();
  std::vector<bool> reached(n + 1, false);
  reached[0] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (std::size_t i = 1; i <= n; ++i) {
      for (std::size_t j = 0; j <= n && !reached[i]; ++j) {
        if (a[i - 1][j] != 0 && reached[j]) reached[i] = grew = true;
      }
    }
  }
  std::string out;
  for (std::size_t i = 1; i <= n; ++i) {
    if (!reached[i]) out += (out.empty() ? "" : ", ") + std::to_string(i);
  }
  return out;
}

TEST(Topology, RandomGraphsAgreeWithADenseBruteForceReference) {
  std::mt19937 rng(20261215);
  int unreachable_seen = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = rng() % 13;
    const double density = (rng() % 100) / 250.0;  // sparse to moderately dense
    std::bernoulli_distribution edge(density);
    std::vector<std::vector<int>> a(n, std::vector<int>(n + 1, 0));
    std::vector<Topology::Edge> list;
    for (std::size_t i = 1; i <= n; ++i) {
      for (std::size_t j = 0; j <= n; ++j) {
        if (j != i && edge(rng)) {
          a[i - 1][j] = 1;
          list.push_back({static_cast<NodeId>(j), static_cast<NodeId>(i)});
        }
      }
    }
    std::shuffle(list.begin(), list.end(), rng);
    const Topology dense(a);
    const Topology listed(n, list);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", N = " + std::to_string(n));
    const std::vector<int> hops = brute_force_hops(a);
    EXPECT_EQ(dense.hops_from_leader(), hops);
    EXPECT_EQ(listed.hops_from_leader(), hops);
    const std::string unreachable = brute_force_unreachable(a);
    unreachable_seen += unreachable.empty() ? 0 : 1;
    EXPECT_EQ(dense.unreachable_followers(), unreachable);
    EXPECT_EQ(listed.unreachable_followers(), unreachable);
    const std::vector<double> lbar = dense.leader_laplacian();
    EXPECT_EQ(listed.leader_laplacian(), lbar);
    for (std::size_t i = 1; i <= n; ++i) {
      const auto follower = static_cast<NodeId>(i);
      Ids sources;
      double degree = 0;
      for (std::size_t j = 0; j <= n; ++j) {
        const auto node = static_cast<NodeId>(j);
        EXPECT_EQ(dense.listens(follower, node), a[i - 1][j] != 0);
        if (a[i - 1][j] != 0) {
          sources.push_back(node);
          degree += 1;
        }
        if (j >= 1 && j != i) {
          EXPECT_EQ(lbar[(i - 1) * n + (j - 1)], -a[i - 1][j]);
        }
      }
      EXPECT_EQ(ids(dense.sources(follower)), sources);
      EXPECT_EQ(ids(listed.sources(follower)), sources);
      EXPECT_EQ(dense.leader_degree(follower), degree);
      EXPECT_EQ(lbar[(i - 1) * n + (i - 1)], degree);
    }
    for (std::size_t j = 0; j <= n; ++j) {
      Ids listeners;
      for (std::size_t i = 1; i <= n; ++i) {
        if (a[i - 1][j] != 0) listeners.push_back(static_cast<NodeId>(i));
      }
      EXPECT_EQ(ids(dense.listeners(static_cast<NodeId>(j))), listeners);
      EXPECT_EQ(ids(listed.listeners(static_cast<NodeId>(j))), listeners);
    }
  }
  EXPECT_GT(unreachable_seen, 10);  // the sample exercises unreachable followers too
}

TEST(Topology, LargeChainIsBuiltAndSearchedWithoutADenseMatrix) {
  constexpr std::size_t n = 100'000;  // dense would be 10^10 entries
  const Topology t = Topology::chain(n);
  EXPECT_EQ(t.edges(), 2 * n - 1);
  const std::vector<int> hops = t.hops_from_leader();
  ASSERT_EQ(hops.size(), n + 1);
  for (std::size_t i = 0; i <= n; ++i) ASSERT_EQ(hops[i], static_cast<int>(i)) << i;
  EXPECT_EQ(t.unreachable_followers(), "");
  EXPECT_EQ(ids(t.listeners(50'000)), (Ids{49'999, 50'001}));
  EXPECT_EQ(t.leader_degree(50'000), 2.0);
  const Topology s = Topology::star(n);
  EXPECT_EQ(s.listeners(0).size(), n);
  EXPECT_EQ(s.hops_from_leader()[n], 1);
}

}  // namespace
}  // namespace railcosim::net
