#pragma once
// Shared by the campaign tests: temporary folders, small campaign files over the paper's
// scenarios, row comparison that ignores wall times (the only field that may differ), and a
// fork()ed child under a file size limit.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "campaigns/campaign_results.h"
#include "campaigns/run_result_codec.h"
#include "outputs/buffered_file.h"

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

// The attack on train 3 for 3 s at h = 10 ms, swept over 4 attack ends and the 2 threshold laws
// with 12 replicates: 96 runs, 24 golden runs (threshold law x seed). With the attack key first
// (swept slower), in plan order each point's 12 seeds' golden runs come back only a point later,
// and 24 of them did not fit the cache (2 * jobs + 8 + seeds): every run recomputed its golden
// run (96), whereas the other key order computed 24 (campaigns/golden_order.h).
inline std::string golden_order_campaign(const std::filesystem::path& dir, bool attack_key_first) {
  const std::string base = write_file(dir / "base.yaml", "base: " + paper("attack-train3.yaml") +
                                                             "\nsimulation: {duration: 3, sampling_period: 0.01}\n"
                                                             "attacks: [{target: \"radio:3\", start: 1, end: 2}]\n");
  const std::string ends = "  attacks[0].end: [1.5, 2, 2.5, 2.9]\n", laws = "  amets.threshold: [adaptive, fixed]\n";
  return write_file(dir / (attack_key_first ? "ends-first.yaml" : "laws-first.yaml"),
                    "name: golden-order\nbase: " + base + "\ngrid:\n" + (attack_key_first ? ends + laws : laws + ends) +
                        "replicates: 12\n");
}

// Runs `body` in a fork()ed child with every file limited to `bytes` (SIGXFSZ ignored, as the CLI
// does: EFBIG, not a kill), so that the limit stays there. Returns the child's wait status: exit
// 10 for an outputs::WriteError (its text in `message_path`), 3 for another exception (its text
// too), 0 when `body` returned; -1, which is no exit, if fork() failed.
inline int with_file_size_limit(rlim_t bytes, const std::function<void()>& body, const std::string& message_path) {
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(4);
    try {
      body();
    } catch (const outputs::WriteError& e) {
      std::ofstream(message_path) << e.what();
      ::_exit(10);
    } catch (const std::exception& e) {
      std::ofstream(message_path) << e.what();
      ::_exit(3);
    }
    ::_exit(0);
  }
  int status = 0;
  if (child > 0) ::waitpid(child, &status, 0);
  return child > 0 ? status : -1;
}

}  // namespace railcosim::campaigns::campaign_testing
