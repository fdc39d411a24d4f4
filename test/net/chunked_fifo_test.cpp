// The packet log's row store (issue 12, scale).
#include <gtest/gtest.h>

#include <deque>
#include <memory>
#include <random>
#include <string>

#include "net/chunked_fifo.h"

namespace railcosim::net {
namespace {

// Pushes and pops in random runs across many block boundaries: the FIFO holds what a std::deque
// fed the same way holds, in the same order, at every step.
TEST(ChunkedFifo, HoldsWhatADequeHoldsInOrderAcrossBlockBoundaries) {
  ChunkedFifo<std::uint64_t> fifo;
  std::deque<std::uint64_t> ref;
  std::mt19937 rng(5);
  std::uint64_t next = 0;
  const std::size_t block = ChunkedFifo<std::uint64_t>::kBlock;
  EXPECT_EQ(block, 512u);  // 4 KiB of 8-byte values
  for (int round = 0; round < 200; ++round) {
    const auto pushes = std::uniform_int_distribution<std::size_t>(0, 3 * block)(rng);
    for (std::size_t i = 0; i < pushes; ++i) {
      fifo.push_back(next);
      ref.push_back(next++);
    }
    const auto pops = std::uniform_int_distribution<std::size_t>(0, ref.size())(rng);
    for (std::size_t i = 0; i < pops; ++i) {
      ASSERT_EQ(fifo.front(), ref.front());
      fifo.pop_front();
      ref.pop_front();
    }
    ASSERT_EQ(fifo.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_EQ(fifo[i], ref[i]) << round << ' ' << i;
    // Blocks for what is held (from the head slot), plus at most a spare.
    EXPECT_LE(fifo.blocks(), ref.size() / block + 3);
  }
  fifo[0] += 0;  // writable in place
  fifo.clear();
  EXPECT_TRUE(fifo.empty());
  EXPECT_EQ(fifo.blocks(), 0u);
  EXPECT_THROW(fifo.pop_front(), std::out_of_range);
}

// A popped slot lets go of what it held; a FIFO filled and drained over and over reuses its
// blocks (two at most for a block's worth at a time).
TEST(ChunkedFifo, PoppedSlotsReleaseTheirValueAndDrainedBlocksAreReused) {
  ChunkedFifo<std::shared_ptr<int>> fifo;
  const auto value = std::make_shared<int>(7);
  const std::size_t block = ChunkedFifo<std::shared_ptr<int>>::kBlock;
  for (int cycle = 0; cycle < 10; ++cycle) {
    for (std::size_t i = 0; i < block; ++i) fifo.push_back(value);
    EXPECT_EQ(value.use_count(), static_cast<long>(block) + 1);
    while (!fifo.empty()) fifo.pop_front();
    EXPECT_EQ(value.use_count(), 1);
    EXPECT_LE(fifo.blocks(), 2u);
  }
  ChunkedFifo<std::string> strings;
  strings.push_back("a");
  strings.push_back("b");
  strings.pop_front();
  EXPECT_EQ(strings.front(), "b");
  strings.pop_front();
  strings.push_back("c");  // restarts at the front of the block
  EXPECT_EQ(strings[0], "c");
  EXPECT_EQ(strings.size(), 1u);
}

}  // namespace
}  // namespace railcosim::net
