#include "net/message.h"

#include <utility>

namespace railcosim::net {

const char* to_string(MessageKind kind) {
  switch (kind) {
    case MessageKind::state_sample: return "state_sample";
    case MessageKind::estimate: return "estimate";
    case MessageKind::identification: return "identification";
  }
  return "unknown";
}

MessageKind kind_of(const MessageBody& body) {
  struct Visitor {
    MessageKind operator()(const StateSample&) const { return MessageKind::state_sample; }
    MessageKind operator()(const LeaderState&) const { return MessageKind::state_sample; }
    MessageKind operator()(const Estimate&) const { return MessageKind::estimate; }
    MessageKind operator()(const Identification&) const { return MessageKind::identification; }
  };
  return std::visit(Visitor{}, body);
}

Message Message::make(NodeId source, core::Time sampled_at, MessageBody body,
                      std::uint32_t size_bytes) {
  Message m;
  m.kind = kind_of(body);
  m.source = source;
  m.size_bytes = size_bytes;
  m.sampled_at = sampled_at;
  m.body = std::move(body);
  return m;
}

}  // namespace railcosim::net
