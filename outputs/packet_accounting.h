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
// Counts object: samples, suppressed, broadcasts, copies, delivered,
//   dropped{attack, loss, queue, failure, total}, in_flight,
//   latency_s{count, p50, p90, p99, max, mean} over delivered copies (nearest-rank percentiles).
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "net/packet_log.h"

namespace railcosim::outputs {

// packets.csv: the header line, and one line per copy row (`links`: PacketLog::links()).
void write_packets_csv_header(std::ostream& out);
void write_packets_csv_row(std::ostream& out, const net::CopyRow& row,
                           const std::vector<std::string>& links);
// Header and every row the log still holds, without draining it.
void write_held_packets_csv(std::ostream& out, const net::PacketLog& log);

// The `packets` section of summary.json (schema above).
nlohmann::ordered_json packet_accounting_json(const net::PacketLog& log);

// Report fragments from that section: identity line, tables by cause, by sender x kind, by link.
std::string packet_accounting_html(const nlohmann::ordered_json& packets);
std::string packet_accounting_markdown(const nlohmann::ordered_json& packets);

// Throws std::logic_error with check()'s text if an identity fails (for callers that want the
// run to fail loudly instead of recording `balanced: false`).
void require_balanced_packets(const net::PacketLog& log);

}  // namespace railcosim::outputs
