#include "campaigns/campaign_results.h"

#include <charconv>

namespace railcosim::campaigns {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::completed: return "completed";
    case RunStatus::diverged: return "diverged";
    case RunStatus::failed: return "failed";
  }
  return "?";
}

const char* to_string(OutcomeClass outcome) {
  switch (outcome) {
    case OutcomeClass::non_effective: return "non_effective";
    case OutcomeClass::negligible: return "negligible";
    case OutcomeClass::benign: return "benign";
    case OutcomeClass::severe: return "severe";
  }
  return "?";
}

std::string shortest_decimal(double v) {
  char buf[64];  // the longest double (-2.2250738585072014e-308) is 24 characters
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, end);
}

std::vector<PacketRow> packet_rows(std::uint64_t run_id, const std::optional<outputs::PacketAccounting>& packets) {
  std::vector<PacketRow> rows;
  if (!packets) return rows;  // a record written before the accounting existed
  auto add = [&](std::optional<std::uint32_t> sender, const std::string& kind, const char* cause, const std::string& link,
                 std::uint64_t count) {
    if (count > 0) rows.push_back({run_id, sender, kind, cause, link, count});
  };
  auto add_drops = [&](std::optional<std::uint32_t> sender, const std::string& kind, const std::string& link,
                       const outputs::DropCounts& d) {
    for (net::DropCause cause : {net::DropCause::attack, net::DropCause::loss, net::DropCause::queue, net::DropCause::failure}) {
      add(sender, kind, net::to_string(cause), link, d.of(cause));
    }
  };
  for (const outputs::SenderCounts& s : packets->by_sender) {
    add(s.train, s.kind, "delivered", "", s.counts.delivered);
    add_drops(s.train, s.kind, "", s.counts.dropped);
    add(s.train, s.kind, "in_flight", "", s.counts.in_flight);
  }
  for (const outputs::LinkCounts& l : packets->by_link) add_drops(std::nullopt, "", l.link, l.dropped);
  return rows;
}

}  // namespace railcosim::campaigns
