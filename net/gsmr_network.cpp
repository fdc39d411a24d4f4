#include "net/gsmr_network.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace railcosim::net {

std::uint32_t MessageSizes::bytes(MessageKind kind) const {
  std::uint32_t payload = state_sample_bits;
  if (kind == MessageKind::estimate) payload = estimate_bits;
  if (kind == MessageKind::identification) payload = identification_bits;
  return (header_bits + payload + 7) / 8 + safety_bytes;
}

GsmrConfig GsmrConfig::ideal() {
  GsmrConfig c;
  c.radio_rate_bps = 0;
  c.framing_overhead_bytes = 0;
  c.radio_delay = core::Time::zero();
  c.radio_queue_capacity = FifoLink::kUnlimited;
  c.core_latency = core::Time::zero();
  c.rbc_service = core::Time::zero();
  c.rbc_processing = core::Time::zero();
  c.rbc_queue_capacity = FifoLink::kUnlimited;
  c.rbc_interconnect_latency = core::Time::zero();
  return c;
}

GsmrConfig GsmrConfig::realistic() {
  GsmrConfig c;
  for (ChannelConfig* ch : {&c.uplink, &c.downlink}) {
    ch->interference.enabled = true;
    ch->extra_delay = ExtraDelayKind::exponential;
    // One radio hop of a 30-byte block: (30 + 6) B * 8 / 4800 bit/s = 60 ms + radio_delay 250 ms
    // + core_latency 10 ms = 320 ms, + X ~ Exp(m). P(<= 0.5 s) = 1 - exp(-0.18 s / m) >= 0.99
    // needs m <= 39.1 ms; m = 35 ms gives 0.9942 (99th percentile 481 ms, mean 355 ms, inside
    // sources.md's 0.3-0.4 s) and keeps radio_delay, so the deterministic defaults are unchanged.
    ch->extra_delay_seconds = 0.035;
  }
  return c;
}

std::vector<CellConfig> GsmrConfig::interleaved_cells(std::size_t n_nodes) {
  std::vector<CellConfig> cells(n_nodes + 1);
  for (std::size_t k = 0; k <= n_nodes; ++k) {
    if (k >= 1) cells[k].covers.push_back(static_cast<NodeId>(k - 1));
    if (k < n_nodes) cells[k].covers.push_back(static_cast<NodeId>(k));
  }
  return cells;
}

std::vector<CellConfig> GsmrConfig::single_cell(std::size_t n_nodes) {
  CellConfig c;
  for (std::size_t k = 0; k < n_nodes; ++k) c.covers.push_back(static_cast<NodeId>(k));
  return {c};
}

