#pragma once
// Packet accounting for one simulation run: one set of counters that every view (summary.json,
// report, packets.csv) reads, and the per-copy rows that packets.csv is made of.
//
// UNITS.
//   * Counters per sampling instant of every train (and per identification relay opportunity):
//     the event-trigger either suppressed the packet (the paper's "discarded" packet) or the
//     train broadcast it. Only counters are kept (O(1) memory); rows (SampleRow) only if asked
//     for with keep_sample_rows(true), for tests.
//   * A CopyRow per (sent message, listener): the RBC relays a broadcast to every listener, and
//     each copy is delivered (with its latency) or dropped with one cause: attack (it crossed an
//     element denied by an attack), failure (it crossed an element denied by a failure window,
//     AttackRow::failure: an outage that is not an attack), loss (channel impairment or jamming),
//     queue (a full FIFO). A drop on the uplink (before the RBC) drops every copy of the message
//     with the same cause.
// INVARIANT (per sender, per message kind and in total; checked by check()):
//   copies = delivered + dropped_attack + dropped_loss + dropped_queue + dropped_failure + in_flight,
//   samples = suppressed + sent,
// where in_flight > 0 only for copies still inside the network when the run ended.
// PER LINK (also checked by check()), every count is per copy:
//   entered = passed + dropped_attack + dropped_loss + dropped_queue + dropped_failure + in_flight,
// where a link's Counts hold entered in `copies` and passed in `delivered`; a copy is counted as
// entering a link before any check that may drop it there (denial, full FIFO), and exactly once
// as passing it or as dropped on it. With no copy in flight, every link's in_flight is 0.
//
// STREAMING. Copy rows are kept only until drained: drain_resolved() hands every resolved row
// whose predecessors (in open order) are all resolved to a sink and forgets it, so memory is
// bounded by the copies in flight plus the resolved ones behind the oldest in-flight one.
// drain_all() hands the rest (in flight included) at the end of the run. Indices returned by
// open_copy() stay valid for deliver()/drop() until their row is drained. The counters (and
// check()) do not depend on draining.
//
// WHO WRITES WHAT. The fleet (trains/) calls record_sample() at every sampling instant; a
// DeliveryModel given this log (DeliveryModel::set_packet_log) calls open_copy() for each copy it
// sends and then exactly one of deliver() / drop(). The GSM-R model also registers its links and
// attack (and failure) intervals so that drops can be attributed to them. All calls are O(1)
// amortised.
#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <iterator>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/time.h"
#include "net/chunked_fifo.h"
#include "net/message.h"
#include "net/packet_latency.h"

namespace railcosim::net {

// failure: dropped on an element denied by a failure window (AttackRow::failure), not an attack.
enum class DropCause : std::uint8_t { none = 0, attack = 1, loss = 2, queue = 3, failure = 4 };
constexpr std::size_t kDropCauses = 5;  // DropCause values, none included
const char* to_string(DropCause cause);

// How the GSM-R model classified an attack interval at its onset (paper, section 3.1).
enum class AttackClass : std::uint8_t {
  maintenance,   // every follower still reaches the leader's information
  interruption,  // at least one follower newly cut off from the leader
  jamming,       // raises a loss probability; nothing is cut
};
const char* to_string(AttackClass c);

constexpr std::int32_t kNoLink = -1;
constexpr std::int32_t kNoAttack = -1;

struct SampleRow {
  core::Time time;
  NodeId train = 0;
  MessageKind kind = MessageKind::state_sample;
  bool sent = false;             // false: suppressed by the trigger (or by the relay policy)
  std::uint64_t message_id = 0;  // the broadcast id when sent
};

// What a copy carried (the instant its body describes, and the body), on the heap, or nothing:
// what CopyRow::body holds (PacketLog::keep_messages). Inline, a std::optional<MessageBody> and
// the sample time took 80 B of every row, kept or not, and a run holds a slice's worth of rows
// per train (issue 12, scale). Reads as an optional of the body: has_value(), bool, *, ->;
// assigning a body stores a copy (sampled_at 0). Value semantics (a copy copies the body).
class MessageBox {
 public:
  MessageBox() = default;
  MessageBox(const MessageBox& o) : carried_(o.carried_ ? std::make_unique<Carried>(*o.carried_) : nullptr) {}
  MessageBox(MessageBox&&) noexcept = default;
  MessageBox& operator=(const MessageBox& o) {
    if (this != &o) carried_ = o.carried_ ? std::make_unique<Carried>(*o.carried_) : nullptr;
    return *this;
  }
  MessageBox& operator=(MessageBox&&) noexcept = default;
  MessageBox& operator=(MessageBody body) {
    set(core::Time::zero(), std::move(body));
    return *this;
  }
  void set(core::Time sampled_at, MessageBody body) {
    carried_ = std::make_unique<Carried>(Carried{sampled_at, std::move(body)});
  }
  bool has_value() const { return carried_ != nullptr; }
  explicit operator bool() const { return has_value(); }
  const MessageBody& operator*() const { return carried_->body; }
  const MessageBody* operator->() const { return &carried_->body; }
  core::Time sampled_at() const { return carried_ ? carried_->sampled_at : core::Time::zero(); }
  void reset() { carried_.reset(); }

