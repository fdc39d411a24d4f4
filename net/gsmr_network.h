#pragma once
// The realistic GSM-R / RBC delivery model (paper, section 2.3 and Fig. 1-2).
//
// NODE GRAPH. Trains 0..N (0 = leader) each have one onboard radio. GSM-R cells (base stations)
// cover sets of trains; a train is served by the first working cell that covers it (two cells =
// redundant coverage). Cells reach the GSM-R core, which reaches each RBC over one or more core
// links (two = redundant core). Each train is handled by one RBC; RBCs are interconnected by
// wired, reliable links (Remark 2). The RBC relays a train's message to every train that listens
// to it in the Topology (a_ij, a_i0).
//
// PATH AND DELIVERY TIME of a message of s bytes from train j to listener i, with B = s + framing
// overhead bytes, R the radio data rate:
//   uplink:   radio FIFO of j (wait q_up) + B*8/R + X_up + radio_delay + core_latency
//   RBC:      RBC FIFO (wait q_rbc) + rbc_service + rbc_processing   [+ rbc_interconnect if the
//             two trains are handled by different RBCs]
//   downlink: downlink FIFO of i (wait q_dn) + B*8/R + X_dn + radio_delay + core_latency
// X_up, X_dn: random extra service time (channel config). Without queueing and impairments the
// total is nominal_delay(). FIFO capacities are finite; an arrival to a full FIFO is dropped
// (cause queue). See net/fifo_link.h for the exact FIFO rule (validated against ns-3).
//
// IN-FLIGHT RULE FOR ATTACKS (one rule for denial and jamming). A copy occupies the elements of
// a radio stage (the train's radio, the serving cell, the core link) over the closed interval
// [stage entry, stage exit]; it occupies the RBC relay of its pair (j -> i) at the single instant
// the RBC forwards it. A denial window [s, e) drops it (cause attack) if the window overlaps its
// occupancy: the element is denied at entry, at exit, or at any instant in between (an element
// that went down and up again in between still kills it; an epoch counter catches that). A
// jamming window [s, e) with probability p is applied once per copy and element whose occupancy
// it overlaps (s <= exit and e > entry): the copy is lost with probability p (cause loss, charged
// to that jamming interval). Messages already delivered stay delivered. The serving cell and core
// link are chosen at stage entry (no hand-over mid-stage). Channel impairments (Bernoulli, GE,
// interference periods) are a property of the transmission: drawn at stage entry; such a loss is
// reported at stage exit (the message still occupies the FIFO: it was transmitted, but
// corrupted). If a copy is both jammed and channel-lost, the jamming interval is charged.
//
// ACCOUNTING PER LINK (net/packet_log.h). A stage's links are, in order, the radio FIFO
// (radio_up:i / radio_down:i), the serving cell (cell:c) and the core link (core:k). A copy enters
// the radio link at stage entry, before any check; at the stage exit (or at the entry if a denial
// or a full FIFO is found there) it passes the links before the one that drops it, enters and is
// dropped on that one, and never enters the later ones; a delivered stage passes all three. The
// RBC FIFO (rbc:r) is entered at the uplink exit and passed when the RBC forwards; the relay link
// (relay:j->i) is entered and passed (or dropped on) at the forwarding instant. All per copy.
//
// CLASSIFICATION (paper, section 3.1: maintenance vs interruption attacks). Let B(t) be the set
// of elements denied at t by *failure* windows (AttackWindow::failure: outages that are not
// attacks) other than the interval under judgement. An interval x on element e cuts follower i
// off at t (t in [x.start, x.end)) if i reaches the leader in the graph of working links with
// only B(t) removed, and does not once e is removed as well. Every other attack is ignored: each
// interval is judged by itself, so an attack on a train's only cell is an interruption even while
// another attack already denies that train's radio, and two attacks on the two cells of a
// redundantly covered train are both maintenance (the train is cut off meanwhile: the ground
// truth reaches_leader() says so; no single interval is charged with it). The judgement is
// re-evaluated at every link-state change (each onset and end of any denial or failure window),
// and AttackRow::cut_off_intervals records, per follower, the intervals of positive length during
// which x cut it off; cut_off lists those followers; interruption iff it is non-empty, else
// maintenance (jamming windows are classified jamming). A follower x cuts off is also truly cut
// off then (reaches_leader() is false), so these intervals are ground truth attributable to x.
//
// EVENTS. Stage exits are engine events in Phase::delivery; attack onsets/ends in
// Phase::link_state (schedule_attacks). A stage of zero duration is passed through within the
// same event, and the final delivery always runs as its own Phase::delivery event would, so the
// ideal configuration reproduces IdealNetwork delivery for delivery. Final deliveries scheduled
// back to back at one instant share one engine event (net/delivery_batches.h), which keeps that
// order exactly.
//
// SEVERAL PLATOONS, MOVING TRAINS (net/line_handover.h). GsmrConfig::leaders lists the leaders
// of several consensus groups sharing the network (node ids allocated per platoon; the topology
// is the union of the platoons' topologies, no edge between platoons): reachability starts from
// every leader, and leaders are never counted as cut off. serve(), set_rbc() and set_gap() change
// a train's covering cells, its supervising RBC and a radio gap (handover interruption: every
// copy entering a radio stage of that train before the gap ends is dropped, cause loss, on its
// radio link) while the run goes on; a copy already in a stage keeps what it chose at entry.
// An RBC is an element too (AttackTarget::rbc): denied, it neither accepts a copy at the uplink
// exit nor forwards one (dropped on rbc:<r>), and its trains do not reach their leader.
//
// COST. Set-up and memory are O(N + E + cells' coverage) (E = topology edges): one relay element
// per edge j -> i, indexed by the topology's edge index. reaches_leader() and cut_off_followers()
// read a reachability cache, rebuilt by one O(N + E) search after a link-state change.
// Reclassification at a link-state change re-judges only the active denial windows on elements
// some train uses now (its radio, its cells, its RBC and that RBC's core links, the relays) and
// those still cutting someone off: a window on any other element (a cell covering no train) cuts
// nobody off, exactly (see reclassify()). It costs O(N + E + coverage) to find them, one search
// for the baseline and one (two with a failure window) per distinct element among them, nothing
// for the other windows: a section attack on a line's C cells (2C onsets and ends, all but a few
// cells covering no train) costs O(C * (N + E)), where judging every active window at every
// change cost O(C^2 * (N + E)) (reach_searches() counts the searches).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/random_stream.h"
#include "core/scheduler.h"
#include "net/attack.h"
#include "net/channel.h"
#include "net/delivery_batches.h"
#include "net/delivery_model.h"
#include "net/fifo_link.h"
#include "net/packet_log.h"
#include "net/topology.h"