GsmrNetwork::GsmrNetwork(core::Scheduler& scheduler, const core::RandomStreams& streams,
                         Topology topology, GsmrConfig config)
    : scheduler_(scheduler),
      topology_(std::move(topology)),
      config_(std::move(config)),
      nodes_(topology_.followers() + 1),
      receivers_(nodes_),
      jam_stream_(streams.stream(config_.stream_prefix + "/jam")),
      deliveries_(scheduler, [this](std::uint32_t f) { downlink_exit(f); }, "gsmr delivery") {
  config_.uplink.validate();
  config_.downlink.validate();
  if (config_.cells.empty()) config_.cells = GsmrConfig::single_cell(nodes_);
  if (config_.rbc_of.empty()) config_.rbc_of.assign(nodes_, 0);
  if (config_.rbc_of.size() != nodes_) {
    throw std::invalid_argument("gsmr: rbc_of has " + std::to_string(config_.rbc_of.size()) +
                                " entries; expected one per train (" + std::to_string(nodes_) + ")");
  }
  const std::uint32_t rbcs =
      std::max(config_.rbc_count, *std::max_element(config_.rbc_of.begin(), config_.rbc_of.end()) + 1);
  if (config_.leaders.empty()) config_.leaders.push_back(kLeader);
  is_leader_.assign(nodes_, false);
  for (NodeId l : config_.leaders) {
    if (l >= nodes_) throw std::invalid_argument("gsmr: leader " + std::to_string(l) + " is no node");
    is_leader_[l] = true;
  }
  if (config_.core_links.empty()) {
    for (std::uint32_t r = 0; r < rbcs; ++r) config_.core_links.push_back(CoreLinkConfig{r});
  }
  core_links_of_.resize(rbcs);
  for (std::size_t k = 0; k < config_.core_links.size(); ++k) {
    const std::uint32_t r = config_.core_links[k].rbc;
    if (r >= rbcs) {
      throw std::invalid_argument("gsmr: core link " + std::to_string(k) + " reaches RBC " +
                                  std::to_string(r) + ", but no train is handled by it");
    }
    core_links_of_[r].push_back(static_cast<std::uint32_t>(k));
  }
  for (std::uint32_t r = 0; r < rbcs; ++r) {
    if (core_links_of_[r].empty()) {
      throw std::invalid_argument("gsmr: RBC " + std::to_string(r) +
                                  " has no core link; add one to core_links");
    }
  }
  cells_of_.resize(nodes_);
  const bool unlimited_radio =
      config_.radio_rate_bps == 0 && config_.radio_queue_capacity == FifoLink::kUnlimited;
  up_trivial_ = unlimited_radio && config_.uplink.ideal();
  down_trivial_ = unlimited_radio && config_.downlink.ideal();
  if (!up_trivial_) up_fifo_.reserve(nodes_);
  if (!down_trivial_) down_fifo_.reserve(nodes_);
  // An ideal channel draws nothing (ChannelState::lose, extra_delay): none is built, which saves
  // two states per train in the ideal configuration (issue 12, scale).
  if (!config_.uplink.ideal()) up_channel_.reserve(nodes_);
  if (!config_.downlink.ideal()) down_channel_.reserve(nodes_);
  for (std::size_t c = 0; c < config_.cells.size(); ++c) {
    for (NodeId n : config_.cells[c].covers) {
      if (n >= nodes_) {
        throw std::invalid_argument("gsmr: cell " + std::to_string(c) + " covers train " +
                                    std::to_string(n) + ", but there are only " +
                                    std::to_string(nodes_) + " trains (0..N)");
      }
      cells_of_[n].push_back(static_cast<std::uint32_t>(c));
    }
  }
  for (std::size_t n = 0; n < nodes_; ++n) {
    if (cells_of_[n].cells().empty()) {
      throw std::invalid_argument("gsmr: no cell covers train " + std::to_string(n) +
                                  "; every train needs at least one cell");
    }
    if (!up_trivial_) up_fifo_.emplace_back(config_.radio_rate_bps, config_.radio_delay, config_.radio_queue_capacity);
    if (!down_trivial_) {
      down_fifo_.emplace_back(config_.radio_rate_bps, config_.radio_delay, config_.radio_queue_capacity);
    }
    const std::string id = std::to_string(n);
    if (!config_.uplink.ideal()) {
      up_channel_.emplace_back(config_.uplink, streams.stream(config_.stream_prefix + "/up/" + id),
                               streams.stream(config_.stream_prefix + "/up/" + id + "/interference"));
    }
    if (!config_.downlink.ideal()) {
      down_channel_.emplace_back(
          config_.downlink, streams.stream(config_.stream_prefix + "/down/" + id),
          streams.stream(config_.stream_prefix + "/down/" + id + "/interference"));
    }
  }
  rbc_trivial_ = config_.rbc_service == core::Time::zero() && config_.rbc_queue_capacity == FifoLink::kUnlimited;
  for (std::uint32_t r = 0; r < rbcs && !rbc_trivial_; ++r) {
    rbc_fifo_.emplace_back(0, config_.rbc_processing, config_.rbc_queue_capacity);
  }
  radio_.resize(nodes_);
  cell_.resize(config_.cells.size());
  core_.resize(config_.core_links.size());
  rbc_.resize(rbcs);
  relay_.resize(topology_.edges());
}

void GsmrNetwork::CellList::assign(std::span<const std::uint32_t> cells) {
  if (cells.size() <= 2) {
    std::copy(cells.begin(), cells.end(), inline_);
    heap_.reset();
  } else {
    auto grown = std::make_unique<std::uint32_t[]>(cells.size());
    std::copy(cells.begin(), cells.end(), grown.get());
    heap_ = std::move(grown);
  }
  size_ = static_cast<std::uint32_t>(cells.size());
}

void GsmrNetwork::CellList::push_back(std::uint32_t cell) {
  std::vector<std::uint32_t> all(cells().begin(), cells().end());
  all.push_back(cell);
  assign(all);  // set-up only: O(size) per cell is fine
}

void GsmrNetwork::serve(NodeId node, std::vector<std::uint32_t> cells) {
  if (node >= nodes_ || cells.empty()) throw std::invalid_argument("gsmr: serve needs a node and a cell");
  for (std::uint32_t c : cells) {
    if (c >= cell_.size()) throw std::invalid_argument("gsmr: no cell " + std::to_string(c));
  }
  cells_of_[node].assign(cells);
  // Reachability depends on the serving elements only through denied ones: without an active
  // denial nothing changes (and a handover must not cost an O(N) search: issue 12 scale).
  if (active_denials_ > 0) {
    reach_dirty_ = true;
    reclassify();  // a train moving into a denied cell is cut off
  }
}

void GsmrNetwork::set_rbc(NodeId node, std::uint32_t rbc) {
  if (node >= nodes_ || rbc >= rbc_.size()) throw std::invalid_argument("gsmr: set_rbc out of range");
  config_.rbc_of[node] = rbc;
  if (active_denials_ > 0) {
    reach_dirty_ = true;
    reclassify();
  }
}