 private:
  struct Carried {
    core::Time sampled_at;
    MessageBody body;
  };
  std::unique_ptr<Carried> carried_;
};

// What every copy's row has: 40 B, the form in which PacketLog holds a slice of them (issue 12,
// scale); the rest of a CopyRow is kept aside only for the rows that need it.
struct CopyRowCore {
  std::uint64_t message_id = 0;
  core::Time sent_at;
  core::Time resolved_at;  // delivery or drop time; equals sent_at while in flight
  NodeId source = 0;
  NodeId destination = 0;
  std::uint32_t size_bytes = 0;
  MessageKind kind = MessageKind::state_sample;
  bool resolved = false;
  bool delivered = false;
  DropCause cause = DropCause::none;  // set when dropped
};

// One copy's row as read.
struct CopyRow : CopyRowCore {
  std::int32_t link = kNoLink;        // link where it was dropped (index into links())
  std::int32_t attack = kNoAttack;    // attack interval that dropped it (index into attacks())
  // What the copy carried, kept only under PacketLog::keep_messages(true) (packets.pcap writes
  // the codec's bytes of it): the body of the message and the instant it describes (0 without).
  MessageBox body;
  core::Time sampled_at() const { return body.sampled_at(); }
  core::Time latency() const { return resolved_at - sent_at; }
};

struct AttackRow {
  std::string target;  // element name, e.g. "cell:2", "radio:3", "core:0", "relay:1->2"
  core::Time start;
  core::Time end;
  AttackClass classification = AttackClass::maintenance;
  // Followers this interval cuts off by itself at some instant of it (GsmrNetwork's rule: see
  // net/gsmr_network.h, CLASSIFICATION), sorted; non-empty iff classification == interruption.
  std::vector<NodeId> cut_off;
  double loss_probability = 1.0;  // 1 = denial; < 1 = jamming
  // A failure window (AttackWindow::failure, e.g. a timeline link_fail): its drops have cause
  // DropCause::failure instead of attack.
  bool failure = false;
  // The intervals [start, end) during which this attack by itself cut `follower` off; each lies
  // inside the attack interval and inside a period where reaches_leader(follower) is false.
  struct CutOff {
    NodeId follower = 0;
    core::Time start;
    core::Time end;
    friend bool operator==(const CutOff&, const CutOff&) = default;
  };
  std::vector<CutOff> cut_off_intervals;
};

// Additive counters. `latency_*` over delivered copies only.
using DropCounts = std::array<std::uint64_t, kDropCauses>;  // indexed by DropCause (none unused)
// Every drop of `d`, of any cause.
inline std::uint64_t total_drops(const DropCounts& d) {
  std::uint64_t n = 0;
  for (std::size_t c = 1; c < d.size(); ++c) n += d[c];
  return n;
}

struct Counts {
  std::uint64_t samples = 0;     // sampling instants
  std::uint64_t suppressed = 0;  // of which suppressed
  std::uint64_t sent = 0;        // of which sent (broadcasts)
  std::uint64_t copies = 0;      // (message, listener) copies sent
  std::uint64_t delivered = 0;
  DropCounts dropped{};
  std::uint64_t in_flight = 0;
  std::int64_t latency_sum_ns = 0;
  std::int64_t latency_max_ns = 0;

