// `railcosim live` as a user runs it (tools/railcosim/live_command.cpp): its options are checked
// like the scenario file, and the output folder is whole or absent, even when a signal stops the
// run (the signal is sent to the process itself: a shell's background job would ignore SIGINT).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "live/key_ring.h"
#include "scenarios/scenario_loader.h"
#include "temp_dir.h"

#ifdef RAILCOSIM_CLI  // the railcosim program's path (test/live/extra.cmake)
namespace railcosim::live {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const std::string kPaper = (kSource / "scenarios/paper/no-attack.yaml").string();
const std::string kAttack = (kSource / "scenarios/paper/attack-train3.yaml").string();
const std::string kPlatoons = (kSource / "scenarios/what-if/line-200km-rbc-attack.yaml").string();

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `railcosim ARGS` in a child process, stdout and stderr to files in `dir`.
struct Cli {
  pid_t pid = -1;
  fs::path out, err;
  int status = 0;  // waitpid's
  Cli(const fs::path& dir, const std::vector<std::string>& args) : out(dir / "stdout.txt"), err(dir / "stderr.txt") {
    std::fflush(nullptr);
    pid = ::fork();
    if (pid == 0) {
      std::freopen(out.c_str(), "w", stdout);
      std::freopen(err.c_str(), "w", stderr);
      std::vector<char*> argv{const_cast<char*>(RAILCOSIM_CLI)};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(RAILCOSIM_CLI, argv.data());
      ::_exit(127);
    }
  }
  Cli& wait() {
    ::waitpid(pid, &status, 0);
    return *this;
  }
  // Waits at most `limit` for the process to end; kills it (SIGKILL) if it has not. Whether it ended.
  bool wait_for(std::chrono::milliseconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      if (::waitpid(pid, &status, WNOHANG) == pid) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return false;
  }
  bool signalled(int signal) const { return WIFSIGNALED(status) && WTERMSIG(status) == signal; }
  bool exited(int code) const { return WIFEXITED(status) && WEXITSTATUS(status) == code; }
  std::string how() const {
    return (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                              : "signal " + std::to_string(WTERMSIG(status))) + "; stderr: " + slurp(err);
  }
};

// Whether `file` appeared within `limit`.
bool appears(const fs::path& file, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!fs::exists(file)) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// The names in `dir` that start with `prefix` (the folder, its .partial, its .lock).
std::vector<std::string> entries(const fs::path& dir, const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(LiveCli, CtrlCDuringTheRunLeavesNoFolderAndEndsBySigint) {
  const TempDir d("railcosim-live-cli-");
  const fs::path out = d / "run";
  Cli c(d, {"live", kPaper, "--out", out.string(), "--duration", "60", "--no-report"});
  // endpoints.json is in the new folder once the sockets are bound; then the simulation runs.
  ASSERT_TRUE(appears(out / "endpoints.json", std::chrono::seconds(20))) << c.how();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(::kill(c.pid, SIGINT), 0);
  // At once, not after the 60 s.
  ASSERT_TRUE(c.wait_for(std::chrono::seconds(10))) << "still running 10 s after SIGINT";
  EXPECT_TRUE(c.signalled(SIGINT)) << c.how();
  EXPECT_NE(slurp(c.err).find("railcosim: interrupted by SIGINT: the run stopped; nothing written, " + out.string() +
                              " not created"),
            std::string::npos)
      << c.how();
  // No half-written folder, no temporary one: only the lock file every run leaves beside it.
  EXPECT_EQ(entries(d, ".run"), std::vector<std::string>{".run.lock"});
  EXPECT_FALSE(fs::exists(out));
}

TEST(LiveCli, SigtermWhileWaitingForTheExternalControllerKeepsTheFolderItWasToReplace) {
  const TempDir d("railcosim-live-cli-");
  const fs::path out = d / "run";
  Cli first(d, {"live", kPaper, "--out", out.string(), "--speed", "10", "--duration", "0.2", "--no-report"});
  ASSERT_TRUE(first.wait().exited(0)) << first.how();
  const std::string summary = slurp(out / "summary.json");
  // --force: the old folder stays until the commit; endpoints.json is in .run.partial meanwhile.
  // The external controller never comes: the run would wait live.external_wait (30 s).
  Cli c(d, {"live", kPaper, "--out", out.string(), "--force", "--external", "2", "--no-report"});
  ASSERT_TRUE(appears(d / ".run.partial" / "endpoints.json", std::chrono::seconds(20))) << c.how();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::kill(c.pid, SIGTERM), 0);
  ASSERT_TRUE(c.wait_for(std::chrono::seconds(10))) << "still waiting 10 s after SIGTERM";
  EXPECT_TRUE(c.signalled(SIGTERM)) << c.how();
  EXPECT_NE(slurp(c.err).find("interrupted by SIGTERM: the run stopped; nothing written, " + out.string() + " is unchanged"),
            std::string::npos)
      << c.how();
  EXPECT_EQ(entries(d, ".run"), std::vector<std::string>{".run.lock"});
  EXPECT_EQ(slurp(out / "summary.json"), summary);
  EXPECT_FALSE(fs::exists(out / "external-2.key"));
}

TEST(LiveCli, AKeyFileInTheFolderForceReplacesIsCopiedIntoTheNewFolder) {
  const TempDir d("railcosim-live-cli-");
  const fs::path out = d / "run";
  const std::vector<std::string> quick{"--speed", "10", "--duration", "0.2", "--no-report"};
  std::vector<std::string> args{"live", kPaper, "--out", out.string()};
  args.insert(args.end(), quick.begin(), quick.end());
  ASSERT_TRUE(Cli(d, args).wait().exited(0));
  const KeyRing before = KeyRing::load((out / "live.keys").string());
  // The same keys again, replacing the folder that holds them.
  args.insert(args.end(), {"--force", "--keys", (out / "live.keys").string()});
  Cli again(d, args);
  ASSERT_TRUE(again.wait().exited(0)) << again.how();
  const nlohmann::json endpoints = nlohmann::json::parse(slurp(out / "endpoints.json"));
  EXPECT_EQ(endpoints["keys"].get<std::string>(), (fs::absolute(out) / "live.keys").string());
  ASSERT_TRUE(fs::exists(out / "live.keys"));
  EXPECT_EQ((fs::status(out / "live.keys").permissions() & fs::perms::all), fs::perms::owner_read | fs::perms::owner_write);
  const KeyRing after = KeyRing::load((out / "live.keys").string());
  ASSERT_EQ(after.endpoints(), before.endpoints());
  for (EndpointId id : before.endpoints()) EXPECT_EQ(to_hex(*after.find(id)), to_hex(*before.find(id))) << endpoint_name(id);
  EXPECT_NE(slurp(out / "summary.json").find("\"live.keys\""), std::string::npos);
  // A key file elsewhere stays where it is, named as given.
  const fs::path elsewhere = d / "my.keys";
  fs::copy_file(out / "live.keys", elsewhere);
  args.back() = elsewhere.string();
  Cli given(d, args);
  ASSERT_TRUE(given.wait().exited(0)) << given.how();
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "endpoints.json"))["keys"].get<std::string>(), elsewhere.string());
  EXPECT_FALSE(fs::exists(out / "live.keys"));
}