void GsmrNetwork::set_gap(NodeId node, core::Time until) {
  if (node >= nodes_) throw std::invalid_argument("gsmr: set_gap: no node " + std::to_string(node));
  if (gap_until_.empty()) gap_until_.assign(nodes_, core::Time::zero());
  gap_until_[node] = std::max(gap_until_[node], until);
}

void GsmrNetwork::register_links() {
  if (links_registered_ || packet_log_ == nullptr) return;
  links_registered_ = true;
  PacketLog& log = *packet_log_;
  log.reserve_links(log.link_count() + 2 * nodes_ + cell_.size() + core_.size() + rbc_.size() + topology_.edges());
  radio_link_base_ = static_cast<std::int32_t>(log.link_count());
  for (std::size_t n = 0; n < nodes_; ++n) {
    radio_[n].link = static_cast<std::int32_t>(log.add_link("radio_up:", static_cast<std::uint32_t>(n)));
    log.add_link("radio_down:", static_cast<std::uint32_t>(n));
  }
  for (std::size_t c = 0; c < cell_.size(); ++c) {
    cell_[c].link = static_cast<std::int32_t>(log.add_link("cell:", static_cast<std::uint32_t>(c)));
  }
  for (std::size_t k = 0; k < core_.size(); ++k) {
    core_[k].link = static_cast<std::int32_t>(log.add_link("core:", static_cast<std::uint32_t>(k)));
  }
  for (std::size_t r = 0; r < rbc_.size(); ++r) {
    rbc_link_.push_back(static_cast<std::int32_t>(log.add_link("rbc:", static_cast<std::uint32_t>(r))));
    rbc_[r].link = rbc_link_.back();
  }
  for (std::size_t j = 0; j < nodes_; ++j) {
    const auto source = static_cast<NodeId>(j);
    const std::size_t first = topology_.listener_edges_begin(source);
    const auto listeners = topology_.listeners(source);
    for (std::size_t k = 0; k < listeners.size(); ++k) {
      relay_[first + k].link = static_cast<std::int32_t>(
          log.add_link("relay:", static_cast<std::uint32_t>(j), listeners[k]));
    }
  }
}

void GsmrNetwork::attach(NodeId node, Receiver receiver) {
  if (node >= nodes_) throw std::out_of_range("GsmrNetwork::attach: no node " + std::to_string(node));
  receivers_[node] = std::move(receiver);
}

std::uint32_t GsmrNetwork::new_flight() {
  if (!free_flights_.empty()) {
    const std::uint32_t f = free_flights_.back();
    free_flights_.pop_back();
    return f;  // its creator sets what it reads (message, rows, ...), enter_stage the rest
  }
  flights_.emplace_back();
  return static_cast<std::uint32_t>(flights_.size() - 1);
}

void GsmrNetwork::at(core::Time when, std::uint32_t flight,
                     void (GsmrNetwork::*step)(std::uint32_t)) {
  if (when == scheduler_.now()) {
    (this->*step)(flight);
    return;
  }
  scheduler_.schedule_at(
      when, [this, flight, step] { (this->*step)(flight); }, "gsmr delivery",
      core::Phase::delivery);
}

void GsmrNetwork::drop(std::uint32_t f, DropCause cause, std::int32_t link, std::int32_t attack) {
  Flight& fl = flights_[f];
  if (packet_log_ != nullptr) {
    for (std::uint32_t r = 0; r < fl.rows; ++r) {
      packet_log_->drop(fl.first_row + r, scheduler_.now(), cause, link, attack);
    }
  }
  free_flights_.push_back(f);
}

std::uint64_t GsmrNetwork::broadcast(Message message) {
  register_links();
  if (message.source >= nodes_) {
    throw std::out_of_range("GsmrNetwork::broadcast: no node " + std::to_string(message.source));
  }
  message.id = next_id_++;
  message.sent_at = scheduler_.now();
  if (message.size_bytes == 0) message.size_bytes = config_.sizes.bytes(message.kind);
  const auto listeners = topology_.listeners(message.source);
  if (listeners.empty()) return message.id;
  const std::uint32_t f = new_flight();
  Flight& fl = flights_[f];
  fl.message = message;
  fl.rows = static_cast<std::uint32_t>(listeners.size());
  if (packet_log_ != nullptr) fl.first_row = packet_log_->open_copies(message, listeners);
  enter_stage(f, message.source, true);  // false: dropped at entry (already accounted)
  return message.id;
}

void GsmrNetwork::link_enter(std::int32_t link, std::uint64_t copies) {
  if (packet_log_ != nullptr && link != kNoLink) {
    packet_log_->count_link_entry(static_cast<std::uint32_t>(link), copies);
  }
}

void GsmrNetwork::link_transit(std::int32_t link, std::uint64_t copies) {
  if (packet_log_ != nullptr && link != kNoLink) {
    packet_log_->count_link_transit(static_cast<std::uint32_t>(link), copies);
  }
}