  std::uint64_t dropped_total() const { return total_drops(dropped); }
  std::uint64_t drops(DropCause c) const { return dropped[static_cast<std::size_t>(c)]; }
  double mean_latency_seconds() const {
    return delivered == 0 ? 0.0 : static_cast<double>(latency_sum_ns) * 1e-9 / delivered;
  }
  Counts& operator+=(const Counts& o);
};

class PacketLog;

// The rows a PacketLog holds (PacketLog::copies()), in open order: a view that spells each one out
// as a CopyRow, by value, from the denser form the log keeps. Valid while the log is alive; it
// sees later changes.
class CopyRows {
 public:
  class iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = CopyRow;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = CopyRow;
    iterator() = default;
    CopyRow operator*() const;
    iterator& operator++() {
      ++i_;
      return *this;
    }
    iterator operator++(int) {
      iterator old = *this;
      ++i_;
      return old;
    }
    friend bool operator==(const iterator& a, const iterator& b) { return a.i_ == b.i_; }

   private:
    friend class CopyRows;
    iterator(const PacketLog* log, std::size_t i) : log_(log), i_(i) {}
    const PacketLog* log_ = nullptr;
    std::size_t i_ = 0;
  };
  std::size_t size() const;
  bool empty() const { return size() == 0; }
  CopyRow operator[](std::size_t i) const;
  CopyRow front() const { return (*this)[0]; }
  iterator begin() const { return iterator(log_, 0); }
  iterator end() const { return iterator(log_, size()); }

 private:
  friend class PacketLog;
  explicit CopyRows(const PacketLog& log) : log_(&log) {}
  const PacketLog* log_;
};

class PacketLog {
 public:
  static constexpr std::size_t kKinds = 3;  // MessageKind values
  using CopySink = std::function<void(const CopyRow&)>;

  // `followers` N sizes the per-train counters (trains 0..N); more are added on demand.
  explicit PacketLog(std::size_t followers = 0);

  // --- written by the fleet ---------------------------------------------------------------
  // Counts one sampling instant (sent: broadcast as `message_id`; else suppressed). O(1) memory
  // unless keep_sample_rows(true).
  void record_sample(core::Time t, NodeId train, MessageKind kind, bool sent,
                     std::uint64_t message_id = 0);
  // Opt-in SampleRow table (off by default: it grows with every sampling instant of every train).
  void keep_sample_rows(bool keep) { keep_samples_ = keep; }
  // Opt-in: copy rows opened from now on keep the message's sampled_at and body (CopyRow::body);
  // off by default. Memory stays bounded by the rows held (see STREAMING).
  void keep_messages(bool keep) { keep_messages_ = keep; }

  // --- written by a DeliveryModel ---------------------------------------------------------
  // Registers a named link (e.g. "radio_up:3"); returns its index. The name is kept as a string.
  std::uint32_t add_link(std::string name);
  // The same for the link "<prefix><a>" (e.g. "radio_up:", 3) or "<prefix><a>-><b>" (a relay),
  // kept as (prefix, a, b) and spelt only when asked (link_name, links()): a network registers
  // about four links per train (issue 12, scale). `prefix` must outlive the log (a literal).
  std::uint32_t add_link(const char* prefix, std::uint32_t a);
  std::uint32_t add_link(const char* prefix, std::uint32_t a, std::uint32_t b);
  // Room for `n` links in all (a network that knows its count spares the vectors' doubling).
  void reserve_links(std::size_t n);
  // Counts `copies` copies entering the link (before any check that may drop them there), and
  // `copies` copies leaving it onwards. A drop on a link is counted by drop().
  void count_link_entry(std::uint32_t link, std::uint64_t copies = 1) {
    LinkCounts& c = link_counts_.at(link);
    c.entered += copies;
    c.in_flight += copies;
  }
  void count_link_pass(std::uint32_t link, std::uint64_t copies = 1) {
    LinkCounts& c = link_counts_.at(link);
    if (c.in_flight < copies) {
      overdraw(link);
      return;
    }
    c.in_flight -= copies;
  }
  // count_link_entry and count_link_pass at one instant: `copies` copies cross the link.
  void count_link_transit(std::uint32_t link, std::uint64_t copies = 1) {
    link_counts_.at(link).entered += copies;
  }
  // Registers an attack (or failure: row.failure) interval; returns its index.
  // cut_off/classification may be set later.
  std::uint32_t add_attack(AttackRow row);
  AttackRow& attack(std::uint32_t index) { return attacks_.at(index); }
  // A copy of `message` (already carrying id, kind, source, size, sent_at) towards destination.
  // Returns its index: the number of copies opened before it.
  std::size_t open_copy(const Message& message, NodeId destination);
  // open_copy() for each destination in order; returns the index of the first (the next index
  // if `destinations` is empty).
  std::size_t open_copies(const Message& message, std::span<const NodeId> destinations);
  void deliver(std::size_t copy, core::Time t);
  // A drop with cause attack whose `attack` is a failure interval (AttackRow::failure) is counted
  // (and its row marked) with cause failure.
  void drop(std::size_t copy, core::Time t, DropCause cause, std::int32_t link = kNoLink,
            std::int32_t attack = kNoAttack);

