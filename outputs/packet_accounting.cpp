#include "outputs/packet_accounting.h"

#include <array>
#include <charconv>
#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "outputs/csv_line.h"
#include "outputs/json_sink.h"
#include "outputs/report_table.h"

namespace railcosim::outputs {
namespace {

constexpr std::array<net::DropCause, 4> kCauses{net::DropCause::attack, net::DropCause::loss,
                                                net::DropCause::queue, net::DropCause::failure};
constexpr std::array<net::MessageKind, net::PacketLog::kKinds> kKinds{
    net::MessageKind::state_sample, net::MessageKind::estimate, net::MessageKind::identification};

// Exact decimal seconds of a ns count (as packets.csv writes times), as a JSON number.
double seconds(std::int64_t ns) { return core::Time::from_ns(ns).decimal_seconds(); }

CopyCounts copy_counts(const net::Counts& c, const net::LatencyHistogram& h) {
  CopyCounts o;
  o.samples = c.samples;
  o.suppressed = c.suppressed;
  o.broadcasts = c.sent;
  o.copies = c.copies;
  o.delivered = c.delivered;
  o.in_flight = c.in_flight;
  o.dropped = drops_of(c);
  o.latency_s = {h.count(), seconds(h.percentile_ns(50)), seconds(h.percentile_ns(90)), seconds(h.percentile_ns(99)),
                 seconds(h.max_ns()), c.mean_latency_seconds()};
  return o;
}

// The file's key order is nlohmann::json's (sorted): the section was first written from such a
// tree, and summary.json keeps its bytes.
using Sorted = nlohmann::json;

Sorted dropped_json(const DropCounts& d, bool with_total) {
  Sorted j{{"attack", d.attack}, {"loss", d.loss}, {"queue", d.queue}, {"failure", d.failure}};
  if (with_total) j["total"] = d.total();
  return j;
}

Sorted counts_json(const CopyCounts& c) {
  const LatencyNumbers& l = c.latency_s;
  return {{"samples", c.samples},
          {"suppressed", c.suppressed},
          {"broadcasts", c.broadcasts},
          {"copies", c.copies},
          {"delivered", c.delivered},
          {"dropped", dropped_json(c.dropped, true)},
          {"in_flight", c.in_flight},
          {"latency_s", {{"count", l.count}, {"p50", l.p50}, {"p90", l.p90}, {"p99", l.p99}, {"max", l.max}, {"mean", l.mean}}}};
}

Sorted kind_json(const KindCounts& k) {
  Sorted j = counts_json(k.counts);
  j["kind"] = k.kind;
  return j;
}

Sorted sender_json(const SenderCounts& s) {
  Sorted j = counts_json(s.counts);
  j["train"] = s.train;
  j["kind"] = s.kind;
  return j;
}

Sorted link_json(const LinkCounts& l) {
  return {{"link", l.link}, {"entered", l.entered}, {"passed", l.passed}, {"dropped", dropped_json(l.dropped, true)},
          {"in_flight", l.in_flight}};
}

// A count or seconds as table text: integers as they are, seconds in shortest round-trip form
// (empty for a missing one, NaN).
std::string cell(std::uint64_t v) { return std::to_string(v); }
std::string cell(double v) {
  if (std::isnan(v)) return {};
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

using Table = ReportTable;

// The sender x kind columns of one Counts object (after the leading key columns).
std::vector<std::string> counts_cells(const CopyCounts& c) {
  std::vector<std::string> r{cell(c.broadcasts), cell(c.copies), cell(c.delivered)};
  for (net::DropCause cause : kCauses) r.push_back(cell(c.dropped.of(cause)));
  r.push_back(cell(c.in_flight));
  for (double p : {c.latency_s.p50, c.latency_s.p90, c.latency_s.p99, c.latency_s.max}) r.push_back(cell(p));
  return r;
}

std::string identity_line(const PacketAccounting& p) {
  const CopyCounts& tot = p.totals;
  return "copies = delivered + dropped + in flight: " + cell(tot.copies) + " = " + cell(tot.delivered) + " + " +
         cell(tot.dropped.total()) + " + " + cell(tot.in_flight) +
         (p.balanced ? " (holds per sender and kind, per link and in total)"
                     : " (VIOLATED: " + p.violation.value_or("") + ")");
}

Table causes_table(const PacketAccounting& p) {
  Table t;
  t.header = {"cause", "copies dropped"};
  for (net::DropCause cause : kCauses) t.rows.push_back({net::to_string(cause), cell(p.by_cause.of(cause))});
  t.rows.push_back({"total", cell(p.totals.dropped.total())});
  return t;
}

// The two long tables (a row per sender and kind, per link) go to the page a row at a time.
const std::vector<std::string> kSenderHeader{"train", "kind",   "broadcasts", "copies", "delivered",
                                             "attack", "loss",  "queue",      "failure", "in flight",
                                             "p50 s", "p90 s", "p99 s",      "max s"};
const std::vector<std::string> kLinkHeader{"link", "entered", "passed", "attack", "loss", "queue", "failure", "in flight"};

template <class Row>
void sender_rows(const PacketAccounting& p, Row&& row) {
  for (const SenderCounts& s : p.by_sender) {
    if (s.counts.broadcasts == 0 && s.counts.copies == 0) continue;  // kind not used
    std::vector<std::string> r{cell(std::uint64_t{s.train}) + (s.train == 0 ? " (leader)" : ""), s.kind};
    for (auto& c : counts_cells(s.counts)) r.push_back(std::move(c));
    row(r);
  }
  std::vector<std::string> total{"all", "all"};
  for (auto& c : counts_cells(p.totals)) total.push_back(std::move(c));
  row(total);
}

template <class Row>
void link_rows(const PacketAccounting& p, Row&& row) {
  for (const LinkCounts& l : p.by_link) {
    std::vector<std::string> r{l.link, cell(l.entered), cell(l.passed)};
    for (net::DropCause cause : kCauses) r.push_back(cell(l.dropped.of(cause)));
    r.push_back(cell(l.in_flight));
    row(r);
  }
}

}  // namespace

std::uint64_t DropCounts::of(net::DropCause cause) const {
  switch (cause) {
    case net::DropCause::attack: return attack;
    case net::DropCause::loss: return loss;
    case net::DropCause::queue: return queue;
    case net::DropCause::failure: return failure;
    case net::DropCause::none: return 0;
  }
  return 0;
}

DropCounts drops_of(const net::Counts& c) {
  return {c.drops(net::DropCause::attack), c.drops(net::DropCause::loss), c.drops(net::DropCause::queue),
          c.drops(net::DropCause::failure)};
}

void write_packets_csv_header(std::ostream& out) {
  out << "t_s,message_id,kind,source,destination,size_bytes,resolved_s,outcome,latency_s,link,attack\n";
}

void write_packets_csv_row(std::ostream& out, const net::CopyRow& r,
                           const std::vector<std::string>& links) {
  // Assembled in place and written at once (outputs/csv_line.h: why not field by field through
  // the stream): some 10^5 rows per paper-case run.
  CsvLine line;
  line.time(r.sent_at);
  line.put(',');
  line.integer(r.message_id);
  line.put(',');
  line.text(net::to_string(r.kind));
  line.put(',');
  line.integer(r.source);
  line.put(',');
  line.integer(r.destination);
  line.put(',');
  line.integer(r.size_bytes);
  line.put(',');
  if (r.resolved) line.time(r.resolved_at);
  line.put(',');
  line.text(!r.resolved ? "in_flight" : r.delivered ? "delivered" : net::to_string(r.cause));
  line.put(',');
  if (r.resolved && r.delivered) line.time(r.latency());
  line.put(',');
  if (r.link != net::kNoLink) line.text(links.at(static_cast<std::size_t>(r.link)));
  line.put(',');
  if (r.attack != net::kNoAttack) line.integer(r.attack);
  line.put('\n');
  line.write(out);
}

void write_held_packets_csv(std::ostream& out, const net::PacketLog& log) {
  write_packets_csv_header(out);
  for (const net::CopyRow& r : log.copies()) write_packets_csv_row(out, r, log.links());
}

PacketAccounting packet_accounting(const net::PacketLog& log) {
  PacketAccounting p;
  const std::string violation = log.check();
  p.identity = "copies = delivered + dropped + in_flight";
  p.balanced = violation.empty();
  if (!violation.empty()) p.violation = violation;
  p.latency_error = net::LatencyHistogram::kMaxRelativeError;
  const net::Counts total = log.total();
  p.totals = copy_counts(total, log.latency_total());
  for (net::MessageKind k : kKinds) p.by_kind.push_back({net::to_string(k), copy_counts(log.kind(k), log.latency_of_kind(k))});
  p.by_sender.reserve(log.trains() * kKinds.size());
  for (std::size_t i = 0; i < log.trains(); ++i) {
    const auto train = static_cast<net::NodeId>(i);
    for (net::MessageKind k : kKinds) {
      p.by_sender.push_back({train, net::to_string(k), copy_counts(log.train(train, k), log.latency(train, k))});
    }
  }
  p.by_link.reserve(log.links().size());
  for (std::size_t l = 0; l < log.links().size(); ++l) {
    const net::Counts& c = log.link(static_cast<std::uint32_t>(l));
    p.by_link.push_back({log.links()[l], c.copies, c.delivered, c.in_flight, drops_of(c)});
  }
  p.by_cause = drops_of(total);
  return p;
}

void write_packet_accounting(const PacketAccounting& p, JsonSink& out) {
  // In sorted key order (see Sorted above), the long arrays an element at a time.
  out.value("balanced", p.balanced);
  out.value("by_cause", dropped_json(p.by_cause, false));
  out.begin_array("by_kind");
  for (const KindCounts& k : p.by_kind) out.value(nullptr, kind_json(k));
  out.end();
  out.begin_array("by_link");
  for (const LinkCounts& l : p.by_link) out.value(nullptr, link_json(l));
  out.end();
  out.begin_array("by_sender");
  for (const SenderCounts& s : p.by_sender) out.value(nullptr, sender_json(s));
  out.end();
  out.value("identity", p.identity);
  out.value("latency_error", p.latency_error);
  out.value("totals", counts_json(p.totals));
  out.value("violation", p.violation ? nlohmann::ordered_json(*p.violation) : nlohmann::ordered_json(nullptr));
}

nlohmann::json packet_accounting_json(const PacketAccounting& packets) {
  JsonTreeBuilder tree;
  tree.begin_object(nullptr);
  write_packet_accounting(packets, tree);
  tree.end();
  return tree.take();
}

nlohmann::json packet_accounting_json(const net::PacketLog& log) { return packet_accounting_json(packet_accounting(log)); }

void write_packet_accounting_html(std::ostream& o, const PacketAccounting& packets) {
  o << "<h2>Packets</h2>\n<p class=\"note\">A packet is one copy of a message for one listener. "
       "Every number below comes from the run's single packet accounting (summary.json "
       "<code>packets</code>, packets.csv). Latency percentiles are nearest-rank, within "
    << cell(packets.latency_error) << " relative error; max is exact.</p>\n"
    << "<p id=\"packet_identity\">" << html_escape(identity_line(packets)) << "</p>\n"
    << "<h3>Dropped copies by cause</h3>\n";
  causes_table(packets).write_html(o, "packets_by_cause");
  o << "<h3>By sender and kind</h3>\n";
  html_table_begin(o, kSenderHeader, "packets_by_sender");
  sender_rows(packets, [&](const std::vector<std::string>& r) { html_table_row(o, r); });
  html_table_end(o);
  if (!packets.by_link.empty()) {
    o << "<h3>By link (entered = passed + dropped + in flight)</h3>\n";
    html_table_begin(o, kLinkHeader, "packets_by_link");
    link_rows(packets, [&](const std::vector<std::string>& r) { html_table_row(o, r); });
    html_table_end(o);
  }
}

void write_packet_accounting_markdown(std::ostream& o, const PacketAccounting& packets) {
  o << "## Packets\n\n" << identity_line(packets) << "\n\n### Dropped copies by cause\n\n";
  causes_table(packets).write_md(o);
  o << "### By sender and kind\n\n";
  md_table_begin(o, kSenderHeader);
  sender_rows(packets, [&](const std::vector<std::string>& r) { md_table_row(o, r); });
  md_table_end(o);
  if (!packets.by_link.empty()) {
    o << "### By link (entered = passed + dropped + in flight)\n\n";
    md_table_begin(o, kLinkHeader);
    link_rows(packets, [&](const std::vector<std::string>& r) { md_table_row(o, r); });
    md_table_end(o);
  }
}

std::string packet_accounting_html(const PacketAccounting& packets) {
  std::ostringstream o;
  write_packet_accounting_html(o, packets);
  return o.str();
}

std::string packet_accounting_markdown(const PacketAccounting& packets) {
  std::ostringstream o;
  write_packet_accounting_markdown(o, packets);
  return o.str();
}

void require_balanced_packets(const net::PacketLog& log) {
  const std::string violation = log.check();
  if (!violation.empty()) throw std::logic_error("packet accounting: " + violation);
}

}  // namespace railcosim::outputs
