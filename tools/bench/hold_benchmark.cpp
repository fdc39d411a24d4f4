// hold_benchmark: the classic hold model on railcosim's engine, on ns-3 3.37's schedulers (when
// Debian's libns3-dev is installed) and on a bare 4-ary heap of 16-byte structs.
//
// HOW TO RUN
//   cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release
//   cmake --build build/release -j2 --target hold_benchmark
//   build/release/tools/bench/hold_benchmark --repeat 3     # full run, medians of 3 (~3-4 min)
//   build/release/tools/bench/hold_benchmark --quick        # 10x fewer events (~15 s)
// Options: --repeat N (default 1; the repetitions are interleaved and stdout gets the median),
//   --quick, --pending 1000,100000 (default 10,1000,100000,1000000), --engine NAME (a substring:
//   railcosim, ns3, ns3-heap, bare, ...; repeatable), --bench hold|hold-cancel, --seed S,
//   --with-slow (also runs ns-3's calendar queue at P > 2*10^5, whose fill alone takes minutes).
//
// THE MODEL. P events are pending at any time. Each event, when it runs, schedules one new event at
// now + Exp(1) s (drawn from railcosim's RandomStream, converted to integer ns, so every engine
// gets the very same draws in the same order). After a warm-up of max(P, 10^6) events the clock
// runs for 3*10^6 events (a tenth of both with --quick). Slow engines (ns-3's Calendar queue
// degrades badly at large P) are cut short by wall-time budgets: 1.5 s of warm-up and 2.5 s of
// measurement (0.5 s each with --quick); such rows say "capped":true. The timing is taken from
// inside the handlers, so every engine pays the same bookkeeping per event. Since ties are broken
// by insertion order on every engine, all engines that were not capped end at the same simulated
// time; the program checks that.
//   "hold-cancel": each event draws two delays, schedules two events and cancels the second at
//   once, so P stays constant while half of all scheduled events are cancelled. Only executed
//   events are counted.
//
// OUTPUT. One JSON object per line on stdout, for example
//   {"bench":"hold","engine":"railcosim","pending":1000,"events_per_s":1.5e+07,
//    "wall_events_per_s":1.4e+07}
// "events_per_s" counts per second of the thread's CPU time (on a quiet machine the same as wall
// time; on a loaded one it leaves out the time spent waiting for a core, which is what makes
// runs comparable there); "wall_events_per_s" per second of wall time. --wall makes
// "events_per_s" wall time (and drops the second field). With --repeat N > 1 the line carries the
// medians, plus "repeat", "min" and "max". Progress goes to stderr.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/scheduler.h"
#include "core/time.h"
#include "tools/bench/hold_common.h"

namespace railcosim::bench {
namespace {

// ---------------------------------------------------------------------------------------------
// railcosim
struct RailcosimRun {
  core::Scheduler scheduler;
  core::RandomStream rng;
  Meter meter;
  RailcosimRun(const HoldConfig& c) : rng(c.seed, "hold"), meter(c) {}
  void finish() {
    meter.set_end_time_ns(scheduler.now().ns());
    scheduler.stop();
  }
};

struct HoldHandler {  // 8 bytes: lives inline in the scheduler's event record
  RailcosimRun* run;
  void operator()() const {
    if (run->meter.tick()) run->finish();
    run->scheduler.schedule_after(core::Time::from_ns(exp_delay_ns(run->rng)), HoldHandler{run},
                                  "hold");
  }
};

struct CancelledHandler {
  void operator()() const {
    std::fprintf(stderr, "hold_benchmark: a cancelled railcosim event ran\n");
    std::abort();
  }
};

struct HoldCancelHandler {
  RailcosimRun* run;
  void operator()() const {
    if (run->meter.tick()) run->finish();
    const auto keep = core::Time::from_ns(exp_delay_ns(run->rng));
    const auto drop = core::Time::from_ns(exp_delay_ns(run->rng));
    run->scheduler.schedule_after(keep, HoldCancelHandler{run}, "hold");
    const core::EventId id = run->scheduler.schedule_after(drop, CancelledHandler{}, "dropped");
    run->scheduler.cancel(id);
  }
};

HoldResult railcosim_hold(const HoldConfig& config) {
  RailcosimRun run(config);
  for (std::size_t i = 0; i < config.pending; ++i) {
    const auto at = core::Time::from_ns(exp_delay_ns(run.rng));
    if (config.cancel_mix) {
      run.scheduler.schedule_at(at, HoldCancelHandler{&run}, "hold");
    } else {
      run.scheduler.schedule_at(at, HoldHandler{&run}, "hold");
    }
  }
  run.scheduler.run();
  if (!run.meter.finished()) {
    std::fprintf(stderr, "hold_benchmark: railcosim run ended early\n");
    std::abort();
  }
  return HoldResult{run.meter.events_per_s(), run.meter.wall_events_per_s(),
                    run.meter.end_time_ns(), run.meter.capped()};
}

// ---------------------------------------------------------------------------------------------
// A bare 4-ary min-heap of 16-byte records, no callbacks: the practical limit of any engine that
// pops an event and then pushes its successor. (railcosim's engine does not: a handler's first
// event replaces the running event's record at the root, one sift instead of two, so it can beat
// this heap: measured on 2026-12-22 at every P, docs/model.md §1.)
class Bare4aryHeap {
 public:
  struct Entry {
    std::int64_t time;
    std::uint64_t seq;
  };
  static_assert(sizeof(Entry) == 16);