  // --- streaming the copy rows ------------------------------------------------------------
  // Hands every row that is resolved and whose predecessors in open order are all resolved to
  // `sink`, in open order, and forgets it. Returns the number of rows handed over.
  std::size_t drain_resolved(const CopySink& sink);
  // Hands every remaining row (in flight included: resolved == false) to `sink`, in open order,
  // and forgets it; for the end of the run (a later deliver()/drop() of such a row throws).
  std::size_t drain_all(const CopySink& sink);
  // Rows opened so far, and rows already drained (the index of copies().front()).
  std::size_t copies_opened() const { return drained_ + rows_.size(); }
  std::size_t copies_drained() const { return drained_; }

  // --- read after (or during) the run -----------------------------------------------------
  const std::vector<SampleRow>& samples() const { return samples_; }
  // The rows not drained yet, in open order; copies()[i] has index copies_drained() + i.
  CopyRows copies() const { return CopyRows(*this); }
  // The earliest resolution instant among the held rows already resolved (none: nullopt);
  // reads no message body (copies() builds each row with its body under keep_messages).
  std::optional<core::Time> earliest_resolution_held() const;
  const std::vector<AttackRow>& attacks() const { return attacks_; }
  std::size_t link_count() const { return link_names_.size(); }
  std::string link_name(std::uint32_t link) const;
  // Every link's name (links()[i] == link_name(i)), spelt on the first call and kept (extended
  // by later calls when links were added since): a const call that writes a cache, so not to be
  // made concurrently on one log.
  const std::vector<std::string>& links() const;

  // Counters by source train and kind, summed over kinds, per link (copies = entered,
  // delivered = passed, dropped by cause, in_flight = still on it), per attack interval (drops it
  // caused), and in total.
  Counts train(NodeId train, MessageKind kind) const;
  Counts train(NodeId train) const;
  Counts kind(MessageKind kind) const;
  Counts total() const;
  Counts link(std::uint32_t link) const;
  std::uint64_t link_entries(std::uint32_t link) const { return link_counts_.at(link).entered; }
  std::uint64_t link_passed(std::uint32_t link) const;
  const Counts& attack_counts(std::uint32_t attack) const { return attack_counts_.at(attack); }
  std::size_t trains() const { return by_train_.size(); }

  // Latencies of the delivered copies (see net/packet_latency.h for the error bound).
  const LatencyHistogram& latency(NodeId train, MessageKind kind) const;
  LatencyHistogram latency_of_kind(MessageKind kind) const;
  LatencyHistogram latency_total() const;

  // Empty if every invariant holds; otherwise says which one fails and where. Also recounts the
  // rows (drained ones from a running tally) against the counters.
  std::string check() const;

  // CSV writers (header line + one line per row still held). write_samples_csv writes rows
  // only with keep_sample_rows(true).
  void write_samples_csv(std::ostream& out) const;
  void write_copies_csv(std::ostream& out) const;
  void write_attacks_csv(std::ostream& out) const;
  // One line per (train, kind), then per link and per attack interval, then the total.
  void write_summary_csv(std::ostream& out) const;

 private:
  // A recount of rows, for check(): totals, drops per link and per attack.
  struct Tally {
    Counts counts;
    std::vector<std::array<std::uint64_t, kDropCauses>> link_drops;
    std::vector<std::uint64_t> attack_drops;
    void add(const CopyRow& row);
  };

