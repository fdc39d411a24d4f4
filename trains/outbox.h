#pragma once
// The messages a fleet sends at one sampling instant, broadcast in the order they were queued
// (which fixes the message ids), and the packet-log rows of the instant, recorded in their own
// order. A fleet fills it during its tick and flushes it at the tick's end, so it is empty
// between ticks: the fleets of one simulation (which tick one after another) share one
// (trains::FleetShared) instead of keeping ~3 KiB of buffers each (1000 platoons: 3.3 MB).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/time.h"
#include "net/delivery_model.h"
#include "net/message.h"
#include "net/packet_log.h"

namespace railcosim::trains {

class Outbox {
 public:
  void send(net::Message m) { sends_.push_back(std::move(m)); }
  std::size_t last() const { return sends_.size() - 1; }
  void log_sent(net::NodeId source, net::MessageKind kind, std::size_t send) {
    rows_.push_back({source, kind, static_cast<std::ptrdiff_t>(send)});
  }
  void log_suppressed(net::NodeId source, net::MessageKind kind) { rows_.push_back({source, kind, -1}); }
  bool empty() const { return sends_.empty() && rows_.empty(); }
  // Forgets what is queued (a tick that threw before its flush left it: the next fleet must not
  // send it as its own).
  void discard() {
    sends_.clear();
    rows_.clear();
  }

  // Broadcasts the queued messages, records the rows in `log` and empties the outbox.
  // `offset`: FleetConfig::train_id_offset (the log is the shared network's).
  void flush(core::Time t, net::DeliveryModel& network, net::PacketLog& log, net::NodeId offset) {
    ids_.resize(sends_.size());
    for (std::size_t i = 0; i < sends_.size(); ++i) ids_[i] = network.broadcast(std::move(sends_[i]));
    for (const Row& r : rows_) {
      if (r.send < 0) {
        log.record_sample(t, r.source + offset, r.kind, false);
      } else {
        log.record_sample(t, r.source + offset, r.kind, true, ids_[static_cast<std::size_t>(r.send)]);
      }
    }
    sends_.clear();
    rows_.clear();
  }

 private:
  struct Row {
    net::NodeId source;
    net::MessageKind kind;
    std::ptrdiff_t send;  // index into sends_, -1: suppressed
  };
  std::vector<net::Message> sends_;
  std::vector<Row> rows_;
  std::vector<std::uint64_t> ids_;
};

}  // namespace railcosim::trains
