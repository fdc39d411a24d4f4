#pragma once
// Shared by the campaign tests: temporary folders, small campaign files over the paper's
// scenarios, and row comparison that ignores wall times (the only field that may differ).
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "campaigns/campaign_results.h"
#include "campaigns/run_result_codec.h"

namespace railcosim::campaigns {

// How GoogleTest prints a swept value in a failure (found by argument-dependent lookup).
inline void PrintTo(const SweptValue& v, std::ostream* os) {
  static const char* const kKinds[] = {"text", "integer", "real"};
  *os << kKinds[static_cast<int>(v.kind)] << " '" << v.text << "'";
}

}  // namespace railcosim::campaigns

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

// Every field of every row but the wall times, exactly (each run's rows through the MPI codec,
// which carries every field bit for bit), preceded by a readable line per run so that a
// mismatch shows where.
inline std::string deterministic_rows(const CampaignData& d) {
  std::string out;
  for (const RunRow& row : d.runs) {
    RunResult r;
    r.run = row;
    r.run.wall_time_s = 0.0;
    for (const TrainRow& t : d.trains) if (t.run_id == row.run_id) r.trains.push_back(t);
    for (const AttackRow& a : d.attacks) if (a.run_id == row.run_id) r.attacks.push_back(a);
    for (const PacketRow& p : d.packets) if (p.run_id == row.run_id) r.packets.push_back(p);
    out += "run " + std::to_string(row.run_id) + " " + to_string(row.status) + " " +
           (row.outcome ? to_string(*row.outcome) : "-") + " [" + row.error + "]\n" + encode(r) + "\n";
  }
  for (GoldenRow g : d.goldens) {
    g.wall_time_s = 0.0;
    RunResult carrier;
    carrier.golden = g;
    out += "golden " + g.golden_id + "\n" + encode(carrier) + "\n";
  }
  return out;
}

}  // namespace railcosim::campaigns::campaign_testing