void GsmrNetwork::link_pass(std::int32_t link, std::uint64_t copies) {
  if (packet_log_ != nullptr && link != kNoLink) {
    packet_log_->count_link_pass(static_cast<std::uint32_t>(link), copies);
  }
}

// The copies of flight f pass links [0, upto) of their stage and enter link `upto`.
void GsmrNetwork::stage_advance(std::uint32_t f, std::uint32_t upto) {
  const Flight& fl = flights_[f];
  for (std::uint32_t k = 0; k < upto; ++k) {
    link_pass(fl.links[k], fl.rows);
    link_enter(fl.links[k + 1], fl.rows);
  }
}

std::optional<std::int32_t> GsmrNetwork::jammed(const Element& el, core::Time from, core::Time to) {
  std::optional<std::int32_t> hit;
  if (el.jam == 0) return hit;
  for (std::size_t w : jam_windows_[el.jam - 1]) {
    const AttackWindow& win = windows_[w];
    if (win.start <= to && win.end > from && jam_stream_.bernoulli(win.loss_probability) && !hit) {
      hit = attack_log_index_[w];
    }
  }
  return hit;
}

// Chooses the serving cell and core link, checks the elements, draws the channel and offers the
// message to the stage's FIFO. Returns false (after dropping) if the stage cannot be entered.
bool GsmrNetwork::enter_stage(std::uint32_t f, NodeId train, bool uplink) {
  const core::Time now = scheduler_.now();
  Element& radio = radio_[train];
  Flight& fl = flights_[f];
  fl.entered = now;
  fl.links[0] = radio_link_base_ == kNoLink
                    ? kNoLink
                    : radio_link_base_ + 2 * static_cast<std::int32_t>(train) + (uplink ? 0 : 1);
  fl.links[1] = fl.links[2] = kNoLink;
  link_enter(fl.links[0], fl.rows);  // before any check that may drop the copies on it
  if (radio.denied > 0) {
    drop(f, DropCause::attack, fl.links[0], radio.attack);
    return false;
  }
  if (!gap_until_.empty() && now < gap_until_[train]) {  // handover interruption
    drop(f, DropCause::loss, fl.links[0], kNoAttack);
    return false;
  }
  Element* cell = nullptr;
  for (std::uint32_t c : cells_of_[train].cells()) {
    if (cell_[c].denied == 0) {
      cell = &cell_[c];
      break;
    }
  }
  if (cell == nullptr) {
    const Element& first = cell_[cells_of_[train].cells().front()];
    fl.links[1] = first.link;
    stage_advance(f, 1);
    drop(f, DropCause::attack, first.link, first.attack);
    return false;
  }
  fl.links[1] = cell->link;
  Element* core_link = nullptr;
  for (std::uint32_t k : core_links_of_[rbc_of(train)]) {
    if (core_[k].denied == 0) {
      core_link = &core_[k];
      break;
    }
  }
  if (core_link == nullptr) {
    const Element& first = core_[core_links_of_[rbc_of(train)].front()];
    fl.links[2] = first.link;
    stage_advance(f, 2);
    drop(f, DropCause::attack, first.link, first.attack);
    return false;
  }
  fl.links[2] = core_link->link;
  fl.n_elements = 3;
  fl.elements[0] = &radio;
  fl.elements[1] = cell;
  fl.elements[2] = core_link;
  for (int e = 0; e < 3; ++e) fl.epochs[e] = fl.elements[e]->epoch;
  std::vector<ChannelState>& channels = uplink ? up_channel_ : down_channel_;
  fl.lost = false;
  core::Time extra = core::Time::zero();
  if (!channels.empty()) {  // empty: an ideal channel, which would draw nothing
    fl.lost = channels[train].lose(now);
    extra = channels[train].extra_delay();
  }
  core::Time arrival = now + config_.radio_delay;  // a trivial FIFO (see up_trivial_)
  if (!(uplink ? up_trivial_ : down_trivial_)) {
    FifoLink& fifo = uplink ? up_fifo_[train] : down_fifo_[train];
    const auto admitted =
        fifo.offer(now, std::uint64_t{fl.message.size_bytes} + config_.framing_overhead_bytes, extra);
    if (!admitted) {
      drop(f, DropCause::queue, fl.links[0], kNoAttack);
      return false;
    }
    arrival = admitted->arrival;
  }
  const core::Time exit = arrival + config_.core_latency;
  if (uplink) {
    at(exit, f, &GsmrNetwork::uplink_exit);
  } else {
    deliveries_.add(exit, f);  // the final delivery: always an event (of a batch)
  }
  return true;
}

