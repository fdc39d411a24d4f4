#pragma once
// The packet accounting of a run, in every view: packets.csv rows, the `packets` section of
// summary.json and the report's packet tables. All three read one net::PacketLog, so they agree
// exactly (see net/packet_log.h for the counters and the identity they satisfy).
//
// packets.csv, streamed while the run goes on:
//   write_packets_csv_header(out);
//   log.drain_resolved([&](const net::CopyRow& r) { write_packets_csv_row(out, r, log.links()); });
//   ... between slices of the run ...
//   log.drain_all(same sink);  // at the end: the in-flight rows too
// or, for a log that was never drained, write_held_packets_csv(out, log).
//
// summary.json's `packets` (every count is per copy of a message for one listener, except
// broadcasts/suppressed/samples, which count messages and sampling instants):
//   identity          "copies = delivered + dropped + in_flight"
//   balanced          bool: PacketLog::check() found every identity to hold
//   violation         null, or check()'s text naming the identity that fails and where
//   latency_error     maximal relative error of the latency percentiles (max is exact)
//   totals            Counts object (below), over every sender and kind
//   by_kind           [{kind, Counts...}] per message kind, over every sender
//   by_sender         [{train, kind, Counts...}] per sender (train 0 = leader) and kind
//   by_link           [{link, entered, passed, dropped{...}, in_flight}] per GSM-R link
//   by_cause          {attack, loss, queue, failure}: dropped copies (== totals.dropped)
// (in the file every object's keys are sorted, as an nlohmann::json tree writes them)
// Counts object: samples, suppressed, broadcasts, copies, delivered,
//   dropped{attack, loss, queue, failure, total}, in_flight,
//   latency_s{count, p50, p90, p99, max, mean} over delivered copies (nearest-rank percentiles).
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "net/packet_log.h"

namespace railcosim::outputs {

class JsonSink;

// Dropped copies by cause (net::DropCause): failure = an element denied by a timeline link_fail.
struct DropCounts {
  std::uint64_t attack = 0, loss = 0, queue = 0, failure = 0;
  std::uint64_t total() const { return attack + loss + queue + failure; }
  std::uint64_t of(net::DropCause cause) const;  // 0 for DropCause::none
};
DropCounts drops_of(const net::Counts& counts);

// Over delivered copies, in seconds (0 when none was delivered).
struct LatencyNumbers {
  std::uint64_t count = 0;
  double p50 = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0, mean = 0.0;
};

// A Counts object of the section (schema above).
struct CopyCounts {
  std::uint64_t samples = 0, suppressed = 0, broadcasts = 0, copies = 0, delivered = 0, in_flight = 0;
  DropCounts dropped;
  LatencyNumbers latency_s;
};

struct KindCounts {
  std::string kind;
  CopyCounts counts;
};

struct SenderCounts {
  std::uint32_t train = 0;  // 0 = leader
  std::string kind;
  CopyCounts counts;
};

struct LinkCounts {
  std::string link;
  std::uint64_t entered = 0, passed = 0, in_flight = 0;
  DropCounts dropped;
};

// summary.json's `packets` as numbers: ~170 B per sender and kind, where the same section as an
// nlohmann tree took ~2.7 KB (80 MB at 10^4 trains).
struct PacketAccounting {
  std::string identity;
  bool balanced = true;
  std::optional<std::string> violation;
  double latency_error = 0.0;
  CopyCounts totals;
  std::vector<KindCounts> by_kind;
  std::vector<SenderCounts> by_sender;
  std::vector<LinkCounts> by_link;
  DropCounts by_cause;
};

// packets.csv: the header line, and one line per copy row (`links`: PacketLog::links()).
void write_packets_csv_header(std::ostream& out);
void write_packets_csv_row(std::ostream& out, const net::CopyRow& row,
                           const std::vector<std::string>& links);
// Header and every row the log still holds, without draining it.
void write_held_packets_csv(std::ostream& out, const net::PacketLog& log);

// The section's numbers from the log.
PacketAccounting packet_accounting(const net::PacketLog& log);
// The section's members as summary.json has them (keys sorted), one sender or link at a time.
void write_packet_accounting(const PacketAccounting& packets, JsonSink& out);
// The section as one JSON value (the same keys and numbers; tests compare it).
nlohmann::json packet_accounting_json(const PacketAccounting& packets);
nlohmann::json packet_accounting_json(const net::PacketLog& log);

// Report fragments from that section: identity line, tables by cause, by sender x kind, by link;
// written to `out` a row at a time (the report), or returned as text (tests).
void write_packet_accounting_html(std::ostream& out, const PacketAccounting& packets);
void write_packet_accounting_markdown(std::ostream& out, const PacketAccounting& packets);
std::string packet_accounting_html(const PacketAccounting& packets);
std::string packet_accounting_markdown(const PacketAccounting& packets);

// Throws std::logic_error with check()'s text if an identity fails (for callers that want the
// run to fail loudly instead of recording `balanced: false`).
void require_balanced_packets(const net::PacketLog& log);

}  // namespace railcosim::outputs
