#pragma once
// A self-contained driver of the identification protocol over any DeliveryModel, for unit-level
// studies without the train fleet. The protocol's rules (what the leader emits, what a follower
// relays, piggy-backs and feeds its detector with) are those of net/identification_node.h, the
// same the fleet's agents use; this driver only adds scripted triggering, a function
// (train, t) -> bool, and its own timing: each follower's detector is evaluated at every
// sampling instant and at its deadline, with the ground truth from
// DeliveryModel::reaches_leader(). It attaches the receivers of every node, so it cannot share a
// DeliveryModel with the fleet.
//
// Per instant: relay ticks (τ_I grid from `start`) and sampling ticks (period h) run in
// Phase::control; a triggering follower sends a StateSample at each sampling instant (carrying
// best() in StateSample::identification under RelayPolicy::piggyback); under
// RelayPolicy::on_change every sampling instant is a relay opportunity (in the fleet too);
// evaluations are separate control events scheduled after the sends, so they
// see the same-instant deliveries.
#include <functional>
#include <memory>
#include <vector>

#include "core/periodic_process.h"
#include "core/scheduler.h"
#include "net/delivery_model.h"
#include "net/identification_detector.h"
#include "net/identification_node.h"
#include "net/packet_log.h"
#include "net/topology.h"

namespace railcosim::net {

class IdentificationProcess {
 public:
  using TriggeringFn = std::function<bool(NodeId train, core::Time t)>;

  IdentificationProcess(core::Scheduler& scheduler, DeliveryModel& network, const Topology& topology,
                        IdentificationParams params, core::Time sampling_period,
                        TriggeringFn triggering, PacketLog* log = nullptr,
                        core::Time start = core::Time::zero());
  IdentificationProcess(const IdentificationProcess&) = delete;
  IdentificationProcess& operator=(const IdentificationProcess&) = delete;
  // Cancels every event it scheduled (ticks, evaluations, deadlines) and detaches its receivers
  // from the network, so the scheduler and the network may keep running after it is gone.
  // Destroy it before the scheduler and the network it was given.
  ~IdentificationProcess();

  const IdentificationDetector& detector(NodeId follower) const { return nodes_.at(follower - 1).detector(); }
  std::size_t followers() const { return nodes_.size(); }
  // Sum of every follower's counts.
  DetectorCounts counts() const;

 private:
  void relay_tick(core::Time t);
  void sample_tick(core::Time t);
  // Offers node a relay opportunity at t: broadcasts and logs the relay, if any, and logs a
  // suppressed one if log_suppressed.
  bool relay(IdentificationNode& node, core::Time t, bool triggering, bool log_suppressed);
  void evaluate(NodeId i, core::Time t);
  void arm(NodeId i);
  void receive(NodeId i, const Message& m);

  core::Scheduler& scheduler_;
  DeliveryModel& network_;
  IdentificationParams params_;
  TriggeringFn triggering_;
  PacketLog* log_;
  core::Time start_;
  std::vector<IdentificationNode> nodes_;
  std::vector<core::EventId> deadline_events_;
  core::EventId evaluate_event_;  // the pending same-instant evaluation of sample_tick
  std::unique_ptr<core::PeriodicProcess> relay_;
  std::unique_ptr<core::PeriodicProcess> sampling_;
};

}  // namespace railcosim::net
