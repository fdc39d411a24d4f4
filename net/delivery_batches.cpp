#include "net/delivery_batches.h"

#include <utility>

namespace railcosim::net {

DeliveryBatches::DeliveryBatches(core::Scheduler& scheduler,
                                 std::function<void(std::uint32_t)> deliver, const char* label)
    : scheduler_(scheduler), deliver_(std::move(deliver)), label_(label) {}

void DeliveryBatches::add(core::Time at, std::uint32_t item) {
  // Nothing scheduled since the open batch: as separate events, this one would run right after
  // its last item (even while the batch runs), so it can be that batch's next item.
  if (open_ != kNone && at == open_at_ && scheduler_.scheduled() == open_mark_) {
    batches_[open_].items.push_back(item);
    return;
  }
  std::uint32_t b = 0;
  if (free_.empty()) {
    b = static_cast<std::uint32_t>(batches_.size());
    batches_.emplace_back();
  } else {
    b = free_.back();
    free_.pop_back();
  }
  batches_[b].items.push_back(item);
  try {
    scheduler_.schedule_at(at, [this, b] { run(b); }, label_, core::Phase::delivery);
  } catch (...) {
    close(b);  // not open yet: only freed
    throw;
  }
  open_ = b;
  open_at_ = at;
  open_mark_ = scheduler_.scheduled();
  ++batches_scheduled_;
}

void DeliveryBatches::run(std::uint32_t b) {
  // batches_ may grow while a copy is delivered: index it again after each. Nothing can precede
  // the first copy of a run (the batch was the next event), so the check comes after each.
  while (batches_[b].next < batches_[b].items.size()) {
    const std::uint32_t item = batches_[b].items[batches_[b].next++];
    try {
      deliver_(item);
    } catch (...) {
      if (batches_[b].next < batches_[b].items.size()) scheduler_.run_again();
      else close(b);
      throw;
    }
    if (batches_[b].next < batches_[b].items.size() && scheduler_.should_yield()) {
      scheduler_.run_again();
      return;
    }
  }
  close(b);
}

void DeliveryBatches::close(std::uint32_t b) {
  if (open_ == b) open_ = kNone;
  batches_[b].items.clear();
  batches_[b].next = 0;
  free_.push_back(b);
}

}  // namespace railcosim::net
