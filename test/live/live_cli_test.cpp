// `railcosim live` as a user runs it (tools/railcosim/live_command.cpp): its options are checked
// like the scenario file, and the output folder is whole or absent.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
  bool exited(int code) const { return WIFEXITED(status) && WEXITSTATUS(status) == code; }
  std::string how() const {
    return (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                              : "signal " + std::to_string(WTERMSIG(status))) + "; stderr: " + slurp(err);
  }
};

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

}  // namespace
}  // namespace railcosim::live
#endif
