#pragma once
// The identification protocol of the paper's section 3.1, as rules for one node, shared by every
// driver (trains::Agent inside the fleet, net::IdentificationProcess for net-level studies, a
// later live endpoint). Nothing here schedules or sends: each call says what to send, the driver
// broadcasts it and decides when relay opportunities and evaluations happen.
//
// LEADER: at every τ_I tick t (t - start a multiple of τ_I) it emits leader_emission(): I0 of the
// time since the start of the run.
// FOLLOWER (IdentificationNode): keeps its IdentificationDetector;
//   * receive(): every Identification delivered, and the value a StateSample carries under
//     RelayPolicy::piggyback (the named field StateSample::identification), feed the detector;
//   * relay(t, triggering): at a relay opportunity, the Identification to broadcast if the
//     RelayPolicy says so (and it is then marked relayed);
//   * piggyback(t): the value a triggered state sample carries (RelayPolicy::piggyback only;
//     marked relayed);
//   * evaluate(t, truth): β_i(t).
#include <optional>

#include "core/time.h"
#include "net/identification_detector.h"
#include "net/message.h"

namespace railcosim::net {

// Whether t is a τ_I tick of a run started at `start`.
bool is_identification_tick(const IdentificationParams& params, core::Time start, core::Time t);
// The leader's emission at t: I0(t - start).
Identification leader_emission(const IdentificationParams& params, core::Time start, core::Time t);

class IdentificationNode {
 public:
  // The first detection window counts from armed_from + params.warmup.
  IdentificationNode(NodeId train, const IdentificationParams& params, core::Time armed_from);

  // A message delivered at `now`; returns true if it increased best().
  bool receive(core::Time now, const Message& message);
  // At a relay opportunity t: what to broadcast, if the policy relays (then marked relayed).
  std::optional<Identification> relay(core::Time t, bool triggering_now);
  // The value a state sample sent at t carries: best() under RelayPolicy::piggyback (then
  // marked relayed), else none.
  std::optional<double> piggyback(core::Time t);
  bool evaluate(core::Time t, bool truly_cut_off) { return detector_.evaluate(t, truly_cut_off); }

  const IdentificationDetector& detector() const { return detector_; }
  double best() const { return detector_.best(); }
  bool beta() const { return detector_.beta(); }
  NodeId train() const { return detector_.train(); }

 private:
  IdentificationDetector detector_;
};

}  // namespace railcosim::net
