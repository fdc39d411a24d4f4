#include "net/packet_log.h"

#include <algorithm>
#include <ostream>
#include <stdexcept>

namespace railcosim::net {

const char* to_string(DropCause cause) {
  switch (cause) {
    case DropCause::none: return "none";
    case DropCause::attack: return "attack";
    case DropCause::loss: return "loss";
    case DropCause::queue: return "queue";
    case DropCause::failure: return "failure";
  }
  return "unknown";
}

const char* to_string(AttackClass c) {
  switch (c) {
    case AttackClass::maintenance: return "maintenance";
    case AttackClass::interruption: return "interruption";
    case AttackClass::jamming: return "jamming";
  }
  return "unknown";
}

Counts& Counts::operator+=(const Counts& o) {
  samples += o.samples;
  suppressed += o.suppressed;
  sent += o.sent;
  copies += o.copies;
  delivered += o.delivered;
  for (std::size_t i = 0; i < dropped.size(); ++i) dropped[i] += o.dropped[i];
  in_flight += o.in_flight;
  latency_sum_ns += o.latency_sum_ns;
  latency_max_ns = std::max(latency_max_ns, o.latency_max_ns);
  return *this;
}

PacketLog::PacketLog(std::size_t followers) : by_train_(followers + 1), tallies_(followers + 1) {}

void PacketLog::grow_to(NodeId train) {
  by_train_.resize(train + 1);
  tallies_.resize(train + 1);
}

PacketLog::KindCounts& PacketLog::slot(NodeId train, MessageKind kind) {
  if (train >= by_train_.size()) grow_to(train);
  return by_train_[train][static_cast<std::size_t>(kind)];
}

PacketLog::KindTally& PacketLog::tally(NodeId train, MessageKind kind) {
  if (train >= tallies_.size()) grow_to(train);
  return tallies_[train][static_cast<std::size_t>(kind)];
}

DropCounts& PacketLog::drops_of(KindCounts& k) {
  if (k.drops == 0) {
    drop_counts_.emplace_back();
    k.drops = static_cast<std::uint32_t>(drop_counts_.size());
  }
  return drop_counts_[k.drops - 1];
}

Counts PacketLog::counts_of(std::size_t train, std::size_t kind) const {
  const KindTally& n = tallies_[train][kind];
  const KindCounts& k = by_train_[train][kind];
  Counts c;
  c.samples = n.samples;
  c.sent = n.sent;
  c.suppressed = n.samples - n.sent;
  c.copies = n.copies;
  c.delivered = k.latency.count();
  if (k.drops != 0) c.dropped = drop_counts_[k.drops - 1];
  c.in_flight = c.copies - c.delivered - c.dropped_total();
  c.latency_sum_ns = k.latency_sum_ns;
  c.latency_max_ns = std::max<std::int64_t>(0, k.latency.max_ns());
  return c;
}

std::size_t CopyRows::size() const { return log_->rows_.size(); }
CopyRow CopyRows::operator[](std::size_t i) const {
  if (i >= size()) throw std::out_of_range("PacketLog::copies: no row " + std::to_string(i));
  return log_->make_row(i, true);
}
CopyRow CopyRows::iterator::operator*() const { return log_->make_row(i_, true); }

std::optional<core::Time> PacketLog::earliest_resolution_held() const {
  std::optional<core::Time> earliest;
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const StoredRow& s = rows_[i];
    if (s.resolved && (!earliest || s.resolved_at < *earliest)) earliest = s.resolved_at;
  }
  return earliest;
}

CopyRow PacketLog::make_row(std::size_t i, bool with_body) const {
  static_assert(sizeof(StoredRow) == 40, "a held copy row is meant to take 40 B");
  const StoredRow& s = rows_[i];
  CopyRow r;
  static_cast<CopyRowCore&>(r) = s;
  if (extras_on_) {
    const RowExtra& e = extras_[i];
    r.link = e.link;
    r.attack = e.attack;
    if (with_body) r.body = e.body;
  }
  return r;
}

void PacketLog::keep_extras() {
  if (extras_on_) return;
  extras_on_ = true;
  for (std::size_t i = 0; i < rows_.size(); ++i) extras_.push_back(RowExtra{});
}

