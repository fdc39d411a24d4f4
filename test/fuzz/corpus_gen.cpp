// Writes the seed corpus of the fuzz targets (run once by hand; the files are committed):
//   fuzz_corpus_gen SOURCE_DIR CORPUS_DIR
//   CORPUS_DIR/fuzz_message_codec/*.bin    encoded messages of every body kind and flag combination
//   CORPUS_DIR/fuzz_scenario_loader/*.yaml  shipped scenarios after base: (the loader target skips base:)
//   CORPUS_DIR/fuzz_run_folder/*            summary.json and the CSV heads of a short run of
//                                           attack-train3, prefixed by the target's selector byte
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "net/message_codec.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"

namespace fs = std::filesystem;
using namespace railcosim;

namespace {

void write(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::cout << path.string() << " (" << bytes.size() << " bytes)\n";
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first lines of a CSV file, at most `max_bytes` (whole lines).
std::string head(const fs::path& path, std::size_t lines, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string out, line;
  for (std::size_t i = 0; i < lines && std::getline(in, line); ++i) {
    if (out.size() + line.size() + 1 > max_bytes) break;
    out += line + "\n";
  }
  return out;
}

void write_messages(const fs::path& dir) {
  using namespace net;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  StateSample bare{16000.0, 55.0, 0.0, std::nullopt, std::nullopt};
  StateSample full{8000.5, 65.25, -0.3, core::Time::from_ns(30'000'000'000), 0.75};
  StateSample accel_only{0.0, 70.0, 0.1, core::Time::from_ns(1), std::nullopt};
  StateSample ident_only{-0.0, nan, inf, std::nullopt, -1.0};
  const std::vector<std::pair<const char*, Message>> list = {
      {"state_sample_bare", Message::make(1, core::Time::from_ns(1'000'000), bare)},
      {"state_sample_full", Message::make(2, core::Time::from_ns(30'040'000'000), full)},
      {"state_sample_accel", Message::make(3, core::Time::from_ns(5), accel_only)},
      {"state_sample_ident", Message::make(3, core::Time::from_ns(-5), ident_only)},
      {"leader_state", Message::make(kLeader, core::Time::from_ns(40'000'000), LeaderState{24000.0, 60.0, 0.0})},
      {"estimate", Message::make(2, core::Time::from_ns(7'000'000), Estimate{8001.0, 64.9})},
      {"identification", Message::make(kLeader, core::Time::from_ns(100'000'000), Identification{1.0})},
  };
  std::uint64_t id = 1;
  for (auto [name, m] : list) {
    m.id = id++;
    m.destination = 2;
    m.sent_at = m.sampled_at + core::Time::from_ns(250'000);
    const std::vector<std::uint8_t> bytes = encode(m);
    write(dir / (std::string(name) + ".bin"), std::string(bytes.begin(), bytes.end()));
  }
}

void write_scenarios(const fs::path& source, const fs::path& dir) {
  for (const char* name : {"paper/no-attack", "paper/attack-train3", "paper/fixed-threshold",
                           "what-if/link-failure-and-gust", "what-if/realistic-gsmr",
                           "what-if/redundant-cell-maintenance", "what-if/relay-attack-two-trains"}) {
    const scenarios::Scenario s = scenarios::load_scenario((source / "scenarios" / (std::string(name) + ".yaml")).string());
    write(dir / (fs::path(name).filename().string() + ".yaml"), s.resolved_yaml);
  }
}

void write_run_folder(const fs::path& source, const fs::path& dir) {
  const fs::path out = fs::temp_directory_path() / "railcosim-fuzz-corpus-run";
  fs::remove_all(out);
  // 40 s covers the attack (30-34 s) with its triggers, attempts and drops.
  const scenarios::Scenario s = scenarios::load_scenario(
      (source / "scenarios/paper/attack-train3.yaml").string(), {"simulation.duration=40"});
  scenarios::RunOptions options;
  options.out_dir = out.string();
  options.write_report = false;
  outputs::run_scenario(s, options);
  write(dir / "summary.json", "0" + slurp(out / "summary.json"));
  write(dir / "timeseries_any.csv", "1" + head(out / "timeseries.csv", 40, 8000));
  write(dir / "packets_any.csv", "1" + head(out / "packets.csv", 40, 8000));
  write(dir / "timeseries.csv", "2" + head(out / "timeseries.csv", 120, 16000));
  write(dir / "events.csv", "3" + head(out / "events.csv", 120, 16000));
  fs::remove_all(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: fuzz_corpus_gen SOURCE_DIR CORPUS_DIR\n";
    return 2;
  }
  const fs::path source = argv[1], corpus = argv[2];
  write_messages(corpus / "fuzz_message_codec");
  write_scenarios(source, corpus / "fuzz_scenario_loader");
  write_run_folder(source, corpus / "fuzz_run_folder");
  return 0;
}