namespace railcosim::net {

// ETCS-like message sizes: size = ceil((header_bits + payload_bits(kind)) / 8) + safety_bytes.
// Defaults (docs/sources.md §6): Message 136 header 74 bits (NID_MESSAGE, L_MESSAGE, T_TRAIN,
// NID_ENGINE) + Packet 0 position report 114 bits = 24 octets, + Euroradio safety layer 1 header
// octet + 8-octet MAC = 33 bytes for a state sample or an estimate. Identification: header +
// NID_PACKET 8 + L_PACKET 13 + a 32-bit value = 127 bits -> 16 octets + 9 = 25 bytes.
struct MessageSizes {
  std::uint32_t header_bits = 74;
  std::uint32_t state_sample_bits = 114;
  std::uint32_t estimate_bits = 114;
  std::uint32_t identification_bits = 53;
  std::uint32_t safety_bytes = 9;
  std::uint32_t bytes(MessageKind kind) const;
};

struct CellConfig {
  std::vector<NodeId> covers;  // trains (0 = leader) in this cell's coverage
};

struct CoreLinkConfig {
  std::uint32_t rbc = 0;  // the RBC this core link reaches
};

struct GsmrConfig {
  // Radio (GSM-R CSD bearer), per train and direction.
  std::uint64_t radio_rate_bps = 4800;       // ETCS CSD user rate, SUBSET-037 Annex E [N1]; 0 = unlimited
  std::uint32_t framing_overhead_bytes = 6;  // HDLC flag+address+control+FCS(2)+flag (engineering)
  core::Time radio_delay = core::milliseconds(250);  // fixed bearer latency per hop, excl. serialization
  std::uint32_t radio_queue_capacity = 16;   // messages waiting per radio FIFO; FifoLink::kUnlimited
  ChannelConfig uplink;
  ChannelConfig downlink;
  // Ground network.
  core::Time core_latency = core::milliseconds(10);  // cell -> core -> RBC (wired), per direction
  core::Time rbc_service = core::milliseconds(1);    // RBC FIFO server time per message
  core::Time rbc_processing = core::milliseconds(500);  // RBC processing latency [sources.md §6, low]
  std::uint32_t rbc_queue_capacity = 256;
  core::Time rbc_interconnect_latency = core::milliseconds(5);  // RBC-RBC wired link
  MessageSizes sizes;
  // Layout. Empty cells: one cell covering every train. Empty core_links: one per RBC.
  // Empty rbc_of: every train handled by RBC 0.
  std::vector<CellConfig> cells;
  std::vector<CoreLinkConfig> core_links;
  std::vector<std::uint32_t> rbc_of;
  // RBCs (0: max(rbc_of) + 1). More than rbc_of uses: RBC areas no train starts in (a line).
  std::uint32_t rbc_count = 0;
  // The leaders of the consensus groups (empty: {0}, one platoon). See SEVERAL PLATOONS.
  std::vector<NodeId> leaders;
  std::string stream_prefix = "gsmr";  // random streams "<prefix>/up/<i>", "<prefix>/down/<i>", ...

