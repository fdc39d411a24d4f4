#pragma once
// The pluggable network: how and when a train's message reaches the trains that listen to it.
// Implementations: IdealNetwork (instant, lossless: the paper's implicit assumption) and the
// realistic GSM-R/RBC model. Deliveries are engine events in Phase::delivery; a model never polls.
#include <cstdint>
#include <functional>

#include "net/message.h"

namespace railcosim::net {

class PacketLog;

class DeliveryModel {
 public:
  using Receiver = std::function<void(const Message&)>;
  virtual ~DeliveryModel() = default;

  // Registers the callback that receives every message delivered to `node` (one per node).
  virtual void attach(NodeId node, Receiver receiver) = 0;
  // Sends `message` from message.source to every node that listens to it (the RBC relays by the
  // topology). Assigns and returns the message id. Each listener gets its own copy, with
  // `destination` set, delivered (or dropped) independently.
  virtual std::uint64_t broadcast(Message message) = 0;

  // Ground truth for the detector: whether the leader's information can currently reach
  // `follower` over working elements (and the topology). The ideal network always says yes.
  virtual bool reaches_leader(NodeId follower) const {
    (void)follower;
    return true;
  }
  // Ground truth for the `paper` information model (trains::InformationModel): whether a message
  // from `from` to its listener `to` would pass every element right now (radios, cells, core
  // links, the relay from -> to), queues and random loss aside. The ideal network always says yes.
  virtual bool link_up(NodeId from, NodeId to) const {
    (void)from;
    (void)to;
    return true;
  }

  // Optional accounting: when set, every copy a model sends is opened in the log and then
  // delivered or dropped with a cause (see net/packet_log.h). The log must outlive the model.
  void set_packet_log(PacketLog* log) { packet_log_ = log; }
  PacketLog* packet_log() const { return packet_log_; }

 protected:
  PacketLog* packet_log_ = nullptr;
};

}  // namespace railcosim::net
