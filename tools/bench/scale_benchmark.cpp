// Scale benchmark (issue 12, point 2). Two shapes:
//   --trains N,...  (default) N trains as N / K platoons of K (--platoon-size, default 10: a
//                   leader and 9 followers on a chain), each its own consensus group, all on one
//                   ideal network (scenarios/platoons.h); --line adds a network.line layout (4 km
//                   cells, an RBC every 50 km) so that the handover process runs too;
//   --followers N,... one chain of N followers behind one leader (the paper's topology
//                   generalised; the shape of the measurement of today).
// Ideal network, no attack. For each N it runs one child process (so that peak RSS is that run's
// alone) which loads the scenario, builds the simulation (set-up), runs it, and prints one JSON
// line:
//   {"bench":"scale","trains":N,"platoons":P,"followers":F,"sim_s":S,"setup_s":..,"wall_s":..,
//    "peak_rss_kib":..,"us_per_train_s":..,"realtime_factor":..,"diverged":..,"diverged_at_s":..}
// (diverged: a platoon stopped at its divergence limit, the first at diverged_at_s; it does no
// work after that, so the cost figures of such a run are not those of N trains.)
// setup_s: scenario reading + building the network, fleet and processes; wall_s: the run itself,
// draining the record tables and packet copies after every slice, as railcosim run does (at most
// --slice S simulated seconds, default 1 s, and ended early at the sampling instant past
// --slice-rows R rows, default RunOptions::slice_rows = 2^15; 0: slices of S only). At 10^4 trains
// a simulated second makes ~1.4·10^5 rows (railcosim run, 60 s: 6.81 M packet copies, 1.34 M
// events, 70 k time-series rows), so a slice is a few sampling periods; the packet copies, 40 B
// each and ~11 per train per simulated second, are most of what it holds. Without the files.
//
// USE
//   scale_benchmark                                  # 1000..10000 trains in platoons of 10, 10 s
//   scale_benchmark --trains 1000,2000,4000,8000,10000 --duration 3600 --estimate-prediction nominal
//                                    # the figures (closed_loop, the default, diverges at ~1400 s)
//   scale_benchmark --followers 1000,10000 --duration 60 --sampling-period 0.1 --record-period 10
//   scale_benchmark --trains 10000 --slice-rows 0 --slice 0.1    # drain every 0.1 s, no row budget
//   scale_benchmark --write-scenario 1000 ... > chain-1000.yaml   # the scenario file, for
//                                                                 # `railcosim run` (memory)
//   scale_benchmark --write-platoons 1000 [--line] ... > p.yaml   # 1000 trains in platoons
#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/scenario_loader.h"
#include "core/record_table.h"
#include "scenarios/platoons.h"
#include "scenarios/run_options.h"
#include "scenarios/simulation.h"