bool GsmrNetwork::check_exit(std::uint32_t f) {
  const core::Time now = scheduler_.now();
  const Flight& fl = flights_[f];  // stage_advance and drop add no flight: stays valid
  std::uint32_t jams = 0;          // any jamming window on an element (rare: most have none)
  for (std::uint32_t e = 0; e < fl.n_elements; ++e) {
    const Element& el = *fl.elements[e];
    if (el.denied > 0 || el.epoch != fl.epochs[e]) {
      stage_advance(f, e);
      drop(f, DropCause::attack, fl.links[e], el.attack);
      return false;
    }
    jams |= el.jam;
  }
  // Jamming over the whole occupancy [entry, exit]; every overlapping window is drawn.
  if (jams != 0) {
    std::uint32_t jam_at = 3;
    std::int32_t jam_attack = kNoAttack;
    for (std::uint32_t e = 0; e < fl.n_elements; ++e) {
      const auto hit = jammed(*fl.elements[e], fl.entered, now);
      if (hit && jam_at == 3) {
        jam_at = e;
        jam_attack = *hit;
      }
    }
    if (jam_at < 3) {
      stage_advance(f, jam_at);
      drop(f, DropCause::loss, fl.links[jam_at], jam_attack);
      return false;
    }
  }
  if (fl.lost) {
    drop(f, DropCause::loss, fl.links[0], kNoAttack);
    return false;
  }
  // Delivered: the radio link was entered at the stage entry; cell and core link are entered and
  // passed now.
  link_pass(fl.links[0], fl.rows);
  link_transit(fl.links[1], fl.rows);
  link_transit(fl.links[2], fl.rows);
  return true;
}

void GsmrNetwork::uplink_exit(std::uint32_t f) {
  if (!check_exit(f)) return;
  const std::uint32_t rbc = rbc_of(flights_[f].message.source);
  flights_[f].rbc = rbc;  // the source may be handed to another RBC while the copies wait
  const std::int32_t rbc_link = rbc_link_.empty() ? kNoLink : rbc_link_[rbc];
  link_enter(rbc_link, flights_[f].rows);
  if (rbc_[rbc].denied > 0) {
    drop(f, DropCause::attack, rbc_link, rbc_[rbc].attack);
    return;
  }
  core::Time arrival = scheduler_.now() + config_.rbc_processing;  // a trivial FIFO
  if (!rbc_trivial_) {
    const auto admitted = rbc_fifo_[rbc].offer(scheduler_.now(), 0, config_.rbc_service);
    if (!admitted) {
      drop(f, DropCause::queue, rbc_link, kNoAttack);
      return;
    }
    arrival = admitted->arrival;
  }
  at(arrival, f, &GsmrNetwork::rbc_exit);
}

void GsmrNetwork::rbc_exit(std::uint32_t f) {
  const NodeId source = flights_[f].message.source;
  const auto listeners = topology_.listeners(source);
  const std::size_t first_edge = topology_.listener_edges_begin(source);
  const std::uint32_t rbc_index = flights_[f].rbc;
  const Element& rbc = rbc_[rbc_index];
  if (rbc.denied > 0) {  // went down while the copies waited in its queue
    drop(f, DropCause::attack, rbc.link, rbc.attack);
    return;
  }
  link_pass(rbc_link_.empty() ? kNoLink : rbc_link_[rbc_index], flights_[f].rows);
  const core::Time now = scheduler_.now();
  for (std::size_t k = 0; k < listeners.size(); ++k) {
    const NodeId dest = listeners[k];
    const std::uint32_t d = new_flight();  // may reallocate flights_: index again below
    Flight& down = flights_[d];
    down.message = flights_[f].message;
    down.message.destination = dest;
    down.destination = dest;
    down.first_row = flights_[f].first_row + k;
    down.rows = 1;
    const Element& relay = relay_[first_edge + k];
    if (relay.denied == 0 && relay.jam == 0) {  // nothing can drop it here
      link_transit(relay.link, 1);
    } else {
      link_enter(relay.link, 1);
      if (relay.denied > 0) {
        drop(d, DropCause::attack, relay.link, relay.attack);
        continue;
      }
      if (const auto hit = jammed(relay, now, now)) {
        drop(d, DropCause::loss, relay.link, *hit);
        continue;
      }
      link_pass(relay.link, 1);
    }
    if (rbc_of(dest) != rbc_index) {
      at(now + config_.rbc_interconnect_latency, d, &GsmrNetwork::downlink_start);
    } else {
      downlink_start(d);
    }
  }
  free_flights_.push_back(f);
}

void GsmrNetwork::downlink_start(std::uint32_t f) { enter_stage(f, flights_[f].destination, false); }

void GsmrNetwork::downlink_exit(std::uint32_t f) {
  if (!check_exit(f)) return;
  const Flight& fl = flights_[f];
  if (packet_log_ != nullptr) packet_log_->deliver(fl.first_row, scheduler_.now());
  const Message copy = fl.message;
  free_flights_.push_back(f);
  if (receivers_[copy.destination]) receivers_[copy.destination](copy);
}