PacketLog::StoredRow& PacketLog::row(std::size_t copy, const char* caller) {
  if (copy < drained_) {
    throw std::logic_error(std::string("PacketLog::") + caller + ": copy " + std::to_string(copy) +
                           " was already drained");
  }
  if (copy - drained_ >= rows_.size()) {
    throw std::out_of_range(std::string("PacketLog::") + caller + ": no copy " + std::to_string(copy));
  }
  return rows_[copy - drained_];
}

void PacketLog::record_sample(core::Time t, NodeId train, MessageKind kind, bool sent,
                              std::uint64_t message_id) {
  if (keep_samples_) samples_.push_back(SampleRow{t, train, kind, sent, message_id});
  KindTally& c = tally(train, kind);
  ++c.samples;
  if (sent) ++c.sent;
}

std::uint32_t PacketLog::add_link(LinkName name) {
  link_names_.push_back(name);
  link_counts_.emplace_back();
  link_overdrawn_.push_back(false);
  return static_cast<std::uint32_t>(link_names_.size() - 1);
}

std::uint32_t PacketLog::add_link(std::string name) {
  other_link_names_.push_back(std::move(name));
  return add_link(LinkName{LinkName::kOther, static_cast<std::uint32_t>(other_link_names_.size() - 1),
                           LinkName::kNoSecond});
}

namespace {
// The index of `prefix` in `prefixes`, added if new (a network uses a handful of literals).
std::uint32_t intern(std::vector<const char*>& prefixes, const char* prefix) {
  const auto it = std::find(prefixes.begin(), prefixes.end(), prefix);
  if (it != prefixes.end()) return static_cast<std::uint32_t>(it - prefixes.begin());
  prefixes.push_back(prefix);
  return static_cast<std::uint32_t>(prefixes.size() - 1);
}
}  // namespace

std::uint32_t PacketLog::add_link(const char* prefix, std::uint32_t a) {
  if (prefix == nullptr) throw std::invalid_argument("PacketLog::add_link: no prefix");
  return add_link(LinkName{intern(prefixes_, prefix), a, LinkName::kNoSecond});
}

std::uint32_t PacketLog::add_link(const char* prefix, std::uint32_t a, std::uint32_t b) {
  if (prefix == nullptr || b == LinkName::kNoSecond) throw std::invalid_argument("PacketLog::add_link: no prefix, or b out of range");
  return add_link(LinkName{intern(prefixes_, prefix), a, b});
}

void PacketLog::reserve_links(std::size_t n) {
  link_names_.reserve(n);
  link_counts_.reserve(n);
  link_overdrawn_.reserve(n);
}

std::string PacketLog::link_name(std::uint32_t link) const {
  const LinkName& n = link_names_.at(link);
  if (n.prefix == LinkName::kOther) return other_link_names_[n.a];
  std::string out = prefixes_[n.prefix] + std::to_string(n.a);
  if (n.b != LinkName::kNoSecond) out += "->" + std::to_string(n.b);
  return out;
}

const std::vector<std::string>& PacketLog::links() const {
  for (std::size_t l = link_name_cache_.size(); l < link_names_.size(); ++l) {
    link_name_cache_.push_back(link_name(static_cast<std::uint32_t>(l)));
  }
  return link_name_cache_;
}

const DropCounts& PacketLog::link_drops(std::uint32_t link) const {
  static const DropCounts kNone{};
  const std::uint32_t d = link_names_[link].drops;
  return d == 0 ? kNone : link_drops_[d - 1];
}

std::uint64_t PacketLog::link_passed(std::uint32_t link) const {
  const LinkCounts& l = link_counts_.at(link);
  const std::uint64_t rest = l.in_flight + total_drops(link_drops(link));
  return l.entered >= rest ? l.entered - rest : 0;  // less only on an overdrawn link
}

Counts PacketLog::link(std::uint32_t link) const {
  const LinkCounts& l = link_counts_.at(link);
  Counts c;
  c.copies = l.entered;
  c.delivered = link_passed(link);
  c.in_flight = l.in_flight;
  c.dropped = link_drops(link);
  return c;
}

std::uint32_t PacketLog::add_attack(AttackRow row) {
  attacks_.push_back(std::move(row));
  attack_counts_.emplace_back();
  return static_cast<std::uint32_t>(attacks_.size() - 1);
}