namespace {

using namespace railcosim;

struct Options {
  std::vector<long> trains{1000, 2000, 4000, 8000, 10000};
  std::vector<long> followers;  // chain mode when given
  long platoon_size = 10;
  bool line = false;
  // controller.estimate_prediction of the scenario, if given (--estimate-prediction): the
  // default closed_loop makes the benchmark's 9-follower chains diverge at ~1400 s
  // (docs/model.md §2.3a "Long chains"), after which a platoon does no work; a 1 h run at the
  // issue's size needs nominal.
  std::string estimate_prediction;
  bool chain = false;  // child mode: --one is a chain of N followers
  double duration_s = 10.0;
  double sampling_period_s = 0.1;
  double record_period_s = 10.0;
  double slice_s = 1.0;  // RunOptions::slice_s, the drain period (`railcosim run` uses 1 s)
  std::uint64_t slice_rows = scenarios::kDefaultSliceRows;  // RunOptions::slice_rows (the same)
  long one = -1;    // child mode: run this N and print its line
  long write = -1;  // print the scenario for this N and exit (a chain of N followers)
  bool write_platoons = false;  // --write-platoons N: N trains in platoons instead
};

// The scenario's controller line for --estimate-prediction (none without it).
std::string controller_line(const Options& o) {
  return o.estimate_prediction.empty() ? "" : "controller: {estimate_prediction: " + o.estimate_prediction + "}\n";
}

// A chain of n followers 8 km apart at 60-61 m/s, harmonic gusts on every follower.
std::string chain_scenario(long n, const Options& o) {
  std::ostringstream y;
  y << "name: chain-" << n << "\n"
    << "description: scale benchmark, a chain of " << n << " followers, ideal network, no attack\n"
    << "simulation: {duration: " << o.duration_s << ", sampling_period: " << o.sampling_period_s
    << ", seed: 1}\n"
    << "trains:\n  spacing: 8000\n  leader: {position: " << 8000.0 * static_cast<double>(n)
    << ", velocity: 60}\n  followers:\n";
  for (long i = 1; i <= n; ++i) {
    // Every third train starts 1 m/s off the leader's speed: a perturbation that a long chain
    // must absorb (larger ones grow along a 10^3-train chain into a divergence).
    y << "    - {position: " << 8000.0 * static_cast<double>(n - i) << ", velocity: " << (i % 3 == 0 ? 61 : 60)
      << "}\n";
  }
  y << "topology: chain\n"
    << "gusts:\n";
  for (long i = 1; i <= n; ++i) {
    y << "  - {train: " << i << ", model: harmonic, frequency: 2.3, state: [1, 0.5]}\n";
  }
  // ϑ and τ_I scaled with h as in scenarios/what-if/realistic-gsmr-compensated.yaml.
  y << "amets: {attack_period: " << 2.5 * o.sampling_period_s << "}\n"
    << "detector: {period: " << 5.0 * o.sampling_period_s << "}\n"
    << "network: {model: ideal}\n"
    << controller_line(o)
    << "outputs: {record_period: " << o.record_period_s << "}\n";
  return y.str();
}

// n trains as platoons of o.platoon_size, each a leader and K-1 followers on a chain, 2 km apart,
// platoons 10 km apart (front to front: 2 km x (K-1) + 10 km) at 80 m/s; every third follower
// starts 0.5 m/s off; a harmonic gust on every follower. h, τ_I, ϑ as chain_scenario.
std::string platoon_scenario(long n, const Options& o) {
  const long k = o.platoon_size;
  const long platoons = n / k;
  const double pitch = 2000.0 * static_cast<double>(k - 1) + 10000.0;
  std::ostringstream y;
  y << "name: platoons-" << n << "\n"
    << "description: scale benchmark, " << platoons << " platoons of " << k << ", ideal network, no attack\n"
    << "simulation: {duration: " << o.duration_s << ", sampling_period: " << o.sampling_period_s << ", seed: 1}\n"
    << "amets: {attack_period: " << 2.5 * o.sampling_period_s << "}\n"
    << "detector: {period: " << 5.0 * o.sampling_period_s << "}\n";
  const double length = pitch * static_cast<double>(platoons) + 80.0 * o.duration_s + 10000.0;
  if (o.line) {
    y << "network: {model: ideal, line: {length: " << length << ", cell_spacing: 4000, cell_overlap: 400, rbc_borders: [";
    for (double b = 50000.0; b < length; b += 50000.0) y << (b > 50000.0 ? ", " : "") << b;
    y << "]}}\n";
  } else {
    y << "network: {model: ideal}\n";
  }
  y << controller_line(o) << "outputs: {record_period: " << o.record_period_s << "}\n"
    << "platoons:\n";
  for (long p = 0; p < platoons; ++p) {
    const double lead = pitch * static_cast<double>(platoons - 1 - p) + 2000.0 * static_cast<double>(k - 1) + 1000.0;
    y << "  - name: p" << p << "\n    trains:\n      spacing: 2000\n      leader: {position: " << lead
      << ", velocity: 80}\n      followers:\n";
    for (long i = 1; i < k; ++i) {
      y << "        - {position: " << lead - 2000.0 * static_cast<double>(i) << ", velocity: " << (i % 3 == 0 ? 80.5 : 80)
        << "}\n";
    }
    y << "    gusts:\n";
    for (long i = 1; i < k; ++i) y << "      - {train: " << i << ", model: harmonic, frequency: 2.3, state: [1, 0.5]}\n";
  }
  return y.str();
}

// User + system CPU time of this process so far, s (the machine is shared: wall time includes
// time the process waited for a core; both are printed).
double cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Heap bytes in use now (glibc mallinfo2), KiB: what the program holds, without the freed
// memory that RSS keeps (the YAML tree of the scenario is freed after loading). Blocks of 128 KiB
// and more are mmap'ed and counted in hblkhd, not in uordblks: both are counted (uordblks alone
// said 4 MB after loading 10^4 trains, whose scenario text and vectors are such blocks).
long heap_kib() {
  const auto m = mallinfo2();
  return static_cast<long>((m.uordblks + m.hblkhd) / 1024);
}

// Resident set now, KiB (/proc/self/statm).
long rss_kib() {
  long pages_total = 0, pages_resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = 0;
    std::fclose(f);
  }
  return pages_resident * (sysconf(_SC_PAGESIZE) / 1024);
}

