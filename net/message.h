#pragma once
// What trains say to each other. Every piece of information a train gets from another train
// travels as a Message through a DeliveryModel (train -> GSM-R -> RBC -> GSM-R -> train).
// The information itself is a typed body (messages.h); the envelope says who sent it when.
#include <cstdint>

#include "core/time.h"
#include "net/messages.h"

namespace railcosim::net {

// 0 is the leader, 1..N the followers.
using NodeId = std::uint32_t;
constexpr NodeId kLeader = 0;

// The ETCS message class: what the GSM-R model sizes (GsmrConfig::sizes) and the packet log
// counts. Several bodies may share a class (a LeaderState is a state_sample).
enum class MessageKind : std::uint8_t {
  state_sample,    // a follower's triggered sample (for θ, eq. 10) or the leader's state
  estimate,        // a follower's current observer estimate x̂ (needed by θ̂, eq. 15)
  identification,  // the identification signal I(t) of section 3.1
};
const char* to_string(MessageKind kind);

// The class a body travels as.
MessageKind kind_of(const MessageBody& body);

struct Message {
  std::uint64_t id = 0;  // assigned by the delivery model when sent
  MessageKind kind = MessageKind::state_sample;  // = kind_of(body) for messages made by make()
  NodeId source = 0;
  NodeId destination = 0;     // set by the delivery model for each delivered copy
  // Modelled on-air size including ETCS headers (0: the delivery model's default for `kind`).
  // Independent of the codec's length: that is the bytes of a live mode, not of GSM-R.
  std::uint32_t size_bytes = 0;
  core::Time sent_at;
  core::Time sampled_at;         // the instant the body describes
  MessageBody body;

  // A message from `source` describing instant `sampled_at`, with kind = kind_of(body).
  static Message make(NodeId source, core::Time sampled_at, MessageBody body,
                      std::uint32_t size_bytes = 0);
};

}  // namespace railcosim::net