  // Instant, lossless, unlimited: reproduces IdealNetwork.
  static GsmrConfig ideal();
  // The defaults above plus SUBSET-093 interference / error-free periods (InterferenceProcess
  // defaults) and extra delay (exponential, mean 35 ms) on both directions. One radio hop of a
  // 30-byte block (+ 6 framing bytes) then takes 60 + 250 + 10 ms + Exp(35 ms): <= 0.5 s for
  // 99.42 % (SUBSET-093: 99 %); test RealisticOneWayDelayOfA30ByteBlockMeetsSubset093.
  static GsmrConfig realistic();
  // trains 0..n_nodes-1 and n_nodes + 1 cells: cell k covers trains k-1 and k, so every train is
  // covered by two cells (interleaved redundant coverage, sources.md §6 [M4-M6]).
  static std::vector<CellConfig> interleaved_cells(std::size_t n_nodes);
  static std::vector<CellConfig> single_cell(std::size_t n_nodes);
};

class GsmrNetwork final : public DeliveryModel {
 public:
  // Throws std::invalid_argument for an inconsistent layout (a train no cell covers, an RBC with
  // no core link, ...). Random streams come from `streams` by name (see GsmrConfig).
  GsmrNetwork(core::Scheduler& scheduler, const core::RandomStreams& streams, Topology topology,
              GsmrConfig config);
  GsmrNetwork(const GsmrNetwork&) = delete;
  GsmrNetwork& operator=(const GsmrNetwork&) = delete;

  void attach(NodeId node, Receiver receiver) override;
  // A message with size_bytes == 0 gets config().sizes.bytes(kind).
  std::uint64_t broadcast(Message message) override;
  bool reaches_leader(NodeId follower) const override;
  // O(1) after the same cached search as reaches_leader(), plus the edge lookup.
  bool link_up(NodeId from, NodeId to) const override;

  // Schedules every window as two Phase::link_state events (onset, end). Call set_packet_log()
  // first if the intervals should appear in the log. Returns the first attack index.
  std::size_t schedule_attacks(const std::vector<AttackWindow>& windows);
  // Intervals scheduled so far, with their classification so far (final once they ended).
  const std::vector<AttackRow>& attacks() const { return attacks_; }
  bool denied(const AttackTarget& target) const;
  // Followers currently cut off from the leader's information (ground truth). O(1) per
  // reaches_leader() and O(N) here, after one O(N + E) search per link-state change.
  std::vector<NodeId> cut_off_followers() const;

  // Delivery time j -> i with empty queues and no impairments (the formula in the header).
  core::Time nominal_delay(NodeId from, NodeId to, MessageKind kind) const;
  const GsmrConfig& config() const { return config_; }
  const Topology& topology() const { return topology_; }

