// The railcosim command under output faults and on damaged run folders (issue 10): every case
// ends with a message and its exit status (1 write error, 2 damaged input, 3 refused --out),
// never a signal, and the previous folder stays.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#ifdef RAILCOSIM_CLI  // the railcosim program's path (test/outputs/extra.cmake)
namespace {
namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const fs::path kWork = fs::path(RAILCOSIM_BINARY_DIR) / "test-cli-output-faults";
const std::string kScenario = (kSource / "scenarios/paper/attack-train3.yaml").string();

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void put(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes; }

fs::path fresh(const std::string& name) {
  const fs::path dir = kWork / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Cli {
  int status = 0;       // waitpid status
  std::string err;      // stderr
  bool exited(int code) const { return WIFEXITED(status) && WEXITSTATUS(status) == code; }
  std::string how() const {
    return WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                             : "signal " + std::to_string(WTERMSIG(status)) + ": " + err;
  }
};

// Starts `railcosim ARGS` with stdout to /dev/null and stderr to `err_file`; `before_exec` runs in
// the child (resource limits). Returns the pid.
pid_t start(const std::vector<std::string>& args, const fs::path& err_file,
            const std::function<void()>& before_exec = {}) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::signal(SIGXFSZ, SIG_DFL);  // what a shell gives it: the CLI must set its own disposition
    if (before_exec) before_exec();
    std::freopen("/dev/null", "w", stdout);
    std::freopen(err_file.c_str(), "w", stderr);
    std::vector<char*> argv{const_cast<char*>(RAILCOSIM_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(RAILCOSIM_CLI, argv.data());
    ::_exit(127);
  }
  return pid;
}

Cli finish(pid_t pid, const fs::path& err_file) {
  Cli r;
  ::waitpid(pid, &r.status, 0);
  r.err = slurp(err_file);
  return r;
}

Cli cli(const std::vector<std::string>& args, const fs::path& work, const std::function<void()>& before_exec = {}) {
  const fs::path err = work.string() + ".stderr";
  return finish(start(args, err, before_exec), err);
}

std::uint64_t seed_of(const fs::path& run) {
  return nlohmann::json::parse(slurp(run / "summary.json")).at("seed").get<std::uint64_t>();
}

// ------------------------------------------------------------------ write errors, SIGXFSZ

TEST(CliOutputFaults, AFileSizeLimitIsAMessageAndExit1AndKeepsTheOldFolder) {
  const fs::path dir = fresh("fsize");
  const fs::path out = dir / "run";
  ASSERT_TRUE(cli({"run", kScenario, "--out", out.string(), "--seed", "1", "--set", "simulation.duration=40"}, dir).exited(0));
  const Cli r = cli({"run", kScenario, "--out", out.string(), "--force", "--seed", "2"}, dir, [] {
    const rlimit limit{64 * 1024, 64 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
  });
  EXPECT_TRUE(r.exited(1)) << r.how();
  // The last line is the message: a slow build (ASan) prints progress before it ("\r..." lines
  // that overwrite each other), and the message must start on a line of its own (it did not).
  const std::string last = r.err.substr(r.err.find_last_of('\n', r.err.size() >= 2 ? r.err.size() - 2 : 0) + 1);
  EXPECT_EQ(last.rfind("railcosim: cannot write ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find((dir / ".run.partial").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(std::strerror(EFBIG)), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(out.string() + " is unchanged"), std::string::npos) << r.err;
  EXPECT_EQ(seed_of(out), 1u);
  EXPECT_FALSE(fs::exists(dir / ".run.partial"));
  EXPECT_FALSE(fs::exists(dir / ".run.old"));
}

// packets.pcap (outputs.pcap) over the limit: the same message and exit 1, and no folder at all.
TEST(CliOutputFaults, AFileSizeLimitOnPacketsPcapIsAMessageAndExit1AndLeavesNothing) {
  const fs::path dir = fresh("fsize-pcap");
  const fs::path out = dir / "run";
  const Cli r = cli({"run", kScenario, "--out", out.string(), "--no-report", "--set", "outputs.files=[]", "--set",
                     "outputs.pcap=true", "--set", "simulation.duration=40"},
                    dir, [] {
                      const rlimit limit{64 * 1024, 64 * 1024};
                      ::setrlimit(RLIMIT_FSIZE, &limit);
                    });
  EXPECT_TRUE(r.exited(1)) << r.how();
  EXPECT_NE(r.err.find("railcosim: cannot write " + (dir / ".run.partial" / "packets.pcap.tmp").string() + ": " +
                       std::strerror(EFBIG)),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / ".run.partial"));
}

// ------------------------------------------------------------------ --force and the lock

TEST(CliOutputFaults, ForceOnAnythingButARunFolderExits3AndTouchesNothing) {
  const fs::path dir = fresh("force");
  fs::create_directory(dir / "home");
  put(dir / "home/notes.txt", "mine\n");
  put(dir / "file", "mine\n");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  for (const char* name : {"home", "file", "fifo"}) {
    SCOPED_TRACE(name);
    const Cli r = cli({"run", kScenario, "--out", (dir / name).string(), "--force"}, dir);
    EXPECT_TRUE(r.exited(3)) << r.how();
    EXPECT_EQ(r.err.rfind("railcosim: " + (dir / name).string(), 0), 0u) << r.err;
    EXPECT_NE(r.err.find("--force replaces only a folder written by railcosim run"), std::string::npos) << r.err;
  }
  EXPECT_EQ(slurp(dir / "home/notes.txt"), "mine\n");
  EXPECT_EQ(slurp(dir / "file"), "mine\n");
  EXPECT_TRUE(fs::is_fifo(dir / "fifo"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 3u);  // no lock, no temporary folder
}

// The audit's case: files and a folder the user added to a run folder; --force must not delete them.
TEST(CliOutputFaults, ForceOnARunFolderHoldingTheUsersFilesExits3AndTouchesNothing) {
  const fs::path dir = fresh("force-foreign");
  const fs::path out = dir / "q1";
  ASSERT_TRUE(cli({"run", kScenario, "--out", out.string(), "--seed", "1"}, dir).exited(0));
  put(out / "mynotes.txt", "mine\n");
  fs::create_directory(out / "analysis");
  put(out / "analysis/nb.ipynb", "x\n");
  const Cli r = cli({"run", kScenario, "--out", out.string(), "--force", "--seed", "2"}, dir);
  EXPECT_TRUE(r.exited(3)) << r.how();
  EXPECT_EQ(r.err, "railcosim: " + out.string() +
                       " holds analysis/, mynotes.txt, which railcosim does not write; --force replaces a run folder as "
                       "a whole and would delete them: move them out of " + out.string() + ", or choose another --out\n");
  EXPECT_EQ(slurp(out / "mynotes.txt"), "mine\n");
  EXPECT_EQ(slurp(out / "analysis/nb.ipynb"), "x\n");
  EXPECT_EQ(seed_of(out), 1u);
}

TEST(CliOutputFaults, ASecondConcurrentRunIntoTheSameOutExits3AtOnce) {
  const fs::path dir = fresh("lock");
  const fs::path out = dir / "run";
  const fs::path first_err = dir.string() + ".first.stderr";
  const pid_t first = start({"run", kScenario, "--out", out.string(), "--seed", "1"}, first_err);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(dir / ".run.partial") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ::kill(first, SIGSTOP);  // hold the first run inside its simulation
  ASSERT_TRUE(fs::exists(dir / ".run.partial"));
  const auto t1 = std::chrono::steady_clock::now();
  const Cli second = cli({"run", kScenario, "--out", out.string(), "--force", "--seed", "2"}, dir);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  ::kill(first, SIGCONT);
  const Cli r = finish(first, first_err);
  EXPECT_TRUE(second.exited(3)) << second.how();
  EXPECT_NE(second.err.find("railcosim: another railcosim run is writing " + out.string()), std::string::npos)
      << second.err;
  EXPECT_LT(took, 2.0);
  EXPECT_TRUE(r.exited(0)) << r.how();
  EXPECT_EQ(seed_of(out), 1u);
}

// ------------------------------------------------------------------ unwritable --out

TEST(CliOutputFaults, AnUnwritableOutIsRefusedBeforeTheSimulation) {
  const fs::path dir = fresh("unwritable");
  put(dir / "file", "x\n");
  // 1000 s simulated would take many seconds; the refusal must come at once.
  const auto t0 = std::chrono::steady_clock::now();
  const Cli r = cli({"run", kScenario, "--out", (dir / "file/run").string(), "--set", "simulation.duration=1000"}, dir);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  EXPECT_TRUE(r.exited(1)) << r.how();
  EXPECT_EQ(r.err.rfind("railcosim: cannot write the output folder " + (dir / "file/run").string() + ": ", 0), 0u)
      << r.err;
}

// ------------------------------------------------------------------ report on a damaged folder

// A finished run folder (no report) for the damage tests of one test: each copies it. One per
// test, since ctest runs every test in a process of its own, in parallel.
const fs::path& pristine() {
  static const fs::path dir = [] {
    const fs::path d =
        fresh(std::string("pristine-") + ::testing::UnitTest::GetInstance()->current_test_info()->name()) / "run";
    const Cli r = cli({"run", kScenario, "--out", d.string(), "--no-report", "--set", "simulation.duration=40"},
                      d.parent_path());
    EXPECT_TRUE(r.exited(0)) << r.how();
    return d;
  }();
  return dir;
}

fs::path damaged_copy(const std::string& name) {
  const fs::path dir = fresh("damage-" + name) / "run";
  fs::copy(pristine(), dir, fs::copy_options::recursive);
  return dir;
}

// `railcosim report DIR` exits 2 with "DIR/FILE:..." and writes no report.
void expect_damage(const fs::path& dir, const std::string& file, bool with_line = true) {
  const Cli r = cli({"report", dir.string()}, dir);
  EXPECT_TRUE(r.exited(2)) << r.how() << " " << r.err;
  const std::string prefix = (dir / file).string() + ":";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
  if (with_line && r.err.rfind(prefix, 0) == 0) {
    const std::size_t digits = r.err.find_first_not_of("0123456789", prefix.size());
    EXPECT_GT(digits, prefix.size()) << "no line number: " << r.err;
  }
  EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  EXPECT_FALSE(fs::exists(dir / "report.html.tmp"));
}

TEST(CliReportDamage, AnUndamagedFolderExits0) {
  const fs::path dir = damaged_copy("none");
  const Cli r = cli({"report", dir.string()}, dir);
  EXPECT_TRUE(r.exited(0)) << r.how();
  EXPECT_TRUE(fs::exists(dir / "report.html"));
}

TEST(CliReportDamage, ACsvCutMidLineExits2WithFileAndLine) {
  for (const char* f : {"timeseries.csv", "events.csv", "packets.csv"}) {
    const fs::path dir = damaged_copy(std::string("cut-") + f);
    const std::string text = slurp(dir / f);
    put(dir / f, text.substr(0, text.size() * 2 / 3 + 3));
    expect_damage(dir, f);
  }
}

TEST(CliReportDamage, AShortRowExits2WithFileAndLine) {
  const fs::path dir = damaged_copy("short-row");
  std::string text = slurp(dir / "timeseries.csv");
  const std::size_t end = text.find('\n', text.find('\n') + 1);
  text.erase(text.rfind(',', end), end - text.rfind(',', end));
  put(dir / "timeseries.csv", text);
  expect_damage(dir, "timeseries.csv");
}

TEST(CliReportDamage, AMissingColumnExits2WithFileAndLine) {
  for (const char* f : {"timeseries.csv", "events.csv", "packets.csv"}) {
    const fs::path dir = damaged_copy(std::string("column-") + f);
    std::string text = slurp(dir / f);
    text.replace(0, text.find(','), "nonsense");
    put(dir / f, text);
    expect_damage(dir, f);
  }
}

TEST(CliReportDamage, RandomBytesExit2WithFileAndLine) {
  for (const char* f : {"timeseries.csv", "events.csv", "packets.csv"}) {
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
      SCOPED_TRACE(std::string(f) + " seed " + std::to_string(seed));
      const fs::path dir = damaged_copy("random-" + std::to_string(seed) + "-" + f);
      std::string text = slurp(dir / f);
      std::uint32_t x = seed;
      auto next = [&x] { return x = x * 1664525u + 1013904223u; };
      if (seed % 3 == 0) {  // the whole file replaced
        text.assign(4096 + seed * 1000, '\0');
        for (char& c : text) c = static_cast<char>(next() >> 24);
      } else {  // a run of random bytes somewhere inside
        const std::size_t at = next() % text.size(), n = std::min<std::size_t>(200, text.size() - at);
        for (std::size_t i = 0; i < n; ++i) text[at + i] = static_cast<char>(next() >> 24);
      }
      put(dir / f, text);
      expect_damage(dir, f);
    }
  }
}

TEST(CliReportDamage, AMissingCsvListedInSummaryExits2NamingIt) {
  for (const char* f : {"timeseries.csv", "events.csv", "packets.csv"}) {
    const fs::path dir = damaged_copy(std::string("missing-") + f);
    fs::remove(dir / f);
    expect_damage(dir, f, false);
  }
}

TEST(CliReportDamage, AMissingOrDamagedSummaryExits2NamingIt) {
  {
    const fs::path dir = damaged_copy("summary-missing");
    fs::remove(dir / "summary.json");
    expect_damage(dir, "summary.json", false);
  }
  const std::string good = slurp(pristine() / "summary.json");
  std::uint32_t x = 7;
  std::string random(3000, '\0');
  for (char& c : random) c = static_cast<char>((x = x * 1664525u + 1013904223u) >> 24);
  std::string wrong_type = good;
  wrong_type.replace(wrong_type.find("\"trains\": ["), 11, "\"trains\": [7, ");
  const std::pair<const char*, std::string> cases[] = {
      {"cut", good.substr(0, good.size() / 2)}, {"empty", ""}, {"random", random}, {"array", "[1, 2]\n"},
      {"wrong-type", wrong_type}};
  for (const auto& [name, bytes] : cases) {
    SCOPED_TRACE(name);
    const fs::path dir = damaged_copy(std::string("summary-") + name);
    put(dir / "summary.json", bytes);
    expect_damage(dir, "summary.json", false);
  }
}

}  // namespace
#endif  // RAILCOSIM_CLI