long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

int run_one(long n, const Options& o) {
  using clock = std::chrono::steady_clock;
  const std::string text = o.chain ? chain_scenario(n, o) : platoon_scenario(n, o);
  const auto t0 = clock::now();
  const long rss_start = rss_kib();
  scenarios::Scenario loaded = scenarios::load_scenario_text(text, "scale-" + std::to_string(n) + ".yaml");
  const long rss_loaded = rss_kib();
  const long heap_loaded = heap_kib();
  const std::uint64_t seed = loaded.simulation.seed;
  // Moved in: the run keeps the only copy (sim.scenario() below).
  scenarios::Simulation sim(std::move(loaded), seed);
  const scenarios::Scenario& s = sim.scenario();
  const auto t1 = clock::now();
  const double cpu1 = cpu_s();
  const long rss_built = rss_kib();
  const long heap_built = heap_kib();
  // Drain (and discard) the record tables and the resolved packet copies after every slice, as
  // `railcosim run` does into its files: memory is then what a real run needs.
  struct Discard : core::RowSink {
    void row(const core::RecordTable&, std::size_t) override {}
  } discard;
  const std::string prefix = sim.fleet_config().table_prefix;
  scenarios::RunOptions run;
  run.slice_s = o.slice_s;
  run.slice_rows = o.slice_rows;
  sim.run(run, [&] {
    for (const char* t : {"series", "events"}) {
      if (core::RecordTable* table = sim.recorder().find(prefix + t)) table->drain(discard);
    }
    sim.packet_log().drain_resolved([](const net::CopyRow&) {});
  });
  const auto t2 = clock::now();
  const double cpu = cpu_s() - cpu1;
  const double setup = std::chrono::duration<double>(t1 - t0).count();
  const double wall = std::chrono::duration<double>(t2 - t1).count();
  const long trains = o.chain ? n + 1 : static_cast<long>(scenarios::total_trains(s));
  const long followers = static_cast<long>(sim.summary().followers.size());
  const auto* h = sim.handovers();
  std::printf(
      "{\"bench\":\"scale\",\"shape\":\"%s\",\"trains\":%ld,\"platoons\":%zu,\"followers\":%ld,\"sim_s\":%g,"
      "\"sampling_period_s\":%g,\"record_period_s\":%g,\"slice_s\":%g,\"slice_rows\":%llu,\"setup_s\":%.4f,\"wall_s\":%.4f,\"cpu_s\":%.4f,\"peak_rss_kib\":%ld,"
      "\"rss_start_kib\":%ld,\"rss_loaded_kib\":%ld,\"rss_built_kib\":%ld,\"rss_end_kib\":%ld,"
      "\"heap_loaded_kib\":%ld,\"heap_built_kib\":%ld,\"heap_end_kib\":%ld,\"us_per_train_s\":%.3f,\"cpu_us_per_train_s\":%.3f,\"realtime_factor\":%.1f,\"cpu_realtime_factor\":%.1f,\"cell_handovers\":%llu,\"rbc_handovers\":%llu,"
      "\"diverged\":%s,\"diverged_at_s\":%g}\n",
      o.chain ? "chain" : (o.line ? "platoons+line" : "platoons"), trains, sim.platoons(), followers, o.duration_s,
      o.sampling_period_s, o.record_period_s, o.slice_s, static_cast<unsigned long long>(o.slice_rows), setup, wall, cpu, peak_rss_kib(), rss_start, rss_loaded, rss_built, rss_kib(), heap_loaded, heap_built, heap_kib(),
      1e6 * wall / (static_cast<double>(trains) * o.duration_s),
      1e6 * cpu / (static_cast<double>(trains) * o.duration_s), o.duration_s / wall, o.duration_s / cpu,
      static_cast<unsigned long long>(h ? h->cell : 0), static_cast<unsigned long long>(h ? h->rbc : 0),
      sim.summary().diverged ? "true" : "false", sim.summary().diverged_at);
  return 0;
}

