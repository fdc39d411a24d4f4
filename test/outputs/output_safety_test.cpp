// The run folder is never lost and never written over by mistake (issue 10, "Outputs"):
//  - --force replaces only a folder railcosim wrote (the .railcosim-run marker), nothing else;
//  - a lock refuses a second concurrent run into the same folder at once;
//  - a kill at any step of the final commit leaves the old or the new complete folder (the next
//    run restores the old one if the kill came between the two renames);
//  - a write error (file size limit, disk full) ends the run with the path and the reason, and
//    the old folder stays;
//  - an unwritable --out is refused before the simulation starts.
// Kills and resource limits happen in fork()ed children, so this process is never affected.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "outputs/buffered_file.h"
#include "outputs/output_writer.h"
#include "outputs/report.h"
#include "outputs/report_figures.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"

namespace railcosim::outputs {
namespace {
using namespace railcosim::scenarios;
namespace fs = std::filesystem;

const fs::path kSource(RAILCOSIM_SOURCE_DIR);
const fs::path kWork = fs::path(RAILCOSIM_BINARY_DIR) / "test-output-safety";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A clean folder of its own per test (ctest runs the tests in parallel processes).
fs::path fresh(const std::string& name) {
  const fs::path dir = kWork / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A short run whose folder says which one wrote it: its seed (summary.json "seed").
Scenario seeded(std::uint64_t seed, double duration = 5) {
  Scenario s = load_scenario((kSource / "scenarios/paper/attack-train3.yaml").string());
  s.simulation.duration_s = duration;
  s.simulation.seed = seed;
  return s;
}

RunOptions options(const fs::path& out, bool force = true) {
  RunOptions o;
  o.out_dir = out.string();
  o.force = force;
  return o;
}

// The names in a folder (to check that a refusal touched nothing).
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// A complete run folder: the marker, a summary.json that parses, every file it lists. Its seed.
std::uint64_t complete_run_seed(const fs::path& dir) {
  EXPECT_TRUE(fs::is_regular_file(dir / ".railcosim-run")) << dir;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "summary.json"));
  for (const auto& f : j.at("files")) EXPECT_TRUE(fs::is_regular_file(dir / f.get<std::string>())) << f;
  return j.at("seed").get<std::uint64_t>();
}

// Runs `child` in a fork()ed process; returns its wait status. The child exits 0 when `child`
// returns, 1 with the exception's text in `message_file` when it throws.
int in_child(const std::function<void()>& child, const fs::path& message_file = {}) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 0;
    try {
      child();
    } catch (const std::exception& e) {
      if (!message_file.empty()) std::ofstream(message_file) << e.what();
      code = 1;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// ------------------------------------------------------------------ --force and the marker

TEST(RunFolderMarker, EveryRunFolderHasTheMarkerAndForceReplacesIt) {
  const fs::path dir = fresh("marker");
  run_scenario(seeded(1), options(dir / "run"));
  const std::string marker = slurp(dir / "run/.railcosim-run");
  EXPECT_EQ(marker.rfind("railcosim run folder", 0), 0u) << marker;
  EXPECT_EQ(complete_run_seed(dir / "run"), 1u);
  run_scenario(seeded(2), options(dir / "run"));
  EXPECT_EQ(complete_run_seed(dir / "run"), 2u);
  // Nothing is left beside it but the lock file.
  EXPECT_EQ(listing(dir), (std::set<std::string>{"run", ".run.lock"}));
}

TEST(RunFolderMarker, ForceReplacesAnEmptyFolder) {
  const fs::path dir = fresh("empty");
  fs::create_directory(dir / "run");
  run_scenario(seeded(3), options(dir / "run"));
  EXPECT_EQ(complete_run_seed(dir / "run"), 3u);
}

// The refusal: an OutputExistsError naming the path, and nothing in `dir` changed.
void expect_refused(const fs::path& dir, const fs::path& out, const std::string& says) {
  const std::set<std::string> before = listing(dir);
  try {
    run_scenario(seeded(1), options(out));
    ADD_FAILURE() << "--force replaced " << out;
  } catch (const OutputExistsError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(out.string()), std::string::npos) << m;
    EXPECT_NE(m.find(says), std::string::npos) << m;
  }
  EXPECT_EQ(listing(dir), before);
}

TEST(RunFolderMarker, ForceRefusesAFolderWithoutTheMarker) {
  const fs::path dir = fresh("no-marker");
  fs::create_directory(dir / "home");
  std::ofstream(dir / "home/thesis.tex") << "years of work\n";
  expect_refused(dir, dir / "home", "not a run folder");
  EXPECT_EQ(slurp(dir / "home/thesis.tex"), "years of work\n");
  EXPECT_EQ(listing(dir / "home"), (std::set<std::string>{"thesis.tex"}));
}

TEST(RunFolderMarker, ForceRefusesAPlainFile) {
  const fs::path dir = fresh("plain-file");
  std::ofstream(dir / "notes") << "keep me\n";
  expect_refused(dir, dir / "notes", "not a folder");
  EXPECT_EQ(slurp(dir / "notes"), "keep me\n");
}

TEST(RunFolderMarker, ForceRefusesADeviceNodeAndAFifo) {
  const fs::path dir = fresh("device");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  expect_refused(dir, dir / "fifo", "not a folder");
  EXPECT_TRUE(fs::is_fifo(dir / "fifo"));
  if (::mknod((dir / "null").c_str(), S_IFCHR | 0600, makedev(1, 3)) == 0) {  // needs root
    expect_refused(dir, dir / "null", "not a folder");
    EXPECT_TRUE(fs::is_character_file(dir / "null"));
  }
}

TEST(RunFolderMarker, ForceRefusesASymbolicLink) {
  const fs::path dir = fresh("symlink");
  run_scenario(seeded(1), options(dir / "run"));
  fs::create_directory_symlink("run", dir / "link");
  expect_refused(dir, dir / "link", "symbolic link");
  EXPECT_EQ(complete_run_seed(dir / "run"), 1u);
}

TEST(RunFolderMarker, ForceRefusesACampaignFolder) {
  const fs::path dir = fresh("campaign");
  fs::create_directories(dir / "study/runs");
  std::ofstream(dir / "study/campaign.sqlite") << "SQLite format 3";
  std::ofstream(dir / "study/.railcosim-run") << "railcosim run folder (forged)\n";
  expect_refused(dir, dir / "study", "campaign folder");
  EXPECT_TRUE(fs::exists(dir / "study/campaign.sqlite"));
}

// A campaign's database refers to its kept run folders by place (DIR/runs/NNNNNN): only the
// campaign writes there. --force or not, existing or not, by any spelling of the path.
TEST(RunFolderMarker, ACampaignsKeptRunFolderIsNeverReplacedOrCreatedByARun) {
  const fs::path dir = fresh("campaign-run");
  fs::create_directories(dir / "study/runs");
  std::ofstream(dir / "study/campaign.sqlite") << "SQLite format 3";
  RunHooks campaign;
  campaign.campaign_run = true;
  run_scenario(seeded(1), options(dir / "study/runs/000042"), campaign);
  EXPECT_EQ(slurp(dir / "study/runs/000042/.railcosim-run").rfind("railcosim run folder, kept by a campaign", 0), 0u);
  const std::set<std::string> runs = listing(dir / "study/runs");
  fs::create_directory_symlink(dir / "study/runs", dir / "link");
  for (const fs::path& out : {dir / "study/runs/000042", dir / "study/runs/000042/", dir / "link/000042",
                              dir / "study/runs/../runs/000042"}) {
    try {
      run_scenario(seeded(2), options(out));
      ADD_FAILURE() << "--force replaced the kept run folder " << out;
    } catch (const OutputExistsError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("is the folder of run 42 of the campaign in " + (dir / "study").string()), std::string::npos) << m;
      EXPECT_NE(m.find("with --force or not"), std::string::npos) << m;
    }
  }
  EXPECT_EQ(complete_run_seed(dir / "study/runs/000042"), 1u);
  // A run the campaign has not kept yet, and the runs/ folder itself: not created.
  for (const fs::path& out : {dir / "study/runs/000043", dir / "study/runs", dir / "study/runs/000042/sub"}) {
    try {
      run_scenario(seeded(2), options(out, false));
      ADD_FAILURE() << "a run wrote " << out;
    } catch (const OutputExistsError& e) {
      EXPECT_NE(std::string(e.what()).find("campaign in " + (dir / "study").string()), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(listing(dir / "study/runs"), runs);
  EXPECT_EQ(listing(dir / "study/runs/000042").count("sub"), 0u);
  // The campaign itself replaces a folder of its own (an attempt at a run it did not record).
  run_scenario(seeded(3), options(dir / "study/runs/000042"), campaign);
  EXPECT_EQ(complete_run_seed(dir / "study/runs/000042"), 3u);
  // A copy elsewhere is an ordinary run folder: --force replaces it.
  fs::copy(dir / "study/runs/000042", dir / "copy", fs::copy_options::recursive);
  run_scenario(seeded(4), options(dir / "copy"));
  EXPECT_EQ(complete_run_seed(dir / "copy"), 4u);
}

// --force replaces a run folder as a whole: a file or folder the user added to it would go with it.
// It is refused (exit 3 in the CLI), naming what is in the way, and nothing is touched.
TEST(RunFolderMarker, ForceRefusesARunFolderHoldingWhatRailcosimDoesNotWrite) {
  const fs::path dir = fresh("foreign-entries");
  const fs::path out = dir / "q1";
  run_scenario(seeded(1), options(out));
  std::ofstream(out / "mynotes.txt") << "mine\n";
  fs::create_directory(out / "analysis");
  std::ofstream(out / "analysis/nb.ipynb") << "x\n";
  const std::set<std::string> before = listing(out);
  try {
    run_scenario(seeded(2), options(out));
    ADD_FAILURE() << "--force replaced a run folder holding the user's files";
  } catch (const OutputExistsError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(out.string() + " holds analysis/, mynotes.txt, which railcosim does not write"), std::string::npos)
        << m;
    EXPECT_NE(m.find("move them out of " + out.string() + ", or choose another --out"), std::string::npos) << m;
  }
  EXPECT_EQ(listing(out), before);
  EXPECT_EQ(complete_run_seed(out), 1u);
  EXPECT_EQ(slurp(out / "mynotes.txt"), "mine\n");
  EXPECT_EQ(slurp(out / "analysis/nb.ipynb"), "x\n");
  EXPECT_EQ(listing(dir), (std::set<std::string>{"q1", ".q1.lock"}));  // no temporary folder made
  // An empty folder of the user's is the user's too; once it is moved out, --force replaces.
  fs::remove(out / "mynotes.txt");
  fs::remove(out / "analysis/nb.ipynb");
  EXPECT_THROW(run_scenario(seeded(2), options(out)), OutputExistsError);
  fs::remove(out / "analysis");
  run_scenario(seeded(2), options(out));
  EXPECT_EQ(complete_run_seed(out), 2u);
}

// One of railcosim's names is not enough: railcosim writes regular files only, so a folder or a
// symbolic link under such a name is the user's.
TEST(RunFolderMarker, ForceRefusesAFolderOrALinkUnderTheNameOfAnOutputFile) {
  const fs::path dir = fresh("foreign-kinds");
  const fs::path out = dir / "run";
  RunOptions o = options(out);
  o.write_report = false;
  run_scenario(seeded(1), o);
  fs::remove(out / "timeseries.csv");
  fs::create_directory(out / "timeseries.csv");
  std::ofstream(out / "timeseries.csv/mine.txt") << "mine\n";
  fs::create_symlink("summary.json", out / "report.md");
  try {
    run_scenario(seeded(2), options(out));
    ADD_FAILURE() << "--force replaced it";
  } catch (const OutputExistsError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("holds report.md, timeseries.csv/, which railcosim does not write"), std::string::npos) << m;
  }
  EXPECT_EQ(slurp(out / "timeseries.csv/mine.txt"), "mine\n");
  EXPECT_TRUE(fs::is_symlink(out / "report.md"));
}

TEST(RunFolderMarker, TheRefusalNamesAFewOfTheEntriesInTheWayAndCountsTheRest) {
  const fs::path dir = fresh("foreign-many");
  const fs::path out = dir / "run";
  run_scenario(seeded(1), options(out));
  for (const char* name : {"e.txt", "a.txt", "d.txt", "c.txt", "b.txt", "notes.tmp"}) std::ofstream(out / name) << name;
  try {
    run_scenario(seeded(2), options(out));
    ADD_FAILURE() << "--force replaced it";
  } catch (const OutputExistsError& e) {
    EXPECT_NE(std::string(e.what()).find(" holds a.txt, b.txt, c.txt and 3 more, which railcosim does not write"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(complete_run_seed(out), 1u);
}

// Everything railcosim may leave in a run folder is replaced: every output file (pcap, mat,
// scenario.yaml, the report), what a killed `report DIR` leaves (report.html.tmp) and a figures
// folder written into it (`report DIR --figures DIR/fig`, `run --out DIR --figures DIR/fig`).
TEST(RunFolderMarker, ForceReplacesARunFolderHoldingOnlyWhatRailcosimWrites) {
  const fs::path dir = fresh("ours-only");
  const fs::path out = dir / "run";
  Scenario s = seeded(1);
  s.outputs.pcap = true;
  s.outputs.mat = true;
  run_scenario(s, options(out));
  for (const char* f : {"timeseries.csv", "packets.csv", "events.csv", "packets.pcap", "results.mat", "scenario.yaml",
                        "summary.json", "report.html", "report.md"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  std::ofstream(out / "report.html.tmp") << "<html>cut";
  write_figures(out.string(), (out / "fig").string());
  ASSERT_TRUE(fs::exists(out / "fig/.railcosim-figures"));
  run_scenario(seeded(2), options(out));
  EXPECT_EQ(complete_run_seed(out), 2u);
  EXPECT_FALSE(fs::exists(out / "fig"));
  EXPECT_FALSE(fs::exists(out / "report.html.tmp"));
  EXPECT_FALSE(fs::exists(out / "packets.pcap"));
  // A figures folder with a file of the user's beside the figures is no longer ours.
  write_figures(out.string(), (out / "fig").string());
  std::ofstream(out / "fig/caption.txt") << "mine\n";
  EXPECT_THROW(run_scenario(seeded(3), options(out)), OutputExistsError);
  EXPECT_EQ(slurp(out / "fig/caption.txt"), "mine\n");
  EXPECT_EQ(complete_run_seed(out), 2u);
}

TEST(RunFolderMarker, WithoutForceAnExistingFolderIsRefusedAndKept) {
  const fs::path dir = fresh("no-force");
  run_scenario(seeded(1), options(dir / "run"));
  EXPECT_THROW(run_scenario(seeded(2), options(dir / "run", false)), OutputExistsError);
  EXPECT_EQ(complete_run_seed(dir / "run"), 1u);
}

// ------------------------------------------------------------------ the lock

TEST(RunFolderLock, ASecondConcurrentRunIntoTheSameFolderFailsAtOnce) {
  const fs::path dir = fresh("lock");
  const fs::path out = dir / "run";
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {  // a slow run: each 0.1 s simulated takes 50 ms
    RunOptions o = options(out);
    o.progress_interval_s = 0.1;
    o.progress = [](double, double) { ::usleep(50000); };
    try {
      run_scenario(seeded(1, 20), o);
    } catch (...) {
      ::_exit(1);
    }
    ::_exit(0);
  }
  // Wait until the child is running (its temporary folder exists).
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(dir / ".run.partial") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(fs::exists(dir / ".run.partial"));
  const auto t1 = std::chrono::steady_clock::now();
  std::string message;
  try {
    run_scenario(seeded(2), options(out));
  } catch (const RunBusyError& e) {
    message = e.what();
  } catch (const std::exception& e) {
    message = std::string("wrong exception: ") + e.what();
  }
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  EXPECT_NE(message.find("another railcosim run is writing " + out.string()), std::string::npos) << message;
  EXPECT_LT(waited, 1.0);
  // The kernel drops the lock of a killed process: the next run goes through.
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  run_scenario(seeded(3), options(out));
  EXPECT_EQ(complete_run_seed(out), 3u);
  EXPECT_FALSE(fs::exists(dir / ".run.partial"));
}

// ------------------------------------------------------------------ a kill during the commit

TEST(RunFolderCommit, AKillAtEveryStepLeavesTheOldOrTheNewFolder) {
  for (int step = 1; step <= 4; ++step) {
    SCOPED_TRACE("killed at commit step " + std::to_string(step));
    const fs::path dir = fresh("commit-kill-" + std::to_string(step));
    const fs::path out = dir / "run";
    run_scenario(seeded(1), options(out));  // the old folder
    const int status = in_child([&] {
      RunOptions o = options(out);
      o.kill_at_commit_step = step;
      run_scenario(seeded(2), o);
    });
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
    if (step == 2) {
      // Between the two renames: the old folder is complete under its hidden name...
      EXPECT_FALSE(fs::exists(out));
      EXPECT_EQ(complete_run_seed(dir / ".run.old"), 1u);
    } else {
      EXPECT_EQ(complete_run_seed(out), step == 1 ? 1u : 2u);
    }
    // ...and the next run (here one that fails) restores it first and never deletes it.
    RunOptions failing = options(out);
    failing.fail_at_s = 1.0;
    EXPECT_ANY_THROW(run_scenario(seeded(3), failing));
    EXPECT_EQ(complete_run_seed(out), step == 1 || step == 2 ? 1u : 2u);
    // A run that goes through replaces it and leaves nothing hidden beside it.
    run_scenario(seeded(4), options(out));
    EXPECT_EQ(complete_run_seed(out), 4u);
    EXPECT_EQ(listing(dir), (std::set<std::string>{"run", ".run.lock"}));
  }
}

TEST(RunFolderCommit, AKillBetweenTheRenamesIsRestoredByARunWithoutForce) {
  const fs::path dir = fresh("commit-restore");
  const fs::path out = dir / "run";
  run_scenario(seeded(1), options(out));
  const int status = in_child([&] {
    RunOptions o = options(out);
    o.kill_at_commit_step = 2;
    run_scenario(seeded(2), o);
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(fs::exists(out));
  try {
    run_scenario(seeded(3), options(out, false));
    ADD_FAILURE() << "the restored folder was replaced without --force";
  } catch (const OutputExistsError& e) {
    EXPECT_NE(std::string(e.what()).find("restored"), std::string::npos) << e.what();
  }
  EXPECT_EQ(complete_run_seed(out), 1u);
  EXPECT_FALSE(fs::exists(dir / ".run.old"));
}

// What the user puts at --out while the run goes, after the check before it, is never deleted:
// the commit checks again, before the folder there is renamed away (step 1) and before the old
// folder is removed (step 3, into .DIR.old: a shell whose working folder is DIR). Refused as
// before the run (exit 3), the old folder whole and back in place, nothing of the new one left.
TEST(RunFolderCommit, WhatTheUserPutsAtOutDuringTheRunIsNeverDeleted) {
  struct Case {
    const char* name;
    int step;
    bool force;
    const char* says;
  };
  for (const Case c : {Case{"a file in the run folder", 1, true, " holds mine.txt, which railcosim does not write"},
                       Case{"a file in the old folder", 3, true, " holds mine.txt, which railcosim does not write"},
                       Case{"a folder of the user's made at a new --out", 1, false,
                            " exists and is not a run folder (no .railcosim-run in it)"}}) {
    SCOPED_TRACE(c.name);
    const fs::path dir = fresh("commit-check-again");
    const fs::path out = dir / "run";
    if (c.force) run_scenario(seeded(1), options(out));  // the old folder
    RunHooks hooks;
    hooks.commit_step = [&](int k) {
      if (k != c.step) return;
      if (!c.force) fs::create_directory(out);
      std::ofstream(k == 3 ? dir / ".run.old" / "mine.txt" : out / "mine.txt") << "not railcosim's\n";
    };
    try {
      run_scenario(seeded(2), options(out, c.force), hooks);
      ADD_FAILURE() << "the run replaced " << out;
    } catch (const OutputExistsError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(out.string() + c.says), std::string::npos) << m;
      EXPECT_NE(m.find("(found when the run had finished: its results were not written)"), std::string::npos) << m;
    }
    EXPECT_EQ(slurp(out / "mine.txt"), "not railcosim's\n");
    if (c.force) {
      EXPECT_EQ(complete_run_seed(out), 1u);
    } else {
      EXPECT_EQ(listing(out), (std::set<std::string>{"mine.txt"}));
    }
    EXPECT_EQ(listing(dir), (std::set<std::string>{"run", ".run.lock"}));
  }
}

TEST(RunFolderCommit, AHiddenFolderThatRailcosimDidNotWriteIsNeverDeleted) {
  const fs::path dir = fresh("foreign-partial");
  fs::create_directory(dir / ".run.partial");
  std::ofstream(dir / ".run.partial/mine.txt") << "not railcosim's\n";
  EXPECT_THROW(run_scenario(seeded(1), options(dir / "run")), OutputExistsError);
  EXPECT_EQ(slurp(dir / ".run.partial/mine.txt"), "not railcosim's\n");
  EXPECT_FALSE(fs::exists(dir / "run"));
}

// A hidden leftover with the marker is a run folder too: a file of the user's in it is never deleted.
TEST(RunFolderCommit, AHiddenLeftoverWithTheMarkerAndAFileOfTheUsersIsNeverDeleted) {
  for (const char* hidden : {".run.partial", ".run.old"}) {
    SCOPED_TRACE(hidden);
    const fs::path dir = fresh("foreign-leftover");
    run_scenario(seeded(1), options(dir / "run"));
    fs::copy(dir / "run", dir / hidden, fs::copy_options::recursive);
    std::ofstream(dir / hidden / "mine.txt") << "not railcosim's\n";
    try {
      run_scenario(seeded(2), options(dir / "run"));
      ADD_FAILURE() << "the run went through";
    } catch (const OutputExistsError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find((dir / hidden).string() + " is in the way and holds mine.txt, which railcosim does not write"),
                std::string::npos)
          << m;
    }
    EXPECT_EQ(slurp(dir / hidden / "mine.txt"), "not railcosim's\n");
    EXPECT_EQ(complete_run_seed(dir / "run"), 1u);
  }
}

// ------------------------------------------------------------------ write errors

// In a child: ignore SIGXFSZ (as the CLI does), limit every file to `bytes`, run `body`.
int with_file_size_limit(std::size_t bytes, const std::function<void()>& body, const fs::path& message_file) {
  return in_child(
      [&] {
        ::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{bytes, bytes};
        if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) throw std::runtime_error("setrlimit failed");
        body();
      },
      message_file);
}

TEST(RunWriteErrors, AFileSizeLimitEndsTheRunWithThePathAndTheReasonAndKeepsTheOldFolder) {
  const fs::path dir = fresh("fsize");
  const fs::path out = dir / "run";
  run_scenario(seeded(1), options(out));
  const std::string old_summary = slurp(out / "summary.json");
  const int status = with_file_size_limit(64 * 1024, [&] { run_scenario(seeded(2, 30), options(out)); },
                                          dir / "message");
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string m = slurp(dir / "message");
  EXPECT_NE(m.find((dir / ".run.partial").string()), std::string::npos) << m;
  EXPECT_NE(m.find(std::strerror(EFBIG)), std::string::npos) << m;
  EXPECT_EQ(slurp(out / "summary.json"), old_summary);
  EXPECT_EQ(listing(dir), (std::set<std::string>{"run", ".run.lock", "message"}));
}

TEST(RunWriteErrors, EveryWriterReportsAFailedWrite) {
  const fs::path dir = fresh("writers");
  const std::string big(256 * 1024, 'x');
  struct Case {
    const char* name;
    std::function<void()> write;
  };
  const fs::path run = dir / "run";
  RunOptions o = options(run);
  o.write_report = false;
  const RunRecord record = run_scenario(seeded(1, 30), o);
  const Case cases[] = {
      {"buffered", [&] {
         BufferedFile f((dir / "buffered.csv").string());
         f.stream() << big;
         f.commit();
       }},
      {"atomic", [&] { write_file_atomically((dir / "atomic.yaml").string(), big); }},
      {"summary", [&] {
         RunRecord r = record;
         r.provenance.command_line.assign(2000, big.substr(0, 100));
         write_summary_json(r, (dir / "summary.json").string());
       }},
      {"report", [&] { write_report(run.string()); }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    fs::remove(dir / "message");
    const int status = with_file_size_limit(16 * 1024, c.write, dir / "message");
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const std::string m = slurp(dir / "message");
    EXPECT_NE(m.find(dir.string()), std::string::npos) << m;
    EXPECT_NE(m.find(std::strerror(EFBIG)), std::string::npos) << m;
  }
  // Nothing half-written is left: no file, no .tmp.
  EXPECT_EQ(listing(dir), (std::set<std::string>{"run", ".run.lock", "message"}));
  EXPECT_FALSE(fs::exists(run / "report.html"));
  EXPECT_FALSE(fs::exists(run / "report.html.tmp"));
}

// A full disk: a 256 KiB tmpfs (we run as root in CI; skipped where mounting is not allowed).
TEST(RunWriteErrors, AFullDiskEndsTheRunWithThePathAndTheReasonAndKeepsTheOldFolder) {
  const fs::path mnt = kWork / "disk-full/mnt";
  ::umount2(mnt.c_str(), MNT_DETACH);  // left by an earlier run that stopped half-way
  const fs::path dir = fresh("disk-full");
  fs::create_directory(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=256k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  }
  struct Unmount {
    const fs::path& at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{mnt};
  const fs::path out = mnt / "run";
  std::string message;
  {
    RunOptions o = options(out);
    o.write_report = false;
    Scenario s = seeded(1, 2);
    s.outputs.packets = false;
    run_scenario(s, o);
    try {
      run_scenario(seeded(2, 60), options(out));
    } catch (const WriteError& e) {
      message = e.what();
    } catch (const std::exception& e) {
      message = std::string("wrong exception: ") + e.what();
    }
  }
  EXPECT_NE(message.find((mnt / ".run.partial").string()), std::string::npos) << message;
  EXPECT_NE(message.find(std::strerror(ENOSPC)), std::string::npos) << message;
  EXPECT_EQ(complete_run_seed(out), 1u);
  EXPECT_EQ(listing(mnt), (std::set<std::string>{"run", ".run.lock"}));
}

// ------------------------------------------------------------------ unwritable --out

TEST(RunUnwritableOut, IsRefusedBeforeTheSimulationStarts) {
  const fs::path dir = fresh("unwritable");
  std::ofstream(dir / "file") << "x\n";
  for (const fs::path& out : {dir / "file/run", dir / std::string(250, 'n'), dir / "file/deeper/run"}) {
    SCOPED_TRACE(out.string());
    bool simulated = false;
    RunOptions o = options(out);
    o.progress_interval_s = 0.1;
    o.progress = [&](double, double) { simulated = true; };
    const auto t0 = std::chrono::steady_clock::now();
    std::string message;
    try {
      run_scenario(seeded(1, 20), o);
    } catch (const WriteError& e) {
      message = e.what();
    } catch (const std::exception& e) {
      message = std::string("wrong exception: ") + e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
    EXPECT_FALSE(simulated);
    EXPECT_EQ(message.rfind("cannot write the output folder " + out.string() + ": ", 0), 0u) << message;
  }
  EXPECT_EQ(listing(dir), (std::set<std::string>{"file"}));
}

}  // namespace
}  // namespace railcosim::outputs
