// The order in which a campaign starts its runs (campaigns/golden_order.h): groups interleaved a
// window at a time for threads, one group after another per MPI worker.
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "campaigns/golden_order.h"

namespace railcosim::campaigns {
namespace {

using Groups = std::vector<std::vector<std::size_t>>;

TEST(GoldenOrder, InterleavesAWindowOfGroupsAtATime) {
  const Groups groups{{0, 1, 2}, {3}, {4, 5}};
  EXPECT_EQ(interleaved(groups, 1), (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(interleaved(groups, 2), (std::vector<std::size_t>{0, 3, 1, 2, 4, 5}));
  EXPECT_EQ(interleaved(groups, 8), (std::vector<std::size_t>{0, 3, 4, 1, 5, 2}));
  EXPECT_TRUE(interleaved({}, 4).empty());
}

TEST(GoldenOrder, AWorkerKeepsItsGroupThenStartsTheNextThenTakesOverTheLargest) {
  GoldenDispatcher d(Groups{{0, 1, 2, 3}, {4, 5}, {6}});
  EXPECT_EQ(d.next(1), 0u);  // worker 1: group 0
  EXPECT_EQ(d.next(2), 4u);  // worker 2: group 1
  EXPECT_EQ(d.next(1), 1u);
  EXPECT_EQ(d.next(2), 5u);
  EXPECT_EQ(d.next(2), 6u);  // group 1 done: group 2, the last not started
  EXPECT_EQ(d.next(2), 2u);  // nothing to start: the group with the most runs left
  EXPECT_EQ(d.next(1), 3u);
  EXPECT_EQ(d.next(1), std::nullopt);
  EXPECT_EQ(d.next(2), std::nullopt);
}

}  // namespace
}  // namespace railcosim::campaigns
