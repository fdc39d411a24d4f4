#include "outputs/scenario_text.h"

#include <algorithm>
#include <charconv>

#include "core/time.h"
#include "net/fifo_link.h"
#include "net/gsmr_network.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {

std::string num(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

std::string seconds(core::Time t) { return t.to_string() + " s"; }

std::string count(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string rate(std::uint64_t bps) {
  if (bps == 0) return "unlimited";
  if (bps >= 1'000'000) return num(static_cast<double>(bps) / 1e6) + " Mbit/s";
  if (bps >= 1'000) return num(static_cast<double>(bps) / 1e3) + " kbit/s";
  return std::to_string(bps) + " bit/s";
}

std::string queue(std::uint32_t capacity) {
  return capacity == net::FifoLink::kUnlimited ? "unlimited" : count(capacity, "message", "messages");
}

std::string channel(const net::ChannelConfig& c) {
  std::string s = "loss " + num(c.bernoulli_loss) + " per radio hop";
  if (c.gilbert_elliott.enabled) s += ", Gilbert-Elliott bursts";
  if (c.interference.enabled) {
    s += ", interference periods (mean " + num(c.interference.mean_interference) + " s, error-free mean " +
         num(c.interference.mean_error_free) + " s)";
  }
  if (c.extra_delay == net::ExtraDelayKind::exponential) s += ", extra delay Exp(mean " + num(c.extra_delay_seconds) + " s)";
  if (c.extra_delay == net::ExtraDelayKind::uniform) s += ", extra delay U(0, " + num(c.extra_delay_seconds) + " s)";
  return s;
}

}  // namespace

std::string network_summary(const scenarios::Scenario& s) {
  if (s.network.model == "ideal") return "ideal: every copy delivered at once, no loss (attacks still deny elements)";
  const net::GsmrConfig c = scenarios::make_network_config(s);
  // The layout as GsmrNetwork completes it: no cells = one cell for all, no rbc_of = all on RBC
  // 0, no core links = one per RBC. A line's RBCs are its areas (rbc_count), not only those the
  // trains start in: a train is handed over to the others as it runs.
  const std::size_t cells = c.cells.empty() ? 1 : c.cells.size();
  std::uint32_t last_rbc = c.rbc_count > 0 ? c.rbc_count - 1 : 0;
  for (std::uint32_t r : c.rbc_of) last_rbc = std::max(last_rbc, r);
  for (const net::CoreLinkConfig& l : c.core_links) last_rbc = std::max(last_rbc, l.rbc);
  const std::size_t rbcs = last_rbc + 1u;
  const std::size_t core_links = c.core_links.empty() ? rbcs : c.core_links.size();
  const std::string layout = s.network.line.enabled
                                 ? "line of " + count(cells, "cell", "cells")
                                 : count(cells, "cell", "cells") + " (" + s.network.cell_layout + ")";
  std::string out = "gsmr (preset " + s.network.preset + "): " + layout + ", " + count(rbcs, "RBC", "RBCs") + ", " +
                    count(core_links, "core link", "core links");
  out += "; radio " + rate(c.radio_rate_bps) + " + " + std::to_string(c.framing_overhead_bytes) +
         " B framing, queue " + queue(c.radio_queue_capacity);
  out += "; latencies radio " + seconds(c.radio_delay) + ", core " + seconds(c.core_latency) + ", RBC " +
         seconds(c.rbc_processing) + " + " + seconds(c.rbc_service) + " service, RBC-RBC " +
         seconds(c.rbc_interconnect_latency);
  out += "; RBC queue " + queue(c.rbc_queue_capacity);
  out += "; messages " + std::to_string(c.sizes.bytes(net::MessageKind::state_sample)) + " B (state sample), " +
         std::to_string(c.sizes.bytes(net::MessageKind::estimate)) + " B (estimate), " +
         std::to_string(c.sizes.bytes(net::MessageKind::identification)) + " B (identification)";
  out += "; " + channel(c.uplink);  // the scenario sets both directions alike
  return out;
}

const char* to_string(scenarios::TimelineAction::Kind kind) {
  using Kind = scenarios::TimelineAction::Kind;
  switch (kind) {
    case Kind::leader_brake: return "leader_brake";
    case Kind::attack_start: return "attack_start";
    case Kind::attack_end: return "attack_end";
    case Kind::gust: return "gust";
    case Kind::link_fail: return "link_fail";
    case Kind::link_recover: return "link_recover";
    case Kind::set: return "set";
  }
  return "?";
}

std::string timeline_detail(const scenarios::TimelineAction& a) {
  using Kind = scenarios::TimelineAction::Kind;
  switch (a.kind) {
    case Kind::leader_brake: return "to " + num(a.speed_mps) + " m/s at " + num(a.decel_mps2) + " m/s^2";
    case Kind::attack_start:
    case Kind::attack_end:
    case Kind::link_fail:
    case Kind::link_recover: return a.target;
    case Kind::gust:
      return "train " + std::to_string(a.train) + ", " + num(a.amplitude_n) + " N for " + num(a.duration_s) + " s";
    case Kind::set: return a.parameter + " = " + a.value_text;
  }
  return "";
}

}  // namespace railcosim::outputs