std::size_t PacketLog::open_copies(const Message& message, std::span<const NodeId> destinations) {
  const std::size_t first = copies_opened();
  if (destinations.empty()) return first;
  StoredRow row;
  row.message_id = message.id;
  row.kind = message.kind;
  row.source = message.source;
  row.size_bytes = message.size_bytes;
  row.sent_at = message.sent_at;
  row.resolved_at = message.sent_at;
  if (keep_messages_) keep_extras();
  for (NodeId d : destinations) {
    row.destination = d;
    rows_.push_back(row);
    if (extras_on_) {
      RowExtra extra;
      if (keep_messages_) extra.body.set(message.sampled_at, message.body);
      extras_.push_back(std::move(extra));
    }
  }
  tally(message.source, message.kind).copies += destinations.size();
  return first;
}

std::size_t PacketLog::open_copy(const Message& message, NodeId destination) {
  return open_copies(message, std::span<const NodeId>(&destination, 1));
}

void PacketLog::deliver(std::size_t copy, core::Time t) {
  StoredRow& row = this->row(copy, "deliver");
  if (row.resolved) throw std::logic_error("PacketLog::deliver: copy resolved twice");
  row.resolved = true;
  row.delivered = true;
  row.resolved_at = t;
  KindCounts& c = slot(row.source, row.kind);
  const std::int64_t latency = (t - row.sent_at).ns();
  c.latency_sum_ns += latency;
  c.latency.add(latency);  // counts the delivery
}

void PacketLog::drop(std::size_t copy, core::Time t, DropCause cause, std::int32_t link,
                     std::int32_t attack) {
  if (cause == DropCause::none) throw std::invalid_argument("PacketLog::drop: cause none");
  StoredRow& row = this->row(copy, "drop");
  if (row.resolved) throw std::logic_error("PacketLog::drop: copy resolved twice");
  if (cause == DropCause::attack && attack != kNoAttack &&
      attacks_.at(static_cast<std::size_t>(attack)).failure) {
    cause = DropCause::failure;
  }
  row.resolved = true;
  row.delivered = false;
  row.cause = cause;
  row.resolved_at = t;
  if (link != kNoLink || attack != kNoAttack) {
    keep_extras();
    RowExtra& extra = extras_[copy - drained_];
    extra.link = link;
    extra.attack = attack;
  }
  const auto ci = static_cast<std::size_t>(cause);
  ++drops_of(slot(row.source, row.kind))[ci];
  if (link != kNoLink) {
    const auto l = static_cast<std::uint32_t>(link);
    LinkName& name = link_names_.at(l);
    LinkCounts& lc = link_counts_[l];
    // The drop is counted even if the copy was not on the link (unlike a pass): the drop counts
    // of rows and links must agree. An overdrawn link's passed reads one lower then.
    if (lc.in_flight == 0) {
      overdraw(l);
    } else {
      --lc.in_flight;
    }
    if (name.drops == 0) {
      link_drops_.emplace_back();
      name.drops = static_cast<std::uint32_t>(link_drops_.size());
    }
    ++link_drops_[name.drops - 1][ci];
  }
  if (attack != kNoAttack) ++attack_counts_.at(static_cast<std::size_t>(attack)).dropped[ci];
}

void PacketLog::Tally::add(const CopyRow& r) {
  ++counts.copies;
  if (!r.resolved) {
    ++counts.in_flight;
  } else if (r.delivered) {
    ++counts.delivered;
  } else {
    const auto ci = static_cast<std::size_t>(r.cause);
    ++counts.dropped.at(ci);
    if (r.link != kNoLink) {
      const auto l = static_cast<std::size_t>(r.link);
      if (l >= link_drops.size()) link_drops.resize(l + 1);
      ++link_drops[l][ci];
    }
    if (r.attack != kNoAttack) {
      const auto a = static_cast<std::size_t>(r.attack);
      if (a >= attack_drops.size()) attack_drops.resize(a + 1, 0);
      ++attack_drops[a];
    }
  }
}

std::size_t PacketLog::drain_resolved(const CopySink& sink) {
  std::size_t n = 0;
  while (!rows_.empty() && rows_.front().resolved) {
    CopyRow r = make_row(0, false);
    if (extras_on_) {
      r.body = std::move(extras_.front().body);  // forgotten below: moved, not copied
      extras_.pop_front();
    }
    drained_tally_.add(r);
    sink(r);
    rows_.pop_front();
    ++drained_;
    ++n;
  }
  return n;
}