  // --- moving trains (net/line_handover.h) ------------------------------------------------
  // The cells covering `node`, in preference order (the first working one serves). Not empty.
  void serve(NodeId node, std::vector<std::uint32_t> cells);
  // The RBC that handles `node` from now on.
  void set_rbc(NodeId node, std::uint32_t rbc);
  // `node` can neither send nor receive over the radio before `until` (a handover interruption).
  void set_gap(NodeId node, core::Time until);
  std::uint32_t rbc_of(NodeId n) const { return config_.rbc_of[n]; }
  std::span<const std::uint32_t> cells_of(NodeId n) const { return cells_of_[n].cells(); }
  std::size_t rbc_count() const { return rbc_.size(); }
  std::size_t cell_count() const { return cell_.size(); }
  std::size_t node_count() const { return nodes_; }
  // Reachability searches run so far (classification and ground truth): what COST bounds.
  std::uint64_t reach_searches() const { return reach_searches_; }

 private:
  // One per train, cell, core link, RBC and topology edge: 24 B (issue 12, scale), the rare
  // jamming windows on it kept aside.
  struct Element {
    int denied = 0;                   // active denial windows (attacks and failures)
    int failed = 0;                   // of which failure windows (the classification baseline)
    // Incremented at each onset of denial. 32 bits: a stage is fooled only if exactly 2^32 onsets
    // on one element fall inside it.
    std::uint32_t epoch = 0;
    std::int32_t attack = kNoAttack;  // log index of the attack that denied it last
    std::int32_t link = kNoLink;      // log link index
    std::uint32_t jam = 0;            // 1 + index into jam_windows_; 0: no jamming window on it
  };
  // Classification state of one window (see CLASSIFICATION); sized per node once the window cuts
  // someone off (empty: cuts nobody), freed at its end.
  struct Judgement {
    std::vector<bool> cutting;      // per node: cut off by this window alone right now
    std::vector<core::Time> since;  // start of the current cut-off interval
    std::size_t cutting_count = 0;  // true entries of `cutting`
  };
  // A node's covering cells: up to two inline (a train sees one or two cells), more on the heap;
  // 24 B where a std::vector and its heap block took 56 (issue 12, scale).
  class CellList {
   public:
    void assign(std::span<const std::uint32_t> cells);
    void push_back(std::uint32_t cell);
    std::span<const std::uint32_t> cells() const {
      return {heap_ ? heap_.get() : inline_, size_};
    }

   private:
    std::uint32_t size_ = 0;
    std::uint32_t inline_[2] = {0, 0};
    std::unique_ptr<std::uint32_t[]> heap_;  // set iff size_ > 2
  };
  struct Flight {
    Message message;
    std::size_t first_row = 0;  // packet-log rows: [first_row, first_row + rows)
    std::uint32_t rows = 0;
    NodeId destination = 0;     // downlink stages only
    std::uint32_t rbc = 0;      // the RBC that took the copies at the uplink exit
    std::uint32_t n_elements = 0;
    Element* elements[3] = {nullptr, nullptr, nullptr};
    std::uint32_t epochs[3] = {0, 0, 0};
    std::int32_t links[3] = {kNoLink, kNoLink, kNoLink};  // log links: radio FIFO, cell, core
    core::Time entered;  // stage entry
    bool lost = false;   // channel loss drawn at entry
  };