  void reserve(std::size_t n) { h_.reserve(n); }
  void push(Entry e) {
    std::size_t hole = h_.size();
    h_.push_back(e);
    Entry* h = h_.data();
    while (hole > 0) {
      const std::size_t parent = (hole - 1) >> 2;
      if (!before(e, h[parent])) break;
      h[hole] = h[parent];
      hole = parent;
    }
    h[hole] = e;
  }
  Entry pop() {
    const Entry top = h_.front();
    const Entry last = h_.back();
    h_.pop_back();
    const std::size_t n = h_.size();
    if (n == 0) return top;
    Entry* h = h_.data();
    std::size_t hole = 0;
    for (;;) {
      const std::size_t first = 4 * hole + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t end = std::min(first + 4, n);
      for (std::size_t c = first + 1; c < end; ++c) {
        if (before(h[c], h[best])) best = c;
      }
      if (!before(h[best], last)) break;
      h[hole] = h[best];
      hole = best;
    }
    h[hole] = last;
    return top;
  }
  bool empty() const { return h_.empty(); }

 private:
  static bool before(const Entry& a, const Entry& b) {
    return a.time < b.time || (a.time == b.time && a.seq < b.seq);
  }
  std::vector<Entry> h_;
};

HoldResult bare_hold(const HoldConfig& config) {
  core::RandomStream rng(config.seed, "hold");
  Meter meter(config);
  Bare4aryHeap heap;
  std::uint64_t seq = 0;
  for (std::size_t i = 0; i < config.pending; ++i) heap.push({exp_delay_ns(rng), seq++});
  while (!heap.empty()) {
    const std::int64_t now = heap.pop().time;
    if (meter.tick()) {
      meter.set_end_time_ns(now);
      break;
    }
    heap.push({now + exp_delay_ns(rng), seq++});
  }
  return HoldResult{meter.events_per_s(), meter.wall_events_per_s(), meter.end_time_ns(),
                    meter.capped()};
}

// ---------------------------------------------------------------------------------------------
struct Engine {
  const char* name;
  const char* ns3_type;  // nullptr for the non-ns-3 engines
  bool supports_cancel;
  std::size_t max_pending;  // larger P is skipped unless --with-slow
};

constexpr std::size_t kAny = static_cast<std::size_t>(-1);

const std::vector<Engine>& engines() {
  static const std::vector<Engine> all = {
      {"railcosim", nullptr, true, kAny},
#ifdef RAILCOSIM_BENCH_HAVE_NS3
      {"ns3-map", "ns3::MapScheduler", true, kAny},
      {"ns3-heap", "ns3::HeapScheduler", true, kAny},
      // Filling ns-3 3.37's calendar queue with 10^6 Exp(1) events alone takes over a minute.
      {"ns3-calendar", "ns3::CalendarScheduler", true, 200'000},
      {"ns3-priority-queue", "ns3::PriorityQueueScheduler", true, kAny},
#endif
      {"bare-4ary", nullptr, false, kAny},
  };
  return all;
}

HoldResult run_one(const Engine& e, const HoldConfig& c) {
#ifdef RAILCOSIM_BENCH_HAVE_NS3
  if (e.ns3_type != nullptr) return ns3_hold(e.ns3_type, c);
#endif
  if (std::strcmp(e.name, "bare-4ary") == 0) return bare_hold(c);
  return railcosim_hold(c);
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "hold_benchmark: %s\nusage: hold_benchmark [--quick] [--repeat N] "
               "[--pending P1,P2,...] [--engine NAME]... [--bench hold|hold-cancel] [--seed S] "
               "[--with-slow] [--wall]\n",
               why);
  std::exit(2);
}

std::vector<std::size_t> parse_list(const char* s) {
  std::vector<std::size_t> out;
  std::string text(s);
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);  // accepts 1e6
    if (item.empty() || *end != '\0' || !(v >= 1)) usage("bad --pending list");
    out.push_back(static_cast<std::size_t>(v));
    pos = comma + 1;
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main_impl(int argc, char** argv) {
  bool quick = false;
  bool with_slow = false;
  bool wall_clock = false;
  int repeat = 1;
  std::uint64_t seed = HoldConfig{}.seed;
  std::vector<std::size_t> pendings = {10, 1'000, 100'000, 1'000'000};
  std::vector<std::string> engine_filters;
  std::vector<std::string> benches = {"hold", "hold-cancel"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--quick") {
      quick = true;
    } else if (a == "--wall") {
      wall_clock = true;
    } else if (a == "--with-slow") {
      with_slow = true;
    } else if (a == "--repeat") {
      repeat = std::atoi(value());
      if (repeat < 1) usage("--repeat needs N >= 1");
    } else if (a == "--pending") {
      pendings = parse_list(value());
    } else if (a == "--engine") {
      engine_filters.emplace_back(value());
    } else if (a == "--bench") {
      const std::string b = value();
      if (b != "hold" && b != "hold-cancel") usage("--bench is hold or hold-cancel");
      benches = {b};
    } else if (a == "--seed") {
      seed = std::strtoull(value(), nullptr, 10);
    } else if (a == "--help" || a == "-h") {
      usage("the hold model, one JSON object per line");
    } else {
      usage(("unknown option " + a).c_str());
    }
  }
  auto selected = [&](const Engine& e) {
    if (engine_filters.empty()) return true;
    for (const auto& f : engine_filters) {
      if (std::string(e.name).find(f) != std::string::npos) return true;
    }
    return false;
  };

