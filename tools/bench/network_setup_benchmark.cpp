// network_setup_benchmark: how the network's set-up and one control tick scale with the fleet
// (issue 8, item 6: a sparse network must set up in O(N + E)).
//
// HOW TO RUN
//   cmake --build build/ci -j2 --target network_setup_benchmark
//   build/ci/tools/bench/network_setup_benchmark                 # N = 1e3, 3e3, 1e4, medians of 3
// Options: --followers 1000,3000,10000  --repeat N (default 3; repetitions are interleaved)
//   --wall (wall-clock seconds instead of the thread's CPU time). One untimed warm-up pass over
//   all sizes runs first (a fresh heap's page faults otherwise dominate the first repetition).
//
// WHAT IS TIMED, on a chain of N followers with GsmrConfig::ideal():
//   setup: Topology::chain(N) + GsmrNetwork construction + one Topology::hops_from_leader();
//   tick:  N reaches_leader() queries + one broadcast from each of the N + 1 trains, run to
//          completion. The second tick on the network is timed: the first (untimed) one grows the
//          flight pool and the scheduler's storage and runs the one reachability search, whose
//          page faults made the timing depend on what the allocator had returned to the system.
// Every delivery is counted; the program aborts unless each of the E copies arrived once per tick.
//
// OUTPUT. One JSON object per line on stdout, medians over the repetitions:
//   {"bench":"network_setup","followers":1000,"setup_s":0.0012,"tick_s":0.0009}
// Seconds are the thread's CPU time (comparable on a shared machine), or wall time with --wall.
// Each repetition goes to stderr.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/random_stream.h"
#include "core/scheduler.h"
#include "net/gsmr_network.h"
#include "net/topology.h"

namespace railcosim::bench {
namespace {

struct Clock {
  bool wall = false;
  double now() const {
    if (wall) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
    }
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
};

struct Sample {
  double setup_s = 0;
  double tick_s = 0;
};

Sample run(std::size_t followers, const Clock& clock) {
  core::Scheduler scheduler;
  const core::RandomStreams streams(1);
  Sample out;

  const double t0 = clock.now();
  net::Topology topology = net::Topology::chain(followers);
  net::GsmrNetwork network(scheduler, streams, std::move(topology), net::GsmrConfig::ideal());
  const std::vector<int> hops = network.topology().hops_from_leader();
  out.setup_s = clock.now() - t0;
  if (hops.size() != followers + 1 || hops.back() != static_cast<int>(followers)) {
    std::fprintf(stderr, "network_setup_benchmark: wrong hop counts\n");
    std::abort();
  }

  std::uint64_t delivered = 0;
  for (net::NodeId n = 0; n <= followers; ++n) {
    network.attach(n, [&delivered](const net::Message&) { ++delivered; });
  }
  const auto tick = [&] {
    delivered = 0;
    const double t1 = clock.now();
    std::size_t reached = 0;
    for (net::NodeId i = 1; i <= followers; ++i) reached += network.reaches_leader(i) ? 1 : 0;
    for (net::NodeId j = 0; j <= followers; ++j) {
      net::Message m;
      m.kind = net::MessageKind::state_sample;
      m.source = j;
      network.broadcast(m);
    }
    scheduler.run();
    const double seconds = clock.now() - t1;
    if (reached != followers || delivered != network.topology().edges()) {
      std::fprintf(stderr,
                   "network_setup_benchmark: %zu of %zu reach the leader, %llu of %zu copies\n",
                   reached, followers, static_cast<unsigned long long>(delivered),
                   network.topology().edges());
      std::abort();
    }
    return seconds;
  };
  (void)tick();  // warm-up tick, not reported
  out.tick_s = tick();
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "network_setup_benchmark: %s\nusage: network_setup_benchmark "
               "[--followers N1,N2,...] [--repeat R] [--wall]\n",
               why);
  std::exit(2);
}

std::vector<std::size_t> parse_list(const std::string& text) {
  std::vector<std::size_t> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);  // accepts 1e4
    if (item.empty() || *end != '\0' || !(v >= 1)) usage("bad --followers list");
    out.push_back(static_cast<std::size_t>(v));
    pos = comma + 1;
  }
  return out;
}

int main_impl(int argc, char** argv) {
  std::vector<std::size_t> sizes = {1000, 3000, 10000};
  int repeat = 3;
  Clock clock;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--followers" && k + 1 < argc) {
      sizes = parse_list(argv[++k]);
    } else if (a == "--repeat" && k + 1 < argc) {
      repeat = std::atoi(argv[++k]);
      if (repeat < 1) usage("--repeat needs R >= 1");
    } else if (a == "--wall") {
      clock.wall = true;
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  for (std::size_t n : sizes) (void)run(n, clock);  // warm-up, not reported
  std::vector<std::vector<Sample>> samples(sizes.size());
  for (int r = 0; r < repeat; ++r) {
    for (std::size_t s = 0; s < sizes.size(); ++s) {
      samples[s].push_back(run(sizes[s], clock));
      std::fprintf(stderr, "repetition %d: followers %zu setup %.4g s tick %.4g s\n", r + 1,
                   sizes[s], samples[s].back().setup_s, samples[s].back().tick_s);
    }
  }
  for (std::size_t s = 0; s < sizes.size(); ++s) {
    std::vector<double> setup, tick;
    for (const Sample& x : samples[s]) {
      setup.push_back(x.setup_s);
      tick.push_back(x.tick_s);
    }
    std::printf("{\"bench\":\"network_setup\",\"followers\":%zu,\"setup_s\":%.4g,\"tick_s\":%.4g}\n",
                sizes[s], median(setup), median(tick));
  }
  return 0;
}

}  // namespace
}  // namespace railcosim::bench

int main(int argc, char** argv) { return railcosim::bench::main_impl(argc, argv); }