  void register_links();
  std::uint32_t new_flight();
  // Runs step(flight) at `when`: at once if that is now (a stage of no duration), else as an
  // event. Final deliveries go through deliveries_ instead.
  void at(core::Time when, std::uint32_t flight, void (GsmrNetwork::*step)(std::uint32_t));
  void drop(std::uint32_t flight, DropCause cause, std::int32_t link, std::int32_t attack);
  bool enter_stage(std::uint32_t f, NodeId train, bool uplink);
  bool check_exit(std::uint32_t f);
  void link_enter(std::int32_t link, std::uint64_t copies);
  void link_pass(std::int32_t link, std::uint64_t copies);
  void link_transit(std::int32_t link, std::uint64_t copies);  // enter and pass at once
  void stage_advance(std::uint32_t f, std::uint32_t upto);
  // Draws the jamming windows on `el` overlapping [from, to]; returns the log index (kNoAttack
  // without a log) of the first that hits, nullopt if none. Every overlapping window is drawn.
  std::optional<std::int32_t> jammed(const Element& el, core::Time from, core::Time to);
  void uplink_exit(std::uint32_t f);
  void rbc_exit(std::uint32_t f);
  void downlink_start(std::uint32_t f);
  void downlink_exit(std::uint32_t f);
  // Relay targets j -> i that are no topology edge are valid but carry no traffic: their elements
  // live in off_edge_relays_ (created when first attacked; idle_relay_ until then).
  Element& element(const AttackTarget& target);
  const Element& element(const AttackTarget& target) const;
  void onset(std::size_t attack);
  void finish(std::size_t attack);
  // node_up, if given, receives per node whether its radio, some cell and some core link are up.
  template <class Down>
  std::vector<bool> reach(const Down& down, std::vector<bool>* node_up = nullptr) const;
  const std::vector<bool>& reachable() const;
  void reclassify();
  // Re-judges window a against the reachability `without` it and `with` its element removed.
  void judge(std::size_t a, const std::vector<bool>& without, const std::vector<bool>& with);
  void close_interval(std::size_t a, NodeId i);
  void publish(std::size_t a);

  core::Scheduler& scheduler_;
  Topology topology_;
  GsmrConfig config_;
  std::size_t nodes_;
  std::vector<Receiver> receivers_;
  std::vector<CellList> cells_of_;                         // per node, in cell order
  std::vector<std::vector<std::uint32_t>> core_links_of_;  // per RBC
  // The radio FIFOs, per node; none when trivial (no rate limit, unlimited, ideal channel: the
  // arrival is the offer plus radio_delay), which saves two links per train (issue 12, scale).
  std::vector<FifoLink> up_fifo_, down_fifo_, rbc_fifo_;
  bool up_trivial_ = false, down_trivial_ = false;
  bool rbc_trivial_ = false;  // no service time, unlimited: the arrival is rbc_processing later
  std::vector<ChannelState> up_channel_, down_channel_;  // per node; empty for an ideal channel
  core::RandomStream jam_stream_;
  DeliveryBatches deliveries_;  // the final deliveries (downlink exits)
  std::vector<Element> radio_, cell_, core_, rbc_;
  std::vector<core::Time> gap_until_;  // per node; empty until the first set_gap()
  std::vector<bool> is_leader_;        // per node
  std::vector<Element> relay_;  // per topology edge (Topology::edge_index)
  std::map<std::pair<NodeId, NodeId>, Element> off_edge_relays_;
  Element idle_relay_;  // never denied: what an unattacked off-edge relay reads as
  // Log links: radio_up:n is radio_link_base_ + 2n, radio_down:n the next (kNoLink: none).
  std::int32_t radio_link_base_ = kNoLink;
  std::vector<std::int32_t> rbc_link_;
  std::vector<std::vector<std::size_t>> jam_windows_;  // Element::jam: windows_ indices
  bool links_registered_ = false;
  std::vector<AttackWindow> windows_;
  std::vector<AttackRow> attacks_;
  std::vector<std::int32_t> attack_log_index_;
  std::vector<Judgement> judgements_;
  std::size_t active_denials_ = 0;  // active denial/failure windows
  // The active denial/failure windows (windows_ indices) per element; an element leaves the map
  // when its last one ends.
  std::unordered_map<const Element*, std::vector<std::size_t>> active_on_;
  // Windows with a follower cut off right now (some Judgement::cutting is true), in no order;
  // cutting_at_[a] is a's position in it, kNotCutting if absent.
  std::vector<std::size_t> cutting_;
  std::vector<std::size_t> cutting_at_;
  static constexpr std::size_t kNotCutting = static_cast<std::size_t>(-1);
  std::vector<Flight> flights_;
  std::vector<std::uint32_t> free_flights_;
  mutable std::vector<bool> reach_cache_;
  mutable std::vector<bool> node_up_cache_;  // radio, some cell and some core link up, per node
  mutable bool reach_dirty_ = true;
  mutable std::uint64_t reach_searches_ = 0;
  std::uint64_t next_id_ = 1;
};

}  // namespace railcosim::net