TEST(LiveCli, DurationIsCheckedLikeSetSimulationDurationBeforeAnythingIsWritten) {
  const TempDir d("railcosim-live-cli-");
  // The attack at 30-34 s after the end of a 2 s run: what `run --set simulation.duration=2` says.
  Cli c(d, {"live", kAttack, "--out", (d / "l3").string(), "--speed", "50", "--duration", "2"});
  c.wait();
  EXPECT_TRUE(c.exited(2)) << c.how();
  EXPECT_NE(slurp(c.err).find(kAttack + ":14:5: error: attacks[0] starts after the end of the run"), std::string::npos)
      << c.how();
  EXPECT_FALSE(fs::exists(d / "l3"));
  // Shorter than a nanosecond: the scenario's check, not the simulator's internal one.
  Cli tiny(d, {"live", kPaper, "--out", (d / "tiny").string(), "--duration", "1e-10"});
  tiny.wait();
  EXPECT_TRUE(tiny.exited(2)) << tiny.how();
  EXPECT_NE(slurp(tiny.err).find("error: simulation.sampling_period is longer than the run"), std::string::npos)
      << tiny.how();
  EXPECT_FALSE(fs::exists(d / "tiny"));
}

TEST(LiveCli, TheFoldersScenarioYamlHasTheDurationThatRan) {
  const TempDir d("railcosim-live-cli-");
  Cli c(d, {"live", kPaper, "--out", (d / "l").string(), "--speed", "10", "--duration", "0.5", "--no-report"});
  c.wait();
  ASSERT_TRUE(c.exited(0)) << c.how();
  EXPECT_EQ(scenarios::load_scenario((d / "l" / "scenario.yaml").string()).simulation.duration_s, 0.5);
  EXPECT_NE(slurp(d / "l" / "summary.json").find("\"duration_s\": 0.5,"), std::string::npos);
}