GsmrNetwork::Element& GsmrNetwork::element(const AttackTarget& t) {
  if (t.kind == TargetKind::relay && t.a < nodes_ && t.b < nodes_ &&
      !topology_.edge_index(t.a, t.b)) {
    return off_edge_relays_[{t.a, t.b}];
  }
  return const_cast<Element&>(static_cast<const GsmrNetwork*>(this)->element(t));
}

const GsmrNetwork::Element& GsmrNetwork::element(const AttackTarget& t) const {
  switch (t.kind) {
    case TargetKind::radio:
      if (t.a < radio_.size()) return radio_[t.a];
      break;
    case TargetKind::cell:
      if (t.a < cell_.size()) return cell_[t.a];
      break;
    case TargetKind::core_link:
      if (t.a < core_.size()) return core_[t.a];
      break;
    case TargetKind::rbc:
      if (t.a < rbc_.size()) return rbc_[t.a];
      break;
    case TargetKind::relay:
      if (t.a < nodes_ && t.b < nodes_) {
        if (const auto e = topology_.edge_index(t.a, t.b)) return relay_[*e];
        const auto off = off_edge_relays_.find({t.a, t.b});
        return off != off_edge_relays_.end() ? off->second : idle_relay_;
      }
      break;
  }
  throw std::out_of_range("gsmr: no element " + to_string(t) + " in this network");
}

bool GsmrNetwork::denied(const AttackTarget& target) const { return element(target).denied > 0; }

std::size_t GsmrNetwork::schedule_attacks(const std::vector<AttackWindow>& windows) {
  register_links();
  const std::size_t first = windows_.size();
  for (const AttackWindow& w : windows) {
    (void)element(w.target);  // validates the target now, not at the onset
    if (!(w.start < w.end)) {
      throw std::invalid_argument("gsmr: attack on " + to_string(w.target) +
                                  " has start >= end (" + w.start.to_string() + " s, " +
                                  w.end.to_string() + " s)");
    }
    if (!(w.loss_probability > 0.0 && w.loss_probability <= 1.0)) {
      throw std::invalid_argument("gsmr: attack loss_probability must be in (0, 1]");
    }
    const std::size_t a = windows_.size();
    windows_.push_back(w);
    AttackRow row;
    row.target = to_string(w.target);
    row.start = w.start;
    row.end = w.end;
    row.loss_probability = w.loss_probability;
    row.failure = w.failure;  // the packet log counts its drops with cause failure
    row.classification = w.loss_probability < 1.0 ? AttackClass::jamming : AttackClass::maintenance;
    attacks_.push_back(row);
    judgements_.emplace_back();  // sized once it cuts someone off
    cutting_at_.push_back(kNotCutting);
    if (w.loss_probability < 1.0) {
      Element& el = element(w.target);
      if (el.jam == 0) {
        jam_windows_.emplace_back();
        el.jam = static_cast<std::uint32_t>(jam_windows_.size());
      }
      jam_windows_[el.jam - 1].push_back(a);
    }
    attack_log_index_.push_back(
        packet_log_ != nullptr ? static_cast<std::int32_t>(packet_log_->add_attack(row)) : kNoAttack);
    scheduler_.schedule_at(w.start, [this, a] { onset(a); }, "attack onset", core::Phase::link_state);
    scheduler_.schedule_at(w.end, [this, a] { finish(a); }, "attack end", core::Phase::link_state);
  }
  return first;
}

void GsmrNetwork::onset(std::size_t a) {
  const AttackWindow& w = windows_[a];
  if (w.loss_probability < 1.0) return;  // jamming: applied per copy from windows_ (jammed())
  Element& el = element(w.target);
  if (el.denied++ == 0) ++el.epoch;
  if (w.failure) ++el.failed;
  el.attack = attack_log_index_[a];
  reach_dirty_ = true;
  active_on_[&el].push_back(a);
  ++active_denials_;
  reclassify();
}

void GsmrNetwork::finish(std::size_t a) {
  const AttackWindow& w = windows_[a];
  if (w.loss_probability < 1.0) return;
  Element& el = element(w.target);
  --el.denied;
  if (w.failure) --el.failed;
  reach_dirty_ = true;
  if (judgements_[a].cutting_count > 0) {
    for (std::size_t i = 1; i < nodes_; ++i) {
      if (!is_leader_[i]) close_interval(a, static_cast<NodeId>(i));
    }
  }
  const auto on = active_on_.find(&el);
  on->second.erase(std::find(on->second.begin(), on->second.end(), a));
  if (on->second.empty()) active_on_.erase(on);
  --active_denials_;
  publish(a);
  judgements_[a] = Judgement{};  // nothing cuts any more; free the per-node state
  reclassify();
}

