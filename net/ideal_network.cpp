#include "net/ideal_network.h"

#include <stdexcept>
#include <string>

#include "net/packet_log.h"

namespace railcosim::net {

IdealNetwork::IdealNetwork(core::Scheduler& scheduler, Topology topology)
    : scheduler_(scheduler), topology_(std::move(topology)), receivers_(topology_.followers() + 1) {}

void IdealNetwork::attach(NodeId node, Receiver receiver) {
  if (node >= receivers_.size()) {
    throw std::out_of_range("IdealNetwork::attach: no node " + std::to_string(node));
  }
  receivers_[node] = std::move(receiver);
}

std::uint64_t IdealNetwork::broadcast(Message message) {
  message.id = next_id_++;
  message.sent_at = scheduler_.now();
  for (NodeId listener : topology_.listeners(message.source)) {
    Message copy = message;
    copy.destination = listener;
    const std::size_t row = packet_log_ != nullptr ? packet_log_->open_copy(copy, listener) : 0;
    scheduler_.schedule_at(
        scheduler_.now(),
        [this, copy, row] {
          if (packet_log_ != nullptr) packet_log_->deliver(row, scheduler_.now());
          if (receivers_[copy.destination]) receivers_[copy.destination](copy);
        },
        "ideal delivery", core::Phase::delivery);
  }
  return message.id;
}

}  // namespace railcosim::net
