// Campaign benchmark: the same campaign run by `railcosim campaign` at -j 1 and -j N, each in a
// child process of its own (so that peak RSS is that campaign's), into a fresh folder, rounds
// alternating the order of the job counts so that drift of a noisy machine hits both alike.
// The campaign (default): the paper's attack on train 3 at h = 10 ms, attacks[0].end over 10
// values x 20 replicates = 200 runs (and 20 golden runs). Prints JSON lines:
//   {"bench":"campaign","jobs":J,"round":R,"runs":200,"wall_s":W,"runs_per_s":X,"peak_rss_kib":M}
// and, per job count, the medians over the rounds:
//   {"bench":"campaign","jobs":J,"summary":true,"runs":200,"runs_per_s":X,"speedup_vs_j1":S,
//    "peak_rss_kib":M,"per_worker_rss_kib":(M - M_j1) / (J - 1)}
//
// USE
//   campaign_benchmark [--railcosim PATH] [--jobs 1,2] [--rounds 3] [--replicates 20]
//   campaign_benchmark --write-campaign > c.yaml     # the campaign file, to run by hand
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Options {
  std::string railcosim;
  std::vector<int> jobs{1, 2};
  int rounds = 3;
  int replicates = 20;
  bool write = false;
};

std::string campaign_text(const Options& o) {
  std::ostringstream y;
  y << "name: bench-attack-train3\n"
    << "description: campaign benchmark, the paper's attack on train 3 at h = 10 ms\n"
    << "base: " << RAILCOSIM_SOURCE_DIR << "/scenarios/paper/attack-train3.yaml\n"
    << "grid:\n"
    << "  simulation.sampling_period: [0.01]\n"
    << "  attacks[0].end: [31, 32, 33, 34, 35, 36, 37, 38, 39, 40]\n"
    << "replicates: " << o.replicates << "\n";
  return y.str();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Measurement {
  double wall_s = 0.0;
  long peak_rss_kib = 0;
};

Measurement run_child(const Options& o, const std::string& file, const std::string& out, int jobs) {
  std::error_code ec;
  fs::remove_all(out, ec);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string j = std::to_string(jobs);
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(126);
    execl(o.railcosim.c_str(), o.railcosim.c_str(), "campaign", file.c_str(), "--out", out.c_str(), "-j", j.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "campaign_benchmark: " << o.railcosim << " campaign failed (status " << status << ")\n";
    std::exit(1);
  }
  fs::remove_all(out, ec);
  return {wall, usage.ru_maxrss};
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.railcosim = (fs::path(argv[0]).parent_path() / ".." / "railcosim").lexically_normal().string();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "campaign_benchmark: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--railcosim") o.railcosim = next();
    else if (a == "--rounds") o.rounds = std::stoi(next());
    else if (a == "--replicates") o.replicates = std::stoi(next());
    else if (a == "--write-campaign") o.write = true;
    else if (a == "--jobs") {
      o.jobs.clear();
      std::stringstream list(next());
      for (std::string j; std::getline(list, j, ',');) o.jobs.push_back(std::stoi(j));
    } else {
      std::cerr << "usage: campaign_benchmark [--railcosim PATH] [--jobs 1,2] [--rounds 3] [--replicates 20] "
                   "[--write-campaign]\n";
      return 2;
    }
  }
  if (o.write) {
    std::cout << campaign_text(o);
    return 0;
  }
  if (std::find(o.jobs.begin(), o.jobs.end(), 1) == o.jobs.end()) o.jobs.insert(o.jobs.begin(), 1);
  const fs::path dir = fs::temp_directory_path() / ("railcosim-campaign-bench-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "campaign.yaml").string();
  std::ofstream(file) << campaign_text(o);
  const int runs = 10 * o.replicates;

  std::vector<std::vector<Measurement>> by_jobs(o.jobs.size());
  for (int round = 0; round < o.rounds; ++round) {
    std::vector<std::size_t> order(o.jobs.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = round % 2 ? order.size() - 1 - k : k;
    for (std::size_t k : order) {
      const Measurement m = run_child(o, file, (dir / "out").string(), o.jobs[k]);
      by_jobs[k].push_back(m);
      std::printf("{\"bench\":\"campaign\",\"jobs\":%d,\"round\":%d,\"runs\":%d,\"wall_s\":%.3f,\"runs_per_s\":%.2f,"
                  "\"peak_rss_kib\":%ld}\n",
                  o.jobs[k], round + 1, runs, m.wall_s, runs / m.wall_s, m.peak_rss_kib);
      std::fflush(stdout);
    }
  }
  double j1_rate = 0.0, j1_rss = 0.0;
  for (std::size_t k = 0; k < o.jobs.size(); ++k) {
    std::vector<double> rates, rss;
    for (const Measurement& m : by_jobs[k]) {
      rates.push_back(runs / m.wall_s);
      rss.push_back(static_cast<double>(m.peak_rss_kib));
    }
    const double rate = median(rates), mem = median(rss);
    if (o.jobs[k] == 1) j1_rate = rate, j1_rss = mem;
    std::printf("{\"bench\":\"campaign\",\"jobs\":%d,\"summary\":true,\"runs\":%d,\"runs_per_s\":%.2f,"
                "\"speedup_vs_j1\":%.3f,\"peak_rss_kib\":%.0f",
                o.jobs[k], runs, rate, rate / j1_rate, mem);
    if (o.jobs[k] > 1) std::printf(",\"per_worker_rss_kib\":%.0f", (mem - j1_rss) / (o.jobs[k] - 1));
    std::printf("}\n");
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return 0;
}