// Closes window a's cut-off interval of follower i at now (kept if of positive length).
void GsmrNetwork::close_interval(std::size_t a, NodeId i) {
  Judgement& j = judgements_[a];
  if (j.cutting.empty() || !j.cutting[i]) return;
  j.cutting[i] = false;
  if (j.since[i] < scheduler_.now()) {
    attacks_[a].cut_off_intervals.push_back(AttackRow::CutOff{i, j.since[i], scheduler_.now()});
  }
  if (--j.cutting_count == 0) {  // leaves cutting_ (swap with the last)
    const std::size_t at = cutting_at_[a];
    cutting_at_[cutting_.back()] = at;
    cutting_[at] = cutting_.back();
    cutting_.pop_back();
    cutting_at_[a] = kNotCutting;
  }
}

// Re-judges the active denial windows at a link-state change (see CLASSIFICATION).
//
// WHICH WINDOWS. reach() reads an element only if some train uses it now: the radio of each
// train, the cells covering it, its RBC and that RBC's core links, the relay of each topology
// edge. Let e be an element none of them is. Then reach() with e removed (or with e's own
// failure not counted) reads exactly what it reads without: for a window x on e, `with` and
// `without` both equal the baseline, x cuts nobody off now. So a window on such an element that
// cuts nobody off already (not in cutting_) keeps its judgement: only the windows on used
// elements and those in cutting_ are re-judged, which gives the same judgements as re-judging
// all. (A cell of a line covering no train now is such an element.)
//
// SHARED SEARCHES. For a window x on e, `with` removes e and B(t) (every element with a failure
// window), whether x is a failure or not: e is removed anyway, and x's own failure only adds e.
// `without` is the baseline for an attack, and B(t) with e's failure windows other than x
// removed for a failure window x: e stays in iff e has another active failure window, the same
// for every failure window on e. Both depend on e only: one search each per element.
void GsmrNetwork::reclassify() {
  std::vector<const Element*> elements;  // with an active denial window and to be re-judged
  const auto consider = [&elements](const Element& el) {
    if (el.denied > 0) elements.push_back(&el);
  };
  for (std::size_t n = 0; n < nodes_; ++n) {
    consider(radio_[n]);
    for (std::uint32_t c : cells_of_[n].cells()) consider(cell_[c]);
    const std::uint32_t r = rbc_of(static_cast<NodeId>(n));
    consider(rbc_[r]);
    for (std::uint32_t k : core_links_of_[r]) consider(core_[k]);
  }
  for (const Element& relay : relay_) consider(relay);
  for (std::size_t a : cutting_) elements.push_back(&element(windows_[a].target));
  if (elements.empty()) return;
  // Each element once. Their order only orders independent judgements (each writes its own row).
  std::sort(elements.begin(), elements.end(), std::less<>());  // a total order over any pointers
  elements.erase(std::unique(elements.begin(), elements.end()), elements.end());
  const auto failed_only = [](const Element& el) { return el.failed > 0; };
  const std::vector<bool> baseline = reach(failed_only);
  for (const Element* target : elements) {
    const std::vector<std::size_t>& windows = active_on_.at(target);  // judge() leaves it alone
    const std::vector<bool> with =
        reach([target](const Element& el) { return el.failed > 0 || &el == target; });
    std::optional<std::vector<bool>> without_failure;  // for a failure window on target
    for (std::size_t a : windows) {
      if (!windows_[a].failure) {
        judge(a, baseline, with);
        continue;
      }
      if (!without_failure) {
        without_failure = reach([target](const Element& el) { return el.failed - (&el == target) > 0; });
      }
      judge(a, *without_failure, with);
    }
  }
}
void GsmrNetwork::judge(std::size_t a, const std::vector<bool>& without, const std::vector<bool>& with) {
  const core::Time now = scheduler_.now();
  Judgement& j = judgements_[a];
  bool changed = false;
  for (std::size_t i = 1; i < nodes_; ++i) {
    if (is_leader_[i]) continue;
    const bool cut = without[i] && !with[i];
    if (cut == (!j.cutting.empty() && j.cutting[i])) continue;
    changed = true;
    if (cut) {
      if (j.cutting.empty()) {
        j.cutting.assign(nodes_, false);
        j.since.assign(nodes_, core::Time::zero());
      }
      j.cutting[i] = true;
      j.since[i] = now;
      if (j.cutting_count++ == 0) {
        cutting_at_[a] = cutting_.size();
        cutting_.push_back(a);
      }
    } else {
      close_interval(a, static_cast<NodeId>(i));
    }
  }
  if (changed) publish(a);
}

