#pragma once
// A FIFO of values in blocks of 4-8 KiB: push at the back, pop at the front, index from the
// front. What std::deque does, with blocks 8-16 times larger than libstdc++'s 512 B (less
// allocator overhead per element, and a 40-byte element fills its block completely where a 512 B
// block holds 12 of them in 480 B), a power of two elements per block (indexing by shifts),
// and with one emptied block kept for reuse, so that a queue that is filled and drained over and
// over (the packet log's copy rows, issue 12, scale) does not allocate in its steady state.
// Elements live in default-constructed slots: a popped slot is reset to T{} (releasing what it
// held) and reused. References stay valid until their element is popped or the FIFO cleared.
#include <bit>
#include <cstddef>
#include <deque>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <utility>

namespace railcosim::net {

template <class T>
class ChunkedFifo {
 public:
  // Elements per block: the smallest power of two that fills 4 KiB (at least one element).
  static constexpr std::size_t kBlock = std::bit_ceil((4096 + sizeof(T) - 1) / sizeof(T));

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  void push_back(T value) {
    const std::size_t slot = head_ + size_;
    if (slot == blocks_.size() * kBlock) {  // every block is full: add one
      blocks_.push_back(spare_ ? std::move(spare_) : std::make_unique<T[]>(kBlock));
    }
    blocks_[slot / kBlock][slot % kBlock] = std::move(value);
    ++size_;
  }
  void pop_front() {
    if (size_ == 0) throw std::out_of_range("ChunkedFifo::pop_front: empty");
    blocks_.front()[head_] = T{};
    --size_;
    if (++head_ == kBlock) {  // the first block is empty now: keep it for reuse
      spare_ = std::move(blocks_.front());
      blocks_.pop_front();
      head_ = 0;
    } else if (size_ == 0) {
      head_ = 0;  // restart at the front of the one block (its popped slots are reset)
    }
  }
  // Every element dropped and every block freed.
  void clear() {
    blocks_.clear();
    blocks_.shrink_to_fit();
    spare_.reset();
    head_ = size_ = 0;
  }

  T& operator[](std::size_t i) {
    const std::size_t slot = head_ + i;
    return blocks_[slot / kBlock][slot % kBlock];
  }
  const T& operator[](std::size_t i) const {
    const std::size_t slot = head_ + i;
    return blocks_[slot / kBlock][slot % kBlock];
  }
  T& front() { return (*this)[0]; }
  const T& front() const { return (*this)[0]; }
  // Blocks allocated (those in use and the spare), for tests.
  std::size_t blocks() const { return blocks_.size() + (spare_ ? 1 : 0); }

 private:
  std::deque<std::unique_ptr<T[]>> blocks_;
  std::unique_ptr<T[]> spare_;
  std::size_t head_ = 0;  // slot of the front element in blocks_.front()
  std::size_t size_ = 0;
};

}  // namespace railcosim::net
