#pragma once
// Shared by the campaign tests: temporary folders, small campaign files over the paper's
// scenarios, and row comparison that ignores wall times (the only field that may differ).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "campaigns/campaign_results.h"

namespace railcosim::campaigns::campaign_testing {

inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("railcosim-test-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string paper(const std::string& file) {
  return std::string(RAILCOSIM_SOURCE_DIR) + "/scenarios/paper/" + file;
}

inline std::string write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

// Everything but wall times, as text, so that a mismatch shows where.
inline std::string deterministic_rows(CampaignData d) {
  std::string out;
  auto num = [](double v) { return std::isnan(v) ? std::string("nan") : std::to_string(v); };
  for (RunRow& r : d.runs) {
    out += "run " + std::to_string(r.run_id) + " p" + std::to_string(r.point) + " s" + std::to_string(r.sample) +
           " seed" + std::to_string(r.seed) + " " + to_string(r.status) + " [" + r.error + "] " +
           (r.outcome ? to_string(*r.outcome) : "-") + " " + r.severe_reason + " " + r.golden_id + " " +
           num(r.position_deviation_m) + " " + num(r.velocity_deviation_mps);
    for (const auto& v : r.values) out += " " + v;
    out += "\n";
  }
  for (const TrainRow& t : d.trains) {
    const auto& n = t.numbers;
    out += "train " + std::to_string(t.run_id) + "/" + std::to_string(n.id) + " " + std::to_string(n.packets_sent) +
           " " + std::to_string(n.packets_suppressed) + " " + num(n.peak_abs_position_error_m) + " " +
           num(n.final_abs_position_error_m) + " " + num(n.min_spacing_m) + " " +
           std::to_string(n.packets_dropped.attack) + " " + std::to_string(n.detector.true_alarms) + "\n";
  }
  for (const AttackRow& a : d.attacks) {
    out += "attack " + std::to_string(a.run_id) + "/" + std::to_string(a.index) + " " + a.numbers.target + " " +
           a.numbers.classification + " " + std::to_string(a.numbers.packets_dropped) + "\n";
  }
  for (const PacketRow& p : d.packets) {
    out += "packet " + std::to_string(p.run_id) + " " + (p.sender ? std::to_string(*p.sender) : "-") + " " + p.kind +
           " " + p.cause + " " + p.link + " " + std::to_string(p.count) + "\n";
  }
  for (const GoldenRow& g : d.goldens) {
    out += "golden " + g.golden_id + " " + std::to_string(g.seed) + " " + to_string(g.status) + " " +
           num(g.min_spacing_m) + " " + num(g.peak_abs_position_error_m) + "\n";
  }
  return out;
}

}  // namespace railcosim::campaigns::campaign_testing
