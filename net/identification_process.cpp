#include "net/identification_process.h"

namespace railcosim::net {

IdentificationProcess::IdentificationProcess(core::Scheduler& scheduler, DeliveryModel& network,
                                             const Topology& topology, IdentificationParams params,
                                             core::Time sampling_period, TriggeringFn triggering,
                                             PacketLog* log, core::Time start)
    : scheduler_(scheduler),
      network_(network),
      params_(params),
      triggering_(std::move(triggering)),
      log_(log),
      start_(start) {
  params_.validate();
  const std::size_t n = topology.followers();
  for (std::size_t i = 1; i <= n; ++i) nodes_.emplace_back(static_cast<NodeId>(i), params_, start);
  deadline_events_.resize(n);
  for (std::size_t node = 0; node <= n; ++node) {
    const auto id = static_cast<NodeId>(node);
    network_.attach(id, [this, id](const Message& m) { receive(id, m); });
  }
  relay_ = std::make_unique<core::PeriodicProcess>(
      scheduler_, start, params_.tau_i, [this](std::int64_t, core::Time t) { relay_tick(t); },
      "identification relay");
  sampling_ = std::make_unique<core::PeriodicProcess>(
      scheduler_, start, sampling_period, [this](std::int64_t, core::Time t) { sample_tick(t); },
      "identification sampling");
  for (std::size_t i = 1; i <= n; ++i) arm(static_cast<NodeId>(i));
}

IdentificationProcess::~IdentificationProcess() {
  relay_.reset();     // PeriodicProcess cancels its pending tick
  sampling_.reset();
  for (core::EventId id : deadline_events_) scheduler_.cancel(id);
  scheduler_.cancel(evaluate_event_);
  for (std::size_t node = 0; node <= nodes_.size(); ++node) {
    network_.attach(static_cast<NodeId>(node), DeliveryModel::Receiver{});
  }
}

void IdentificationProcess::receive(NodeId i, const Message& m) {
  if (i == kLeader) return;
  nodes_[i - 1].receive(scheduler_.now(), m);
}

bool IdentificationProcess::relay(IdentificationNode& node, core::Time t, bool triggering,
                                  bool log_suppressed) {
  const std::optional<Identification> r = node.relay(t, triggering);
  if (r) {
    const std::uint64_t id = network_.broadcast(Message::make(node.train(), t, *r, params_.size_bytes));
    if (log_ != nullptr) log_->record_sample(t, node.train(), MessageKind::identification, true, id);
  } else if (log_suppressed && log_ != nullptr) {
    log_->record_sample(t, node.train(), MessageKind::identification, false);
  }
  return r.has_value();
}

void IdentificationProcess::relay_tick(core::Time t) {
  const std::uint64_t id = network_.broadcast(
      Message::make(kLeader, t, leader_emission(params_, start_, t), params_.size_bytes));
  if (log_ != nullptr) log_->record_sample(t, kLeader, MessageKind::identification, true, id);
  if (params_.policy == RelayPolicy::on_change) return;  // relayed from sample_tick
  for (IdentificationNode& node : nodes_) relay(node, t, triggering_(node.train(), t), true);
}

void IdentificationProcess::sample_tick(core::Time t) {
  for (IdentificationNode& node : nodes_) {
    const bool trig = triggering_(node.train(), t);
    std::uint64_t mid = 0;
    if (trig) {
      StateSample s;
      s.identification = node.piggyback(t);
      mid = network_.broadcast(Message::make(node.train(), t, s));
    }
    if (log_ != nullptr) log_->record_sample(t, node.train(), MessageKind::state_sample, trig, mid);
    if (params_.policy == RelayPolicy::on_change) relay(node, t, trig, false);
  }
  // Evaluations run after the deliveries this instant's sends cause (same phase, later sequence).
  evaluate_event_ = scheduler_.schedule_at(
      t,
      [this, t] {
        for (IdentificationNode& node : nodes_) evaluate(node.train(), t);
      },
      "identification evaluate");
}

void IdentificationProcess::evaluate(NodeId i, core::Time t) {
  nodes_[i - 1].evaluate(t, !network_.reaches_leader(i));
}

void IdentificationProcess::arm(NodeId i) {
  const core::Time when = std::max(nodes_[i - 1].detector().deadline(), scheduler_.now());
  deadline_events_[i - 1] = scheduler_.schedule_at(
      when,
      [this, i] {
        evaluate(i, scheduler_.now());
        // Re-arm at the next deadline (later if an increase arrived, else one window on).
        const IdentificationDetector& d = nodes_[i - 1].detector();
        if (d.deadline() <= scheduler_.now()) {
          deadline_events_[i - 1] = scheduler_.schedule_at(
              scheduler_.now() + params_.detection_window(), [this, i] { arm(i); },
              "identification re-arm");
        } else {
          arm(i);
        }
      },
      "identification deadline");
}

DetectorCounts IdentificationProcess::counts() const {
  DetectorCounts sum;
  for (const IdentificationNode& node : nodes_) {
    const DetectorCounts& c = node.detector().counts();
    sum.evaluations += c.evaluations;
    sum.true_positive += c.true_positive;
    sum.false_positive += c.false_positive;
    sum.true_negative += c.true_negative;
    sum.false_negative += c.false_negative;
    sum.detections += c.detections;
    sum.false_alarms += c.false_alarms;
    sum.signals_received += c.signals_received;
    sum.increases += c.increases;
    sum.relays += c.relays;
  }
  return sum;
}

}  // namespace railcosim::net
