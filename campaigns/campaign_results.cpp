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

std::vector<PacketRow> packet_rows(std::uint64_t run_id, const nlohmann::json& packets) {
  std::vector<PacketRow> rows;
  if (!packets.is_object()) return rows;  // a record written before the accounting existed
  static const char* const kCauses[] = {"attack", "loss", "queue", "failure"};
  auto add = [&](std::optional<std::uint32_t> sender, std::string kind, std::string cause, std::string link,
                 std::uint64_t count) {
    if (count > 0) rows.push_back({run_id, sender, std::move(kind), std::move(cause), std::move(link), count});
  };
  for (const auto& s : packets.value("by_sender", nlohmann::json::array())) {
    const auto sender = s.at("train").get<std::uint32_t>();
    const auto kind = s.at("kind").get<std::string>();
    add(sender, kind, "delivered", "", s.at("delivered").get<std::uint64_t>());
    for (const char* cause : kCauses) add(sender, kind, cause, "", s.at("dropped").at(cause).get<std::uint64_t>());
    add(sender, kind, "in_flight", "", s.at("in_flight").get<std::uint64_t>());
  }
  for (const auto& l : packets.value("by_link", nlohmann::json::array())) {
    const auto link = l.at("link").get<std::string>();
    for (const char* cause : kCauses) add(std::nullopt, "", cause, link, l.at("dropped").at(cause).get<std::uint64_t>());
  }
  return rows;
}

}  // namespace railcosim::campaigns