std::size_t PacketLog::drain_all(const CopySink& sink) {
  const std::size_t n = rows_.size();
  for (std::size_t i = 0; i < n; ++i) {
    CopyRow r = make_row(i, false);
    if (extras_on_) r.body = std::move(extras_[i].body);
    drained_tally_.add(r);
    sink(r);
  }
  rows_.clear();
  extras_.clear();
  drained_ += n;
  return n;
}

Counts PacketLog::train(NodeId train, MessageKind kind) const {
  if (train >= by_train_.size()) return Counts{};
  return counts_of(train, static_cast<std::size_t>(kind));
}

Counts PacketLog::train(NodeId train) const {
  Counts sum;
  if (train < by_train_.size()) {
    for (std::size_t k = 0; k < kKinds; ++k) sum += counts_of(train, k);
  }
  return sum;
}

Counts PacketLog::kind(MessageKind kind) const {
  Counts sum;
  const auto k = static_cast<std::size_t>(kind);
  for (std::size_t i = 0; i < by_train_.size(); ++i) sum += counts_of(i, k);
  return sum;
}

Counts PacketLog::total() const {
  Counts sum;
  for (std::size_t i = 0; i < by_train_.size(); ++i) {
    for (std::size_t k = 0; k < kKinds; ++k) sum += counts_of(i, k);
  }
  return sum;
}

const LatencyHistogram& PacketLog::latency(NodeId train, MessageKind kind) const {
  static const LatencyHistogram kEmpty{};
  if (train >= by_train_.size()) return kEmpty;
  return by_train_[train][static_cast<std::size_t>(kind)].latency;
}

LatencyHistogram PacketLog::latency_of_kind(MessageKind kind) const {
  LatencyHistogram sum;
  for (const auto& per_kind : by_train_) sum.merge(per_kind[static_cast<std::size_t>(kind)].latency);
  return sum;
}

LatencyHistogram PacketLog::latency_total() const {
  LatencyHistogram sum;
  for (const auto& per_kind : by_train_) {
    for (const KindCounts& c : per_kind) sum.merge(c.latency);
  }
  return sum;
}

std::string PacketLog::check() const {
  // A train's counts are kept with in_flight derived (KindCounts): a resolution beyond its
  // copies shows as delivered + dropped > copies.
  for (std::size_t i = 0; i < by_train_.size(); ++i) {
    for (std::size_t k = 0; k < kKinds; ++k) {
      const Counts c = counts_of(i, k);
      if (tallies_[i][k].sent > tallies_[i][k].samples ||
          c.delivered + c.dropped_total() > c.copies) {
        return "train " + std::to_string(i) + " kind " + to_string(static_cast<MessageKind>(k)) +
               ": copies " + std::to_string(c.copies) + " != delivered " +
               std::to_string(c.delivered) + " + dropped " + std::to_string(c.dropped_total()) +
               " + in_flight " + std::to_string(c.in_flight) + ", or samples " +
               std::to_string(c.samples) + " != suppressed " + std::to_string(c.suppressed) +
               " + sent " + std::to_string(c.sent);
      }
    }
  }
  // Recount from the rows (the drained ones through their tally): the counters must match.
  Tally recount = drained_tally_;
  for (std::size_t i = 0; i < rows_.size(); ++i) recount.add(make_row(i, false));
  recount.link_drops.resize(std::max(recount.link_drops.size(), link_names_.size()));
  recount.attack_drops.resize(std::max(recount.attack_drops.size(), attacks_.size()), 0);
  if (recount.link_drops.size() != link_names_.size()) return "a row names an unregistered link";
  if (recount.attack_drops.size() != attacks_.size()) return "a row names an unregistered attack";
  const Counts t = total();
  if (t.copies != recount.counts.copies || t.delivered != recount.counts.delivered ||
      t.in_flight != recount.counts.in_flight || t.dropped != recount.counts.dropped) {
    return "totals differ from a recount of the rows";
  }
  if (keep_samples_) {
    Counts samples;
    for (const SampleRow& r : samples_) {
      ++samples.samples;
      ++(r.sent ? samples.sent : samples.suppressed);
    }
    if (t.samples != samples.samples || t.sent != samples.sent) {
      return "sample counters differ from a recount of the sample rows";
    }
  }
  for (std::size_t l = 0; l < link_names_.size(); ++l) {
    const Counts c = link(static_cast<std::uint32_t>(l));
    const auto name = [&] { return link_name(static_cast<std::uint32_t>(l)); };
    if (recount.link_drops[l] != c.dropped) return "link " + name() + ": drop counts differ";
    if (link_overdrawn_[l]) {
      return "link " + name() + ": a copy passed or was dropped without entering it";
    }
    if (c.copies != c.delivered + c.dropped_total() + c.in_flight) {
      return "link " + name() + ": entered != passed + dropped + in_flight";
    }
    if (t.in_flight == 0 && c.in_flight != 0) {
      return "link " + name() + ": " + std::to_string(c.in_flight) +
             " copies still on it although no copy is in flight";
    }
  }
  for (std::size_t a = 0; a < attacks_.size(); ++a) {
    if (recount.attack_drops[a] != attack_counts_[a].dropped_total()) {
      return "attack " + std::to_string(a) + ": drop counts differ";
    }
  }
  return {};
}

