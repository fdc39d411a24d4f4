#include "net/identification_node.h"

namespace railcosim::net {

bool is_identification_tick(const IdentificationParams& params, core::Time start, core::Time t) {
  return (t - start) % params.tau_i == core::Time::zero();
}

Identification leader_emission(const IdentificationParams& params, core::Time start, core::Time t) {
  return Identification{identification_signal(params, t - start)};
}

IdentificationNode::IdentificationNode(NodeId train, const IdentificationParams& params,
                                       core::Time armed_from)
    : detector_(train, params, armed_from) {}

bool IdentificationNode::receive(core::Time now, const Message& message) {
  if (const auto* i = std::get_if<Identification>(&message.body)) {
    return detector_.on_signal(now, i->value);
  }
  if (const auto* s = std::get_if<StateSample>(&message.body); s != nullptr && s->identification) {
    return detector_.on_signal(now, *s->identification);
  }
  return false;
}

std::optional<Identification> IdentificationNode::relay(core::Time t, bool triggering_now) {
  if (!detector_.should_relay(t, triggering_now)) return std::nullopt;
  detector_.mark_relayed(t);
  return Identification{detector_.best()};
}

std::optional<double> IdentificationNode::piggyback(core::Time t) {
  if (!detector_.piggyback()) return std::nullopt;
  detector_.mark_relayed(t);
  return detector_.best();
}

}  // namespace railcosim::net