TEST(LiveCli, AScenarioOfSeveralPlatoonsIsRefusedAtItsPlatoonsKeyWithOnePrefix) {
  const TempDir d("railcosim-live-cli-");
  Cli c(d, {"live", kPlatoons, "--out", (d / "l").string()});
  c.wait();
  EXPECT_TRUE(c.exited(2)) << c.how();
  // The whole of stderr: a scenario error like any other, before the run is announced.
  EXPECT_EQ(slurp(c.err), kPlatoons + ":37:1: error: railcosim live runs one platoon on a fixed RBC map; this scenario "
                                      "has 20 platoons; expected a scenario without platoons (railcosim run runs this one)\n");
  EXPECT_FALSE(fs::exists(d / "l"));
}

TEST(LiveCli, ASpeedOutsideItsRangeOrTooSlowForTheDurationIsAUsageError) {
  const TempDir d("railcosim-live-cli-");
  // Below 0.001 (1e-300 was taken, and the run then waited for ever): at parsing.
  Cli tiny(d, {"live", kPaper, "--out", (d / "l").string(), "--speed", "1e-300"});
  ASSERT_TRUE(tiny.wait_for(std::chrono::seconds(20))) << "--speed 1e-300 still running";
  EXPECT_TRUE(tiny.exited(2)) << tiny.how();
  EXPECT_EQ(slurp(tiny.err), "--speed: 1e-300 is not a number in [0.001, 1e9]\nRun with --help for more information.\n");
  // In range, but 20000 s at 0.001 would take 2e7 s of wall-clock time: before the run is announced.
  Cli slow(d, {"live", kPaper, "--out", (d / "l").string(), "--speed", "0.001", "--duration", "20000"});
  ASSERT_TRUE(slow.wait_for(std::chrono::seconds(20))) << "--speed 0.001 --duration 20000 still running";
  EXPECT_TRUE(slow.exited(2)) << slow.how();
  EXPECT_EQ(slurp(slow.err), "railcosim: --speed 0.001: 20000 s simulated would take 2e+07 s of wall-clock time; "
                             "expected a speed >= 0.002 for this duration (a live run takes at most 1e7 s)\n");
  EXPECT_FALSE(fs::exists(d / "l"));
}

TEST(LiveCli, DurationsRangeIsTheScenariosAsTheDocsAndHelpSay) {
  const TempDir d("railcosim-live-cli-");
  // docs/live.md's example: the value checked as simulation.duration, the message naming the option.
  Cli big(d, {"live", kPaper, "--out", (d / "l").string(), "--duration", "1e12"});
  big.wait();
  EXPECT_TRUE(big.exited(2)) << big.how();
  EXPECT_EQ(slurp(big.err),
            "--duration 1e+12: error: simulation.duration = 1e+12 is out of range; expected a number in (0, 1e+07] (s)\n");
  Cli text(d, {"live", kPaper, "--out", (d / "l").string(), "--duration", "abc"});
  text.wait();
  EXPECT_TRUE(text.exited(2)) << text.how();
  EXPECT_EQ(slurp(text.err).rfind("--duration: abc is not a number\n", 0), 0u) << text.how();
  EXPECT_FALSE(fs::exists(d / "l"));
  // --help says what the options take.
  Cli help(d, {"live", "--help"});
  ASSERT_TRUE(help.wait().exited(0)) << help.how();
  const std::string h = slurp(help.out);
  EXPECT_NE(h.find("--speed FLOAT:X in [0.001, 1e9]"), std::string::npos) << h;
  EXPECT_NE(h.find("at most 1e7 s of wall-clock time"), std::string::npos) << h;
  EXPECT_NE(h.find("--duration FLOAT "), std::string::npos) << h;
  EXPECT_EQ(h.find("X > 0"), std::string::npos) << h;
}

}  // namespace
}  // namespace railcosim::live
#endif
