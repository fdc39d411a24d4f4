#pragma once
// One platoon's view of a network shared by several platoons: the platoon's fleet speaks of its
// trains as 0 (its leader) .. N, the shared network of offset .. offset + N (node ids allocated
// per platoon, scenarios/platoons.h). Messages are translated both ways; the packet log, if set,
// is the shared network's (the fleet then records with trains::FleetConfig::train_id_offset).
#include <cstdint>
#include <utility>
#include <vector>

#include "net/delivery_model.h"

namespace railcosim::net {

class PlatoonView final : public DeliveryModel {
 public:
  PlatoonView(DeliveryModel& shared, NodeId offset) : shared_(shared), offset_(offset) {
    set_packet_log(shared.packet_log());
  }
  // The shared network holds a callback into this view (which must therefore stay put).
  PlatoonView(const PlatoonView&) = delete;
  PlatoonView& operator=(const PlatoonView&) = delete;
  // The receivers live here; the shared network gets a callback small enough for std::function
  // to hold without a heap block (one per train: issue 12, scale).
  void attach(NodeId node, Receiver receiver) override {
    if (node >= receivers_.size()) {
      receivers_.reserve(node + 1);  // exactly: a platoon attaches its few nodes once
      receivers_.resize(node + 1);
    }
    receivers_[node] = std::move(receiver);
    shared_.attach(offset_ + node, [this, node](const Message& m) {
      Message local = m;
      local.source -= offset_;
      local.destination -= offset_;
      receivers_[node](local);
    });
  }
  std::uint64_t broadcast(Message message) override {
    message.source += offset_;
    return shared_.broadcast(std::move(message));
  }
  bool reaches_leader(NodeId follower) const override { return shared_.reaches_leader(offset_ + follower); }
  bool link_up(NodeId from, NodeId to) const override { return shared_.link_up(offset_ + from, offset_ + to); }
  NodeId offset() const { return offset_; }

 private:
  DeliveryModel& shared_;
  NodeId offset_;
  std::vector<Receiver> receivers_;  // by local node id
};

}  // namespace railcosim::net