void PacketLog::write_samples_csv(std::ostream& out) const {
  out << "time,train,kind,sent,message_id\n";
  for (const SampleRow& r : samples_) {
    out << r.time.to_string() << ',' << r.train << ',' << to_string(r.kind) << ','
        << (r.sent ? 1 : 0) << ',' << r.message_id << '\n';
  }
}

void PacketLog::write_copies_csv(std::ostream& out) const {
  out << "message_id,kind,source,destination,size_bytes,sent_at,resolved_at,outcome,latency,link,"
         "attack\n";
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const CopyRow r = make_row(i, false);
    out << r.message_id << ',' << to_string(r.kind) << ',' << r.source << ',' << r.destination
        << ',' << r.size_bytes << ',' << r.sent_at.to_string() << ','
        << r.resolved_at.to_string() << ','
        << (!r.resolved ? "in_flight" : r.delivered ? "delivered" : to_string(r.cause)) << ','
        << (r.resolved && r.delivered ? r.latency().to_string() : std::string()) << ','
        << (r.link == kNoLink ? std::string() : link_name(static_cast<std::uint32_t>(r.link)))
        << ',' << (r.attack == kNoAttack ? std::string() : std::to_string(r.attack)) << '\n';
  }
}

void PacketLog::write_attacks_csv(std::ostream& out) const {
  out << "attack,target,start,end,class,loss_probability,cut_off,dropped\n";
  for (std::size_t a = 0; a < attacks_.size(); ++a) {
    const AttackRow& r = attacks_[a];
    out << a << ',' << r.target << ',' << r.start.to_string() << ',' << r.end.to_string() << ','
        << to_string(r.classification) << ',' << r.loss_probability << ',';
    for (std::size_t i = 0; i < r.cut_off.size(); ++i) out << (i ? " " : "") << r.cut_off[i];
    out << ',' << attack_counts_[a].dropped_total() << '\n';
  }
}

namespace {
void write_counts(std::ostream& out, const std::string& scope, const std::string& name,
                  const Counts& c) {
  out << scope << ',' << name << ',' << c.samples << ',' << c.suppressed << ',' << c.sent << ','
      << c.copies << ',' << c.delivered << ',' << c.drops(DropCause::attack) << ','
      << c.drops(DropCause::loss) << ',' << c.drops(DropCause::queue) << ','
      << c.drops(DropCause::failure) << ',' << c.in_flight << ','
      << c.mean_latency_seconds() << ',' << core::Time::from_ns(c.latency_max_ns).to_string()
      << '\n';
}
}  // namespace

void PacketLog::write_summary_csv(std::ostream& out) const {
  out << "scope,name,samples,suppressed,sent,copies,delivered,dropped_attack,dropped_loss,"
         "dropped_queue,dropped_failure,in_flight,mean_latency,max_latency\n";
  for (std::size_t i = 0; i < by_train_.size(); ++i) {
    for (std::size_t k = 0; k < kKinds; ++k) {
      write_counts(out, "train", std::to_string(i) + ":" + to_string(static_cast<MessageKind>(k)),
                   counts_of(i, k));
    }
  }
  // Link rows: copies = entered, delivered = passed onwards, in_flight = still on the link.
  for (std::size_t l = 0; l < link_names_.size(); ++l) {
    write_counts(out, "link", link_name(static_cast<std::uint32_t>(l)), link(static_cast<std::uint32_t>(l)));
  }
  for (std::size_t a = 0; a < attacks_.size(); ++a) {
    write_counts(out, "attack", std::to_string(a) + ":" + attacks_[a].target, attack_counts_[a]);
  }
  write_counts(out, "total", "all", total());
}

}  // namespace railcosim::net