  using Key = std::tuple<std::size_t, std::size_t, std::size_t>;  // pending, bench, engine index
  struct Samples {
    std::vector<double> rates;       // by the chosen clock
    std::vector<double> wall_rates;  // by wall time
    bool capped = false;
  };
  std::map<Key, Samples> samples;
  std::vector<Key> order;
  const auto& all = engines();
  auto print = [&](const char* bench, const char* engine, std::size_t p, double rate,
                   double wall_rate, bool capped, const std::vector<double>* runs) {
    std::printf("{\"bench\":\"%s\",\"engine\":\"%s\",\"pending\":%zu,\"events_per_s\":%.4g", bench,
                engine, p, rate);
    if (!wall_clock) std::printf(",\"wall_events_per_s\":%.4g", wall_rate);
    if (runs != nullptr) {
      std::printf(",\"repeat\":%zu,\"min\":%.4g,\"max\":%.4g", runs->size(),
                  *std::min_element(runs->begin(), runs->end()),
                  *std::max_element(runs->begin(), runs->end()));
    }
    if (capped) std::printf(",\"capped\":true");
    std::printf("}\n");
    std::fflush(stdout);
  };
  for (int r = 0; r < repeat; ++r) {
    for (std::size_t pi = 0; pi < pendings.size(); ++pi) {
      const std::size_t p = pendings[pi];
      for (std::size_t bi = 0; bi < benches.size(); ++bi) {
        HoldConfig config;
        config.pending = p;
        config.cancel_mix = benches[bi] == "hold-cancel";
        config.seed = seed;
        const std::uint64_t scale = quick ? 10 : 1;
        config.warmup = std::max<std::uint64_t>(p, 1'000'000 / scale);
        config.measured = 3'000'000 / scale;
        if (quick) {
          config.warmup_budget_s = 0.5;
          config.measure_budget_s = 0.5;
        }
        std::int64_t reference_end = -1;
        for (std::size_t ei = 0; ei < all.size(); ++ei) {
          const Engine& e = all[ei];
          if (!selected(e) || (config.cancel_mix && !e.supports_cancel)) continue;
          if (p > e.max_pending && !with_slow) {
            if (r == 0) {
              std::fprintf(stderr, "hold_benchmark: skipping %s %s at P=%zu (slow; --with-slow)\n",
                           benches[bi].c_str(), e.name, p);
            }
            continue;
          }
          const HoldResult res = run_one(e, config);
          if (!res.capped) {
            if (reference_end < 0) {
              reference_end = res.end_time_ns;
            } else if (res.end_time_ns != reference_end) {
              std::fprintf(stderr,
                           "hold_benchmark: %s ended at %lld ns, another engine at %lld ns: the "
                           "engines did not run the same events\n",
                           e.name, static_cast<long long>(res.end_time_ns),
                           static_cast<long long>(reference_end));
              return 1;
            }
          }
          const Key key{pi, bi, ei};
          if (r == 0) order.push_back(key);
          const double rate = wall_clock ? res.wall_events_per_s : res.events_per_s;
          samples[key].rates.push_back(rate);
          samples[key].wall_rates.push_back(res.wall_events_per_s);
          samples[key].capped = samples[key].capped || res.capped;
          if (repeat == 1) {
            print(benches[bi].c_str(), e.name, p, rate, res.wall_events_per_s, res.capped, nullptr);
          } else {
            std::fprintf(stderr, "run %d/%d: %s %s P=%zu %.4g events/s (wall %.4g)%s\n", r + 1,
                         repeat, benches[bi].c_str(), e.name, p, rate, res.wall_events_per_s,
                         res.capped ? " (capped)" : "");
          }
        }
      }
    }
  }
  if (repeat > 1) {
    for (const Key& key : order) {
      const auto [pi, bi, ei] = key;
      const Samples& s = samples[key];
      print(benches[bi].c_str(), all[ei].name, pendings[pi], median(s.rates), median(s.wall_rates),
            s.capped, &s.rates);
    }
  }
  return 0;
}

}  // namespace
}  // namespace railcosim::bench

int main(int argc, char** argv) { return railcosim::bench::main_impl(argc, argv); }