// Derives cut_off and the classification of window a from its intervals and copies them to the
// packet log.
void GsmrNetwork::publish(std::size_t a) {
  AttackRow& row = attacks_[a];
  if (windows_[a].loss_probability < 1.0) return;
  row.cut_off.clear();
  const Judgement& j = judgements_[a];
  if (!row.cut_off_intervals.empty() || j.cutting_count > 0) {  // else it cuts nobody off
    std::vector<bool> any(nodes_, false);
    for (const AttackRow::CutOff& c : row.cut_off_intervals) any[c.follower] = true;
    for (std::size_t i = 1; i < nodes_ && j.cutting_count > 0; ++i) any[i] = any[i] || j.cutting[i];
    for (std::size_t i = 1; i < nodes_; ++i) {
      if (any[i] && !is_leader_[i]) row.cut_off.push_back(static_cast<NodeId>(i));
    }
  }
  row.classification = row.cut_off.empty() ? AttackClass::maintenance : AttackClass::interruption;
  if (packet_log_ != nullptr && attack_log_index_[a] != kNoAttack) {
    AttackRow& logged = packet_log_->attack(static_cast<std::uint32_t>(attack_log_index_[a]));
    logged.cut_off = row.cut_off;
    logged.classification = row.classification;
    logged.cut_off_intervals = row.cut_off_intervals;
  }
}

// Followers (and the leader) reachable from the leader when the elements for which down(el) holds
// are removed: BFS from 0 over topology edges j -> i whose radios, some covering cell, some core
// link of their RBC and the relay j -> i are up.
template <class Down>
std::vector<bool> GsmrNetwork::reach(const Down& down, std::vector<bool>* node_up) const {
  ++reach_searches_;
  std::vector<bool> ok(nodes_, false);
  for (std::size_t n = 0; n < nodes_; ++n) {
    if (down(radio_[n])) continue;
    bool cell_ok = false;
    for (std::uint32_t c : cells_of_[n].cells()) cell_ok = cell_ok || !down(cell_[c]);
    bool core_ok = false;
    for (std::uint32_t k : core_links_of_[rbc_of(static_cast<NodeId>(n))]) {
      core_ok = core_ok || !down(core_[k]);
    }
    ok[n] = cell_ok && core_ok && !down(rbc_[rbc_of(static_cast<NodeId>(n))]);
  }
  if (node_up != nullptr) *node_up = ok;
  std::vector<bool> reached(nodes_, false);
  std::vector<NodeId> frontier;
  for (NodeId l : config_.leaders) {  // one search from every platoon's leader
    if (ok[l]) {
      reached[l] = true;
      frontier.push_back(l);
    }
  }
  while (!frontier.empty()) {
    const NodeId j = frontier.back();
    frontier.pop_back();
    const auto listeners = topology_.listeners(j);
    const Element* relays = relay_.data() + topology_.listener_edges_begin(j);
    for (std::size_t k = 0; k < listeners.size(); ++k) {
      const NodeId i = listeners[k];
      if (!reached[i] && ok[i] && !down(relays[k])) {
        reached[i] = true;
        frontier.push_back(i);
      }
    }
  }
  return reached;
}

// The ground truth under every active denial; recomputed only after a link-state change.
const std::vector<bool>& GsmrNetwork::reachable() const {
  if (reach_dirty_) {
    reach_cache_ = reach([](const Element& el) { return el.denied > 0; }, &node_up_cache_);
    reach_dirty_ = false;
  }
  return reach_cache_;
}

bool GsmrNetwork::reaches_leader(NodeId follower) const {
  if (follower >= nodes_) throw std::out_of_range("gsmr: no follower " + std::to_string(follower));
  return reachable()[follower];
}

bool GsmrNetwork::link_up(NodeId from, NodeId to) const {
  if (from >= nodes_ || to >= nodes_) {
    throw std::out_of_range("gsmr: no link " + std::to_string(from) + " -> " + std::to_string(to));
  }
  reachable();  // refreshes node_up_cache_
  if (!node_up_cache_[from] || !node_up_cache_[to]) return false;
  const auto e = topology_.edge_index(from, to);
  return e && relay_[*e].denied == 0;  // a node that does not listen to `from` gets nothing
}

std::vector<NodeId> GsmrNetwork::cut_off_followers() const {
  const std::vector<bool>& r = reachable();
  std::vector<NodeId> out;
  for (std::size_t i = 1; i < nodes_; ++i) {
    if (!r[i] && !is_leader_[i]) out.push_back(static_cast<NodeId>(i));
  }
  return out;
}

core::Time GsmrNetwork::nominal_delay(NodeId from, NodeId to, MessageKind kind) const {
  const std::uint64_t bytes = std::uint64_t{config_.sizes.bytes(kind)} + config_.framing_overhead_bytes;
  const core::Time hop = serialization_time(bytes, config_.radio_rate_bps) + config_.radio_delay +
                         config_.core_latency;
  core::Time total = hop + config_.rbc_service + config_.rbc_processing + hop;
  if (rbc_of(from) != rbc_of(to)) total += config_.rbc_interconnect_latency;
  return total;
}

}  // namespace railcosim::net