std::vector<long> parse_list(const char* text) {
  std::vector<long> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stol(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "scale_benchmark: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--followers") o.followers = parse_list(value());
    else if (a == "--trains") o.trains = parse_list(value());
    else if (a == "--platoon-size") o.platoon_size = std::atol(value());
    else if (a == "--line") o.line = true;
    else if (a == "--chain") o.chain = true;
    else if (a == "--duration") o.duration_s = std::atof(value());
    else if (a == "--sampling-period") o.sampling_period_s = std::atof(value());
    else if (a == "--record-period") o.record_period_s = std::atof(value());
    else if (a == "--slice") o.slice_s = std::atof(value());
    else if (a == "--slice-rows") o.slice_rows = std::strtoull(value(), nullptr, 10);
    else if (a == "--one") o.one = std::atol(value());
    else if (a == "--estimate-prediction") o.estimate_prediction = value();
    else if (a == "--write-scenario") o.write = std::atol(value());
    else if (a == "--write-platoons") {
      o.write = std::atol(value());
      o.write_platoons = true;
    }
    else {
      std::fprintf(stderr, "scale_benchmark: unknown option %s (see the top of scale_benchmark.cpp)\n", a.c_str());
      return 2;
    }
  }
  try {
    if (o.platoon_size < 2) throw std::invalid_argument("--platoon-size must be >= 2");
    if (o.write > 0) {
      std::cout << (o.write_platoons ? platoon_scenario(o.write, o) : chain_scenario(o.write, o));
      return 0;
    }
    if (o.one > 0) return run_one(o.one, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scale_benchmark: %s\n", e.what());
    return 1;
  }
  // One child per N: peak RSS is per process.
  int status_all = 0;
  const bool chain = !o.followers.empty();
  for (long n : chain ? o.followers : o.trains) {
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string ns = std::to_string(n);
      std::vector<std::string> args = {argv[0], "--one", ns, "--duration", std::to_string(o.duration_s),
                                       "--sampling-period", std::to_string(o.sampling_period_s),
                                       "--record-period", std::to_string(o.record_period_s),
                                       "--slice", std::to_string(o.slice_s),
                                       "--slice-rows", std::to_string(o.slice_rows),
                                       "--platoon-size", std::to_string(o.platoon_size)};
      if (chain) args.push_back("--chain");
      if (o.line) args.push_back("--line");
      if (!o.estimate_prediction.empty()) {
        args.push_back("--estimate-prediction");
        args.push_back(o.estimate_prediction);
      }
      std::vector<char*> cargs;
      for (std::string& s : args) cargs.push_back(s.data());
      cargs.push_back(nullptr);
      execv("/proc/self/exe", cargs.data());
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) status_all = 1;
  }
  return status_all;
}