  // What a log keeps per (train, kind): the Counts fields that are not derived from others
  // (suppressed = samples - sent; delivered, the latency maximum = the histogram's count and
  // maximum; in_flight = copies - delivered - drops), drops in drop_counts_ from the first one on
  // (most trains never lose a copy): 80 B in all instead of a Counts and a histogram's 168 (a log
  // keeps three per train: issue 12, scale). The counts of every sample and broadcast (KindTally,
  // 24 B) are kept apart from those of the resolutions (KindCounts, 56 B): at 10^4 trains the
  // tallies, touched by every train at every instant, fit a core's cache (720 KB) where the
  // whole (2.4 MB) did not, and open_copies and record_sample stalled on them (perf).
  struct KindTally {
    std::uint64_t samples = 0;
    std::uint64_t sent = 0;
    std::uint64_t copies = 0;
  };
  struct KindCounts {
    std::int64_t latency_sum_ns = 0;
    std::uint32_t drops = 0;  // 1 + index into drop_counts_; 0: no drop yet
    LatencyHistogram latency;
  };
  KindCounts& slot(NodeId train, MessageKind kind);
  KindTally& tally(NodeId train, MessageKind kind);
  void grow_to(NodeId train);  // by_train_ and tallies_ cover `train`
  Counts counts_of(std::size_t train, std::size_t kind) const;
  DropCounts& drops_of(KindCounts& k);
  // A copy row as kept: its core, 40 B in place of a CopyRow's 56; the fields that most rows
  // leave at their defaults (link, attack, body) in a RowExtra aside (issue 12, scale: a run
  // holds a slice's rows, ~11 per train per simulated second at 10^4 trains).
  using StoredRow = CopyRowCore;
  struct RowExtra {
    std::int32_t link = kNoLink;
    std::int32_t attack = kNoAttack;
    MessageBox body;
  };
  friend class CopyRows;
  StoredRow& row(std::size_t copy, const char* caller);
  // Row i of those held as a CopyRow; the body copied only if with_body.
  CopyRow make_row(std::size_t i, bool with_body) const;
  // From now on every held row has its RowExtra (extras_ as long as rows_).
  void keep_extras();

  bool keep_samples_ = false;
  bool keep_messages_ = false;
  std::vector<SampleRow> samples_;
  ChunkedFifo<StoredRow> rows_;
  // Empty until a row needs one (a drop on a link or by an attack, keep_messages); from then on
  // one per row of rows_, in step with it.
  ChunkedFifo<RowExtra> extras_;
  bool extras_on_ = false;
  std::size_t drained_ = 0;  // rows handed to a sink and forgotten
  Tally drained_tally_;      // recount of those rows
  std::vector<AttackRow> attacks_;
  // A link's name, prefixes_[prefix] + a (+ "->" + b unless b == kNoSecond); prefix kOther: the
  // name is other_link_names_[a] (add_link(std::string)). With the link's drops: 16 B a link.
  struct LinkName {
    static constexpr std::uint32_t kNoSecond = 0xffffffffu;
    static constexpr std::uint32_t kOther = 0xffffffffu;
    std::uint32_t prefix = kOther;
    std::uint32_t a = 0;
    std::uint32_t b = kNoSecond;
    std::uint32_t drops = 0;  // 1 + index into link_drops_; 0: no drop on it yet
  };
  // What a link counts besides its drops; passed = entered - in_flight - drops (16 B, where a
  // Counts takes 104: a network registers about four links per train, issue 12, scale).
  struct LinkCounts {
    std::uint64_t entered = 0;
    std::uint64_t in_flight = 0;
  };
  std::uint32_t add_link(LinkName name);
  const DropCounts& link_drops(std::uint32_t link) const;
  // A pass or drop of more copies than are on the link: flagged for check(), nothing counted.
  void overdraw(std::uint32_t link) { link_overdrawn_.at(link) = true; }

  std::vector<LinkName> link_names_;
  std::vector<const char*> prefixes_;  // LinkName::prefix
  std::vector<std::string> other_link_names_;
  std::vector<DropCounts> link_drops_;  // LinkName::drops
  mutable std::vector<std::string> link_name_cache_;  // links()
  std::vector<bool> link_overdrawn_;  // a pass or drop without a matching entry was counted
  std::vector<LinkCounts> link_counts_;
  std::vector<Counts> attack_counts_;
  std::vector<std::array<KindCounts, kKinds>> by_train_;
  std::vector<std::array<KindTally, kKinds>> tallies_;  // as long as by_train_
  std::vector<DropCounts> drop_counts_;  // KindCounts::drops
};

}  // namespace railcosim::net
