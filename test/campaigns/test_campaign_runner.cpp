// The campaign runner end to end: determinism across thread counts and shards, failed points,
// resume, refusals, kill -9 at random moments, shared gain syntheses.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <thread>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "campaign_test_support.h"
#include "campaigns/campaign_folder.h"
#include "campaigns/campaign_report.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/kept_runs_merge.h"
#include "campaigns/results_db.h"
#include "campaigns/run_executor.h"
#include "campaigns/statistics.h"
#include "core/random_stream.h"
#include "outputs/buffered_file.h"
#include "outputs/csv_reader.h"
#include "outputs/run.h"
#include "scenarios/scenario_loader.h"
#include "scenarios/sha256.h"
#include "test/sanitized_build.h"

namespace railcosim::campaigns {
namespace {

using namespace campaign_testing;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

// 2 x 2 points x 2 seeds of the attack on train 3, 40 s at h = 10 ms: 8 runs. The golden run
// does not depend on attacks[0].end but does on the threshold law: 4 golden runs.
std::string small_campaign(const fs::path& dir, const std::string& extra = "") {
  return write_file(dir / "campaign.yaml", "name: small\nbase: " + paper("attack-train3.yaml") +
                                               "\ngrid:\n  simulation.duration: [40]\n"
                                               "  simulation.sampling_period: [0.01]\n"
                                               "  attacks[0].end: [31, 36]\n"
                                               "  amets.threshold: [adaptive, fixed]\n"
                                               "replicates: 2\n" + extra);
}

CampaignData read(const fs::path& dir) { return ResultsDb::open_read_only((dir / "campaign.sqlite").string()).read_all(); }

CampaignOptions options_for(const fs::path& out, unsigned jobs) {
  CampaignOptions o;
  o.out_dir = out.string();
  o.jobs = jobs;
  return o;
}

// One statement on the database, as another tool would run it; the first column of the first row.
std::string sql(const fs::path& db_path, const std::string& statement) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  std::string out;
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, statement.c_str(), -1, &s, nullptr) != SQLITE_OK) {
    ADD_FAILURE() << statement << ": " << sqlite3_errmsg(db);
  } else if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0)) {
    out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  }
  sqlite3_finalize(s);
  sqlite3_close_v2(db);
  return out;
}

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(CampaignRunner, SameRowsAtOneAndTwoThreadsAndAsMergedShards) {
  const fs::path dir = fresh_dir("runner-determinism");
  const std::string file = small_campaign(dir);
  const CampaignOutcome one = run_campaign(file, options_for(dir / "j1", 1));
  EXPECT_EQ(one.progress.recorded, 8u);
  EXPECT_EQ(one.ran, 8u);
  EXPECT_EQ(one.golden_runs, 4u);  // (end 31 | 36) share a golden run per (threshold law, seed)
  run_campaign(file, options_for(dir / "j2", 2));
  CampaignOptions s1 = options_for(dir / "s1", 2), s2 = options_for(dir / "s2", 1);
  s1.shard = Shard{1, 2};
  s2.shard = Shard{2, 2};
  EXPECT_EQ(run_campaign(file, s1).progress.total, 4u);
  run_campaign(file, s2);
  merge_databases((dir / "merged.sqlite").string(), {(dir / "s1" / "campaign.sqlite").string(),
                                                     (dir / "s2" / "campaign.sqlite").string()});

  const CampaignData j1 = read(dir / "j1");
  ASSERT_EQ(j1.runs.size(), 8u);
  for (const RunRow& r : j1.runs) {
    EXPECT_EQ(r.status, RunStatus::completed) << r.error;
    ASSERT_TRUE(r.outcome.has_value());
  }
  // Runs 1-2 are (end 31, adaptive) seeds 1-2, runs 5-6 (end 36, adaptive): the longer attack
  // strays further from its golden run than the shorter one.
  using K = SweptValue::Kind;
  EXPECT_EQ(j1.runs[4].values,
            (std::vector<SweptValue>{{K::integer, "40"}, {K::real, "0.01"}, {K::integer, "36"}, {K::text, "adaptive"}}));
  EXPECT_GT(j1.runs[4].position_deviation_m, j1.runs[0].position_deviation_m);
  EXPECT_EQ(deterministic_rows(j1), deterministic_rows(read(dir / "j2")));
  EXPECT_EQ(deterministic_rows(j1),
            deterministic_rows(ResultsDb::open_read_only((dir / "merged.sqlite").string()).read_all()));
  // The summary has no wall times: byte-identical.
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(slurp(dir / "j1" / "summary.json"), slurp(dir / "j2" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "j1" / "runs.csv"));
  EXPECT_TRUE(fs::exists(dir / "j1" / "report.html"));
}

TEST(CampaignRunner, APointThatFailsValidationIsAFailedRunAndTheOthersComplete) {
  const fs::path dir = fresh_dir("runner-failed-point");
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("attack-train3.yaml") +
                                                          "\ngrid:\n  simulation.duration: [35]\n"
                                                          "  simulation.sampling_period: [0.01]\n"
                                                          "  attacks[0].end: [25, 33]\n");
  const CampaignOutcome o = run_campaign(file, options_for(dir / "out", 2));
  EXPECT_EQ(o.progress.failed, 1u);
  const CampaignData d = read(dir / "out");
  ASSERT_EQ(d.runs.size(), 2u);
  EXPECT_EQ(d.runs[0].status, RunStatus::failed);
  EXPECT_THAT(d.runs[0].error, HasSubstr("end"));
  EXPECT_THAT(d.runs[0].error, HasSubstr("error:"));
  EXPECT_FALSE(d.runs[0].outcome.has_value());
  EXPECT_EQ(d.runs[1].status, RunStatus::completed);
  EXPECT_TRUE(d.runs[1].outcome.has_value());
}

// A run stopped by a non-finite state (a gain beyond double range) says so in its error; one
// stopped by the position error limit keeps "diverged at T s".
TEST(CampaignRunner, ADivergedRunsErrorSaysWhenAStateBecameNonFinite) {
  const fs::path dir = fresh_dir("runner-non-finite");
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("no-attack.yaml") +
                                                          "\ngrid:\n  simulation.duration: [1]\n"
                                                          "  gains.K: [[1e308, 1e308], [0.25, 1.0]]\n"
                                                          "  trains.followers[2].position: [0, -4001]\n");
  run_campaign(file, options_for(dir / "out", 1));
  const CampaignData d = read(dir / "out");
  ASSERT_EQ(d.runs.size(), 4u);
  EXPECT_EQ(d.runs[0].status, RunStatus::diverged);
  EXPECT_EQ(d.runs[0].error, "diverged at 0.001 s (the state of train 1 became non-finite)");
  EXPECT_EQ(d.runs[2].status, RunStatus::completed);
  EXPECT_EQ(d.runs[3].status, RunStatus::diverged);
  EXPECT_EQ(d.runs[3].error, "diverged at 0 s");
}

TEST(CampaignRunner, APointOverTheRunBudgetIsAFailedRunWithTheEstimate) {
  const fs::path dir = fresh_dir("runner-budget");
  // 10^5 s at h = 0.1 ms: the estimate's memory alone is far beyond the default budget.
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("no-attack.yaml") +
                                                          "\ngrid:\n  simulation.duration: [2, 100000]\n"
                                                          "  simulation.sampling_period: [0.0001]\n"
                                                          "  outputs.record_period: [0.0001]\n"
                                                          "keep: [timeseries]\n");
  run_campaign(file, options_for(dir / "out", 1));
  const CampaignData d = read(dir / "out");
  ASSERT_EQ(d.runs.size(), 2u);
  EXPECT_EQ(d.runs[0].status, RunStatus::completed);
  EXPECT_EQ(d.runs[1].status, RunStatus::failed);
  EXPECT_THAT(d.runs[1].error, HasSubstr("the run is too large"));
}

TEST(CampaignRunner, ResumeRunsOnlyWhatIsMissingAndRefusesAChangedFile) {
  const fs::path dir = fresh_dir("runner-resume");
  const std::string file = small_campaign(dir);
  CampaignOptions half = options_for(dir / "out", 2);
  half.shard = Shard{1, 2};
  EXPECT_EQ(run_campaign(file, half).ran, 4u);
  const CampaignOutcome rest = run_campaign(file, options_for(dir / "out", 2));
  EXPECT_EQ(rest.progress.resumed, 4u);
  EXPECT_EQ(rest.ran, 4u);
  EXPECT_EQ(run_campaign(file, options_for(dir / "out", 1)).ran, 0u);  // nothing twice

  small_campaign(dir, "# an edit\n");
  try {
    run_campaign(file, options_for(dir / "out", 1));
    FAIL() << "a changed campaign file was accepted";
  } catch (const CampaignMismatchError& e) {
    EXPECT_THAT(e.what(), HasSubstr("changed"));
  }
  EXPECT_EQ(read(dir / "out").runs.size(), 8u);
}

TEST(CampaignRunner, RefusesAFolderThatIsNotACampaignsAndOneInUse) {
  const fs::path dir = fresh_dir("runner-refusals");
  const std::string file = small_campaign(dir);
  fs::create_directories(dir / "someone");
  write_file(dir / "someone" / "thesis.tex", "precious");
  EXPECT_THROW(run_campaign(file, options_for(dir / "someone", 1)), NotACampaignFolderError);
  EXPECT_TRUE(fs::exists(dir / "someone" / "thesis.tex"));
  EXPECT_THROW(run_campaign(file, options_for(dir / "campaign.yaml", 1)), NotACampaignFolderError);
  const CampaignFolder held((dir / "busy").string());
  EXPECT_THROW(run_campaign(file, options_for(dir / "busy", 1)), CampaignBusyError);
}

// DIR is in use while any other holder has DIR/.lock: a campaign or a report writing it
// (exclusive), or a merge reading it (shared), which the probe, itself shared, took for none.
TEST(CampaignFolderLock, IsLockedWhileAnotherHolderHasTheLockSharedOrExclusive) {
  const fs::path dir = fresh_dir("folder-locked");
  EXPECT_FALSE(is_campaign_folder_locked(dir.string()));
  EXPECT_FALSE(fs::exists(dir / ".lock"));  // the probe creates nothing
  write_file(dir / ".lock", "");
  EXPECT_FALSE(is_campaign_folder_locked(dir.string()));
  for (const int how : {LOCK_SH, LOCK_EX}) {
    SCOPED_TRACE(how == LOCK_SH ? "shared" : "exclusive");
    // Another open file description: to flock(2), another holder, as another process would be.
    const int fd = ::open((dir / ".lock").c_str(), O_RDONLY | O_CLOEXEC);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, how | LOCK_NB), 0);
    EXPECT_TRUE(is_campaign_folder_locked(dir.string()));
    ::close(fd);
    EXPECT_FALSE(is_campaign_folder_locked(dir.string()));
  }
  {
    const CampaignFolderLock reader(dir.string(), "busy", CampaignFolderLock::Mode::shared);  // as merge holds an input
    EXPECT_TRUE(is_campaign_folder_locked(dir.string()));
  }
  EXPECT_FALSE(is_campaign_folder_locked(dir.string()));
}

// A campaign.sqlite that is not a campaign database or is damaged makes DIR not a campaign
// folder (exit 3), with the file named, and the file is left as it was; report refuses it as a
// damaged input (exit 2, outputs::DamagedInputError).
TEST(CampaignRunner, AFolderWhoseDatabaseIsNotACampaignsOrDamagedIsNotACampaignFolder) {
  const fs::path dir = fresh_dir("runner-bad-db");
  const std::string file = small_campaign(dir);
  CampaignOptions whole = options_for(dir / "good", 1);
  whole.write_outputs = false;
  write_file(dir / "one.yaml", "base: " + paper("attack-train3.yaml") +
                                   "\ngrid:\n  simulation.duration: [35]\n  simulation.sampling_period: [0.01]\n");
  run_campaign((dir / "one.yaml").string(), whole);
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string good = slurp(dir / "good" / "campaign.sqlite");
  ASSERT_GT(good.size(), 8192u);
  std::string noise(20000, '\0');
  core::RandomStream bytes(3, "noise");
  for (char& c : noise) c = static_cast<char>(bytes.uniform_index(256));
  write_file(dir / "precious.txt", "precious\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"table-only", ""}, {"random", noise}, {"truncated", good.substr(0, good.size() / 2)}, {"symlink", ""}};
  for (const auto& [name, content] : cases) {
    const fs::path folder = dir / name;
    fs::create_directories(folder);
    const fs::path db = folder / "campaign.sqlite";
    if (name == "table-only") {
      sql(db, "CREATE TABLE t(x)");
    } else if (name == "symlink") {
      fs::create_symlink(dir / "precious.txt", db);
    } else {
      write_file(db, content);
    }
    const std::string before = slurp(db);
    try {
      run_campaign(file, options_for(folder, 1));
      ADD_FAILURE() << name << ": accepted";
    } catch (const NotACampaignFolderError& e) {
      EXPECT_THAT(e.what(), HasSubstr(folder.string() + " is not a campaign folder")) << name;
      EXPECT_THAT(e.what(), HasSubstr(db.string())) << name;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": " << e.what();
    }
    EXPECT_EQ(slurp(db), before) << name;
    if (name != "symlink" && name != "truncated") {  // a truncated file may still show its meta page
      EXPECT_THROW(ResultsDb::open_read_only(db.string()), outputs::DamagedInputError) << name;
    }
  }
  EXPECT_EQ(slurp(dir / "precious.txt"), "precious\n");
}

// A campaign.sqlite of 0 bytes is what a campaign killed as it started leaves (with .lock, and
// perhaps SQLite's -journal): the same command then starts the campaign.
TEST(CampaignRunner, AnEmptyDatabaseLeftByACampaignKilledAsItStartedIsStartedAgain) {
  const fs::path dir = fresh_dir("runner-empty-db-ours");
  const std::string file = small_campaign(dir);
  fs::create_directories(dir / "out");
  for (const char* name : {"campaign.sqlite", ".lock", "campaign.sqlite-journal"}) write_file(dir / "out" / name, "");
  const CampaignOutcome o = run_campaign(file, options_for(dir / "out", 2));
  EXPECT_EQ(o.ran, 8u);
  EXPECT_EQ(read(dir / "out").runs.size(), 8u);
}

// Beside anything else, an empty campaign.sqlite is someone's file in someone's folder (whose
// summary.json, report.html and runs/ the campaign would write over): refused, nothing touched.
TEST(CampaignRunner, AnEmptyDatabaseBesideOtherFilesIsRefusedAndTheFolderLeftAsItWas) {
  const fs::path dir = fresh_dir("runner-empty-db-theirs");
  const std::string file = small_campaign(dir);
  fs::create_directories(dir / "theirs");
  write_file(dir / "theirs" / "campaign.sqlite", "");
  write_file(dir / "theirs" / "summary.json", "{\"mine\": true}\n");
  for (bool mpi_rank_0 : {false, true}) {
    try {
      if (mpi_rank_0) {
        // The MPI root opens the folder the same way (CampaignFolder): one rank is enough here.
        CampaignFolder folder((dir / "theirs").string());
      } else {
        run_campaign(file, options_for(dir / "theirs", 1));
      }
      ADD_FAILURE() << "an empty campaign.sqlite beside other files was taken for a new campaign";
    } catch (const NotACampaignFolderError& e) {
      EXPECT_THAT(e.what(), HasSubstr((dir / "theirs").string() + " is not a campaign folder: " +
                                      (dir / "theirs" / "campaign.sqlite").string() + " is empty (0 bytes) and " +
                                      (dir / "theirs").string() + " holds summary.json too"));
      EXPECT_THAT(e.what(), HasSubstr("give --out a new folder"));
    }
  }
  EXPECT_EQ(fs::file_size(dir / "theirs" / "campaign.sqlite"), 0u);
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "theirs")) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"campaign.sqlite", "summary.json"}));
  EXPECT_EQ(file_text(dir / "theirs" / "summary.json"), "{\"mine\": true}\n");
  // report (and merge) read it as a damaged input, saying what such a file is.
  try {
    ResultsDb::open_read_only((dir / "theirs" / "campaign.sqlite").string());
    ADD_FAILURE() << "an empty file read as a campaign database";
  } catch (const NotACampaignDatabaseError& e) {
    EXPECT_THAT(e.what(), HasSubstr("it is empty: no table at all; a campaign killed as it started leaves such a file"));
  }
}

// An SQLite file without any table but not empty is no campaign's (ours holds the meta table
// from its first commit; a killed start leaves 0 bytes): someone's file, refused as one (exit 3,
// the file named and left byte for byte), where it was taken for a new campaign and written into.
TEST(CampaignRunner, ATablelessSQLiteFileThatIsNotEmptyIsRefusedAndLeftAsItWas) {
  const fs::path dir = fresh_dir("runner-tableless-db");
  const std::string file = small_campaign(dir);
  for (const std::string how : {"user_version", "vacuumed"}) {
    SCOPED_TRACE(how);
    const fs::path folder = dir / how;
    fs::create_directories(folder);
    const fs::path db = folder / "campaign.sqlite";
    if (how == "user_version") {
      sql(db, "PRAGMA user_version = 1");
    } else {
      sql(db, "CREATE TABLE notes(x)");
      sql(db, "DROP TABLE notes");
      sql(db, "VACUUM");
    }
    const std::string before = file_text(db);
    ASSERT_GT(before.size(), 0u);
    for (bool mpi_rank_0 : {false, true}) {
      try {
        if (mpi_rank_0) {
          CampaignFolder((folder).string()).open_database(CampaignIdentity{});  // as the MPI root opens it
        } else {
          run_campaign(file, options_for(folder, 1));
        }
        ADD_FAILURE() << "a table-less SQLite file was taken for a new campaign";
      } catch (const NotACampaignFolderError& e) {
        EXPECT_THAT(e.what(), HasSubstr(folder.string() + " is not a campaign folder: " + db.string() +
                                        ": error: not a campaign database, or a damaged one (it is an SQLite "
                                        "database of 4096 bytes without any table, which railcosim never writes"));
      }
    }
    EXPECT_EQ(file_text(db), before);
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(folder)) names.insert(e.path().filename().string());
    EXPECT_EQ(names, (std::set<std::string>{"campaign.sqlite", ".lock"}));
    // report and merge read it as damaged, saying what it is (not "a campaign killed as it started").
    try {
      ResultsDb::open_read_only(db.string());
      ADD_FAILURE() << "a table-less SQLite file read as a campaign database";
    } catch (const NotACampaignDatabaseError& e) {
      EXPECT_THAT(e.what(), HasSubstr("without any table, which railcosim never writes"));
    }
  }
}

// A campaign, then report (write_campaign_outputs) and merge, leave a campaign folder's entries
// as they found them: SQLite's read-only access to a WAL database created campaign.sqlite-shm and
// -wal and left them behind.
TEST(CampaignRunner, ReportAndMergeLeaveTheFolderAsTheyFoundIt) {
  const fs::path dir = fresh_dir("runner-side-files");
  const std::string file = write_file(dir / "one.yaml", "base: " + paper("attack-train3.yaml") +
                                                            "\ngrid:\n  simulation.duration: [35]\n"
                                                            "  simulation.sampling_period: [0.01]\n");
  const fs::path folder = dir / "c";
  run_campaign(file, options_for(folder, 1));
  auto entries = [&] {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(folder)) names.insert(e.path().filename().string());
    return names;
  };
  const std::set<std::string> before = entries();
  EXPECT_EQ(before, (std::set<std::string>{".lock", "campaign.sqlite", "report.html", "runs.csv", "summary.json"}));
  {
    const CampaignFolderLock held(folder.string(), "busy");  // as `railcosim report DIR` holds it
    write_campaign_outputs(folder.string());
  }
  EXPECT_EQ(entries(), before);
  {
    const CampaignFolderLock held(folder.string(), "busy", CampaignFolderLock::Mode::shared);  // as merge holds it
    merge_databases((dir / "merged.sqlite").string(), {(folder / "campaign.sqlite").string()});
  }
  EXPECT_EQ(read(folder).runs.size(), 1u);  // what the tests read through, too
  EXPECT_EQ(entries(), before);
}

TEST(CampaignRunner, EveryRunOnceAndUnchangedAfterRepeatedKillNine) {
  const fs::path dir = fresh_dir("runner-kill");
  // 32 runs of the paper case (100 s at h = 1 ms, ~0.1 s each), so that kills land while runs go;
  // at h = 10 ms in the sanitizer build (at 1 ms the test took 232 s there, libraries at -O0).
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("attack-train3.yaml") +
                                                          "\ngrid:\n  attacks[0].end: [31, 32, 33, 34, 35, 36, 37, 38]\n" +
                                                          (test::kSanitizedBuild ? "  simulation.sampling_period: [0.01]\n" : "") +
                                                          "replicates: 4\n");
  CampaignOptions whole = options_for(dir / "reference", 2);
  whole.write_outputs = false;  // as the killed campaign below
  const auto started = std::chrono::steady_clock::now();
  run_campaign(file, whole);
  const double whole_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  const std::string reference = deterministic_rows(read(dir / "reference"));

  // Each kill lands after 15-40 % of the time the runs still to do took in the whole campaign
  // here, so that five kills come while runs go on any machine (fixed delays of 50-450 ms let a
  // fast machine finish all 32 runs in three or four attempts).
  core::RandomStream delays(7, "kill delays");
  int kills = 0;
  int kills_mid_campaign = 0;  // the child had recorded some runs, not all, when it was killed
  std::size_t recorded = 0;
  for (int attempt = 0; attempt < 40 && kills < 5; ++attempt) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        CampaignOptions o = options_for(dir / "killed", 2);
        o.write_outputs = false;
        run_campaign(file, o);
      } catch (...) {
        _exit(3);
      }
      _exit(0);
    }
    const double still_to_do = static_cast<double>(32 - recorded) / 32.0;
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(whole_ms * still_to_do * delays.uniform(0.15, 0.4)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    if (WIFSIGNALED(status)) ++kills;
    else ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child failed";
    const std::size_t before = recorded;
    recorded = fs::exists(dir / "killed" / "campaign.sqlite") ? read(dir / "killed").runs.size() : 0;
    if (WIFSIGNALED(status) && recorded > before && recorded < 32) ++kills_mid_campaign;
    std::cout << "attempt " << attempt + 1 << ": " << (WIFSIGNALED(status) ? "killed" : "finished") << ", " << recorded
              << " of 32 runs recorded\n";
    if (recorded == 32) break;
  }
  EXPECT_GE(kills, 5);
  EXPECT_GE(kills_mid_campaign, 3) << "the kills did not land while runs went";
  const CampaignOutcome rest = run_campaign(file, options_for(dir / "killed", 2));
  EXPECT_EQ(rest.progress.recorded, 32u);
  EXPECT_EQ(deterministic_rows(read(dir / "killed")), reference);
}

TEST(CampaignRunner, KeptRunFoldersHoldTheFilesAndChangeNoRow) {
  const fs::path dir = fresh_dir("runner-keep");
  const std::string plain = small_campaign(dir);
  const std::string kept = write_file(dir / "kept.yaml", "name: small\nbase: " + paper("attack-train3.yaml") +
                                                             "\ngrid:\n  simulation.duration: [40]\n"
                                                             "  simulation.sampling_period: [0.01]\n"
                                                             "  attacks[0].end: [31, 36]\n"
                                                             "  amets.threshold: [adaptive, fixed]\n"
                                                             "replicates: 2\nkeep: [timeseries, report]\n");
  run_campaign(plain, options_for(dir / "plain", 2));
  run_campaign(kept, options_for(dir / "kept", 2));
  EXPECT_FALSE(fs::exists(dir / "plain" / "runs"));
  for (const char* run : {"000001", "000008"}) {
    EXPECT_TRUE(fs::exists(dir / "kept" / "runs" / run / "timeseries.csv")) << run;
    EXPECT_TRUE(fs::exists(dir / "kept" / "runs" / run / "report.html")) << run;
    EXPECT_TRUE(fs::exists(dir / "kept" / "runs" / run / "summary.json")) << run;
    EXPECT_FALSE(fs::exists(dir / "kept" / "runs" / run / "packets.csv")) << run;
  }
  EXPECT_EQ(deterministic_rows(read(dir / "plain")), deterministic_rows(read(dir / "kept")));
}

// A kept run has no scenario file of its own (the base with the run's assignments and seed): its
// summary.json scenario_sha256 is that of its scenario.yaml, the resolved scenario. The same at
// any thread count; different for every run, the replicates of a point too (scenario.yaml holds
// each one's seed: they shared a hash while it did not).
TEST(CampaignRunner, AKeptRunsScenarioSha256IsThatOfItsResolvedScenario) {
  const fs::path dir = fresh_dir("runner-keep-sha256");
  const std::string file = small_campaign(dir, "keep: [timeseries]\n");
  run_campaign(file, options_for(dir / "j2", 2));
  run_campaign(file, options_for(dir / "j1", 1));
  std::map<std::uint32_t, std::set<std::uint64_t>> seeds_by_point;
  std::set<std::string> all;
  const std::vector<RunRow> runs = read(dir / "j2").runs;
  for (const RunRow& r : runs) {
    const fs::path run = fs::path(kept_run_dir((dir / "j2").string(), r.run_id));
    const nlohmann::json j = nlohmann::json::parse(file_text(run / "summary.json"));
    const std::string sha = j.at("scenario_sha256").get<std::string>();
    EXPECT_EQ(sha, scenarios::sha256_hex(file_text(run / "scenario.yaml"))) << run;
    const fs::path same = fs::path(kept_run_dir((dir / "j1").string(), r.run_id));
    EXPECT_EQ(nlohmann::json::parse(file_text(same / "summary.json")).at("scenario_sha256"), sha) << same;
    seeds_by_point[r.point].insert(r.seed);
    all.insert(sha);
  }
  ASSERT_EQ(seeds_by_point.size(), 4u);
  for (const auto& [point, seeds] : seeds_by_point) EXPECT_EQ(seeds.size(), 2u) << "point " << point;
  EXPECT_EQ(runs.size(), 8u);
  EXPECT_EQ(all.size(), 8u) << "two runs share a scenario.yaml";
}

// A kept run's scenario.yaml is the scenario that ran, its seed included: a copy of the folder is
// an ordinary run folder (docs/campaigns.md), and running its scenario.yaml writes the same files.
// It said the base's seed (1) whatever seed the run had, so that the rerun of seed 7 ran seed 1.
TEST(CampaignRunner, AKeptRunsScenarioYamlHoldsItsSeedAndRerunsTheRun) {
  const fs::path dir = fresh_dir("runner-keep-rerun");
  const std::string file =
      write_file(dir / "campaign.yaml", "name: rerun\nbase: " + std::string(RAILCOSIM_SOURCE_DIR) +
                                            "/scenarios/what-if/realistic-gsmr.yaml\n"
                                            "grid:\n  simulation.duration: [35]\nseeds: [1, 7]\n"
                                            "keep: [timeseries, packets]\n");
  run_campaign(file, options_for(dir / "c", 2));
  const std::vector<RunRow> runs = read(dir / "c").runs;
  ASSERT_EQ(runs.size(), 2u);
  std::set<std::string> packets;
  for (const RunRow& r : runs) {
    const fs::path kept = kept_run_dir((dir / "c").string(), r.run_id);
    SCOPED_TRACE(kept.string());
    EXPECT_THAT(file_text(kept / "scenario.yaml"), HasSubstr("\n  seed: " + std::to_string(r.seed) + "\n"));
    const fs::path copy = dir / ("copy-" + std::to_string(r.run_id) + ".yaml");
    fs::copy_file(kept / "scenario.yaml", copy);
    const scenarios::Scenario s = scenarios::load_scenario(copy.string());
    EXPECT_EQ(s.simulation.seed, r.seed);
    scenarios::RunOptions o;
    o.out_dir = (dir / ("again-" + std::to_string(r.run_id))).string();
    o.write_report = false;
    outputs::run_scenario(s, o);
    for (const char* f : {"timeseries.csv", "packets.csv", "scenario.yaml"}) {
      EXPECT_TRUE(file_text(fs::path(o.out_dir) / f) == file_text(kept / f)) << f << " differs from the kept run's";
    }
    EXPECT_EQ(nlohmann::json::parse(file_text(fs::path(o.out_dir) / "summary.json")).at("seed"), r.seed);
    packets.insert(file_text(kept / "packets.csv"));
  }
  EXPECT_EQ(packets.size(), 2u) << "the seeds ran the same packets: the rerun checks nothing";
}

// The golden ids a campaign records are those of folders written before the runs' seeds were put
// into their scenarios (9ac03b7): a resume or a merge with such a folder finds its golden runs.
TEST(CampaignRunner, GoldenIdsAreThoseEarlierVersionsRecorded) {
  const fs::path dir = fresh_dir("runner-golden-ids");
  run_campaign(small_campaign(dir, "keep: [timeseries]\n"), options_for(dir / "c", 2));
  std::set<std::string> ids;
  for (const GoldenRow& g : read(dir / "c").goldens) ids.insert(g.golden_id);
  // Recorded by railcosim 9ac03b7 for this campaign (`railcosim campaign`, goldens.golden_id).
  EXPECT_EQ(ids, (std::set<std::string>{"347ad1633eb273155244e141f3298d40804e36811f596496e6dfb643caa6027c",
                                        "3b036a7ce7e8a4dd56e1208539a58e1b6a2ea597316f5775a44ea83ab71f05ed",
                                        "874dbdc10c91848bad81d23eb1c1f7fdd3149d900795c6d6881798ec02543931",
                                        "be0f941c5df95a7aff73040270ce36381f5f492bdc2dc5b518a23b2c2adfc586"}));
}

TEST(ParseShard, TakesExactlyTwoDecimalNumbersAroundASlashWithOneAtMostN) {
  for (const auto& [text, index, count] : std::vector<std::tuple<std::string, std::uint32_t, std::uint32_t>>{
           {"1/2", 1, 2}, {"2/2", 2, 2}, {"1/1", 1, 1}, {"7/1000000", 7, 1000000}, {"08/10", 8, 10}, {"002/0003", 2, 3}}) {
    const Shard s = parse_shard(text);
    EXPECT_EQ(s.index, index) << text;
    EXPECT_EQ(s.count, count) << text;
  }
}

TEST(ParseShard, RefusesEveryOtherFormSayingWhatIsExpected) {
  for (const std::string text : {"1/ 2", " 1/2", "1/2 ", "1 /2", "1/2\n", "1/2/3", "1//2", "0/2", "3/2", "0/0", "1/0",
                                 "+1/2", "1/+2", "-1/2", "1/-2", "-0/2", "1/", "/2", "/", "", "1", "a/b", "1.0/2",
                                 "1e0/2", "0x1/2", "1/1000001", "18446744073709551617/18446744073709551618",
                                 "1/18446744073709551616", "\xef\xbc\x91/2"}) {
    try {
      const Shard s = parse_shard(text);
      ADD_FAILURE() << "'" << text << "' accepted as " << s.index << "/" << s.count;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("--shard '" + text + "': expected i/n, two whole numbers in decimal digits only"));
      EXPECT_THAT(e.what(), HasSubstr("1 <= i <= n <= 1000000"));
    }
  }
}

// A kept run folder the database does not record (a run killed after its folder's commit, before
// its row) is the campaign's own: a resume replaces it, although `railcosim run` may not.
TEST(CampaignRunner, AResumeReplacesAKeptRunFolderItHadNotRecorded) {
  const fs::path dir = fresh_dir("runner-keep-leftover");
  const std::string file = small_campaign(dir, "keep: [timeseries]\n");
  run_campaign(file, options_for(dir / "all", 2));
  CampaignOptions half = options_for(dir / "out", 2);
  half.shard = Shard{1, 2};  // runs 1, 3, 5, 7
  run_campaign(file, half);
  fs::copy(dir / "out/runs/000001", dir / "out/runs/000002", fs::copy_options::recursive);
  // A file railcosim writes that this campaign does not keep: replaced, not merged into.
  write_file(dir / "out/runs/000002/packets.csv", "of the attempt the database does not know");
  const CampaignOutcome resumed = run_campaign(file, options_for(dir / "out", 2));
  EXPECT_EQ(resumed.ran, 4u);
  EXPECT_FALSE(fs::exists(dir / "out/runs/000002/packets.csv"));
  EXPECT_TRUE(file_text(dir / "out/runs/000002/timeseries.csv") == file_text(dir / "all/runs/000002/timeseries.csv"));
  EXPECT_EQ(deterministic_rows(read(dir / "all")), deterministic_rows(read(dir / "out")));
}

// The campaign's own folder holds a file of the user's (added to a run's folder the database did
// not record): the resume never deletes it. As a kept file that cannot be written, it is not the
// run's failure: the campaign stops naming it, that run gets no row, and once the file is moved
// out the same command runs it.
TEST(CampaignRunner, AResumeNeverDeletesAFileOfTheUsersInAKeptRunFolder) {
  const fs::path dir = fresh_dir("runner-keep-foreign");
  const std::string file = small_campaign(dir, "keep: [timeseries]\n");
  CampaignOptions half = options_for(dir / "out", 1);
  half.shard = Shard{1, 2};  // runs 1, 3, 5, 7
  run_campaign(file, half);
  fs::copy(dir / "out/runs/000001", dir / "out/runs/000002", fs::copy_options::recursive);
  write_file(dir / "out/runs/000002/notes.txt", "mine");
  try {
    run_campaign(file, options_for(dir / "out", 1));
    ADD_FAILURE() << "the resume went through";
  } catch (const outputs::WriteError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir / "out/runs/000002").string() + " holds notes.txt, which railcosim does not write"));
    EXPECT_THAT(e.what(), HasSubstr("move them out of " + (dir / "out/runs/000002").string()));
    EXPECT_THAT(e.what(), HasSubstr("the campaign stopped with"));
  }
  EXPECT_EQ(file_text(dir / "out/runs/000002/notes.txt"), "mine");
  for (const RunRow& r : read(dir / "out").runs) EXPECT_NE(r.run_id, 2u) << "run 2 recorded";
  fs::rename(dir / "out/runs/000002/notes.txt", dir / "notes.txt");
  const CampaignOutcome resumed = run_campaign(file, options_for(dir / "out", 1));
  EXPECT_EQ(resumed.progress.recorded, 8u);
  EXPECT_EQ(resumed.progress.failed, 0u);
}

// A kept file that cannot be written (here: the file size limit, EFBIG, as on a full disk) is the
// environment's problem, not the run's: the campaign stops with the WriteError, records no row of
// the runs that hit it or were still going, leaves no temporary folder, and a resume redoes them.
TEST(CampaignRunner, AKeptFileThatCannotBeWrittenStopsTheCampaignAndAResumeRedoesTheRun) {
  const fs::path dir = fresh_dir("runner-write-error");
  // 100 s of the paper case: packets.csv is ~1.5 MB a run, the database well under the limit.
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("attack-train3.yaml") +
                                                          "\ngrid:\n  attacks[0].end: [31, 36]\n"
                                                          "replicates: 3\nkeep: [packets]\n");
  const fs::path out = dir / "out";
  const int status = with_file_size_limit(512 * 1024, [&] { run_campaign(file, options_for(out, 2)); }, (dir / "message").string());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  ASSERT_EQ(WEXITSTATUS(status), 10) << "the campaign did not stop with a WriteError";
  std::ifstream in(dir / "message");
  const std::string message((std::istreambuf_iterator<char>(in)), {});
  EXPECT_THAT(message, HasSubstr("packets.csv"));
  EXPECT_THAT(message, HasSubstr(std::strerror(EFBIG)));
  EXPECT_THAT(message, HasSubstr("the campaign stopped with 0 of 6 runs recorded"));
  EXPECT_TRUE(read(out).runs.empty());  // no run recorded as failed for the disk's sake
  for (const auto& entry : fs::directory_iterator(out / "runs")) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }

  const CampaignOutcome resumed = run_campaign(file, options_for(out, 2));
  EXPECT_EQ(resumed.ran, 6u);
  EXPECT_EQ(resumed.progress.failed, 0u);
  for (const RunRow& r : read(out).runs) EXPECT_EQ(r.status, RunStatus::completed) << r.error;
  EXPECT_TRUE(fs::exists(out / "runs" / "000006" / "packets.csv"));
}

TEST(CampaignRunner, SweptTextValuesAreStoredWithoutTheirYamlQuotes) {
  const fs::path dir = fresh_dir("runner-text-values");
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("attack-train3.yaml") +
                                                          "\ngrid:\n  simulation.duration: [35]\n"
                                                          "  simulation.sampling_period: [0.01]\n"
                                                          "  amets.threshold: [\"fixed\", adaptive, 'fixed']\n");
  CampaignOptions o = options_for(dir / "out", 2);
  run_campaign(file, o);
  const fs::path db = dir / "out" / "campaign.sqlite";
  EXPECT_EQ(sql(db, "SELECT group_concat(\"amets.threshold\", ',') FROM (SELECT * FROM runs ORDER BY run_id)"),
            "fixed,adaptive,fixed");
  EXPECT_EQ(sql(db, "SELECT count(*) FROM runs WHERE \"amets.threshold\" = 'fixed'"), "2");
  EXPECT_EQ(sql(db, "SELECT value FROM meta WHERE key = 'value_text'"), "typed");
  std::ifstream csv(dir / "out" / "runs.csv");
  const std::string runs_csv((std::istreambuf_iterator<char>(csv)), {});
  EXPECT_EQ(runs_csv.find("\"\"fixed\"\""), std::string::npos) << runs_csv.substr(0, 400);

  // A folder of the railcosim before (no value_text): resuming it with a campaign whose values
  // had quotes would mix the two forms in one column; it is refused and left as it was.
  sql(db, "DELETE FROM runs WHERE run_id = 3");
  sql(db, "DELETE FROM meta WHERE key = 'value_text'");
  try {
    run_campaign(file, o);
    FAIL() << "an old folder was resumed with values in the other form";
  } catch (const CampaignMismatchError& e) {
    EXPECT_THAT(e.what(), HasSubstr("older railcosim"));
    EXPECT_THAT(e.what(), HasSubstr("quotes"));
  }
  EXPECT_EQ(sql(db, "SELECT count(*) FROM runs"), "2");
  // Without a quoted value, the two forms are the same: the old folder is resumed and marked.
  const std::string plain = write_file(dir / "plain.yaml", "base: " + paper("attack-train3.yaml") +
                                                               "\ngrid:\n  simulation.duration: [35]\n"
                                                               "  simulation.sampling_period: [0.01]\n"
                                                               "  amets.threshold: [fixed, adaptive]\n");
  run_campaign(plain, options_for(dir / "plain", 1));
  const fs::path plain_db = dir / "plain" / "campaign.sqlite";
  for (const char* table : {"runs", "trains", "attacks", "packets"}) {
    sql(plain_db, std::string("DELETE FROM ") + table + " WHERE run_id = 2");
  }
  sql(plain_db, "DELETE FROM meta WHERE key = 'value_text'");
  EXPECT_EQ(run_campaign(plain, options_for(dir / "plain", 1)).ran, 1u);
  EXPECT_EQ(sql(plain_db, "SELECT value FROM meta WHERE key = 'value_text'"), "typed");
}

// A swept number is stored as the number the run read, however it is written; a quoted one is
// a text (the run reads it as one, and fails with "is not a number"). docs/campaigns.md, runs.
TEST(CampaignRunner, SweptNumbersAreSqlNumbersHoweverTheyAreWrittenAndQuotedOnesTexts) {
  const fs::path dir = fresh_dir("runner-typed-values");
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("attack-train3.yaml") +
                                                          "\ngrid:\n  simulation.sampling_period: [0.01]\n"
                                                          "  attacks[0].end: [34.0, 3.5e1, 36E0, 37.5, 1e2]\n");
  run_campaign(file, options_for(dir / "out", 2));
  const fs::path db = dir / "out" / "campaign.sqlite";
  const std::string column = "\"attacks[0].end\"";
  EXPECT_EQ(sql(db, "SELECT group_concat(typeof(" + column + "), ',') FROM (SELECT * FROM runs ORDER BY run_id)"),
            "real,real,real,real,real");
  EXPECT_EQ(sql(db, "SELECT count(*) FROM runs WHERE " + column + " > 36"), "2");  // 37.5 and 1e2, not 36E0
  EXPECT_EQ(sql(db, "SELECT count(*) FROM runs WHERE " + column + " = 35"), "1");
  EXPECT_EQ(sql(db, "SELECT group_concat(" + column + ", ',') FROM (SELECT * FROM runs ORDER BY run_id)"),
            "34.0,35.0,36.0,37.5,100.0");
  EXPECT_EQ(sql(db, "SELECT count(*) FROM runs WHERE status <> 'completed'"), "0");
  // The texts the rows read back, runs.csv and summary.json use: the number's shortest form.
  const CampaignData data = read(dir / "out");
  ASSERT_EQ(data.runs.size(), 5u);
  EXPECT_EQ(data.runs[1].values[1], (SweptValue{SweptValue::Kind::real, "35"}));
  EXPECT_THAT(file_text(dir / "out" / "summary.json"), HasSubstr("\"attacks[0].end\": \"100\""));

  const std::string quoted = write_file(dir / "quoted.yaml", "base: " + paper("attack-train3.yaml") +
                                                                 "\ngrid:\n  simulation.sampling_period: [0.01]\n"
                                                                 "  attacks[0].end: [\"34\", 34, '35']\n");
  run_campaign(quoted, options_for(dir / "quoted", 1));
  const fs::path qdb = dir / "quoted" / "campaign.sqlite";
  EXPECT_EQ(sql(qdb, "SELECT group_concat(typeof(" + column + ") || ':' || status, ',') FROM (SELECT * FROM runs ORDER BY run_id)"),
            "text:failed,integer:completed,text:failed");
  EXPECT_THAT(sql(qdb, "SELECT error FROM runs WHERE run_id = 1"), HasSubstr("attacks[0].end = '34' is not a number"));
  EXPECT_EQ(sql(qdb, "SELECT count(*) FROM runs WHERE " + column + " = 34"), "1");
  EXPECT_EQ(sql(qdb, "SELECT count(*) FROM runs WHERE " + column + " = '34'"), "1");
}

// Folders of the railcosim before value_text = typed stored a number as TEXT unless its text was
// the shortest form (34.0 was '34.0') and a quoted number as a number ("34" was 34). Resuming one
// would mix the two forms in one column: refused, naming a value, the folder left as it was;
// with no such value the forms agree: resumed, marked typed, rows as a fresh campaign's.
TEST(CampaignRunner, AnOlderFolderIsResumedOnlyWhereItStoredEveryValueAsThisOneDoes) {
  const fs::path dir = fresh_dir("runner-typed-resume");
  const std::string head = "base: " + paper("attack-train3.yaml") + "\ngrid:\n  simulation.duration: [36]\n"
                           "  simulation.sampling_period: [0.01]\n";
  // An older folder as that railcosim wrote it: the rows of this one, the swept column and the
  // meta key in the older form (the other columns are the same in both).
  auto make_older = [&](const std::string& name, const std::string& grid, const std::string& older_column,
                        const char* value_text) {
    const std::string file = write_file(dir / (name + ".yaml"), head + grid);
    run_campaign(file, options_for(dir / name, 2));
    const fs::path db = dir / name / "campaign.sqlite";
    sql(db, "UPDATE runs SET \"attacks[0].end\" = " + older_column);
    if (value_text) sql(db, std::string("UPDATE meta SET value = '") + value_text + "' WHERE key = 'value_text'");
    else sql(db, "DELETE FROM meta WHERE key = 'value_text'");
    for (const char* table : {"runs", "trains", "attacks", "packets"}) {
      sql(db, std::string("DELETE FROM ") + table + " WHERE run_id = 2");
    }
    return file;
  };
  auto refused = [&](const std::string& file, const std::string& name, const std::string& difference) {
    const fs::path db = dir / name / "campaign.sqlite";
    const std::string before = sql(db, "SELECT group_concat(run_id || typeof(\"attacks[0].end\") || \"attacks[0].end\") FROM runs");
    try {
      run_campaign(file, options_for(dir / name, 1));
      ADD_FAILURE() << name << ": an older folder was resumed with values stored otherwise";
    } catch (const CampaignMismatchError& e) {
      EXPECT_THAT(e.what(), HasSubstr(db.string() + " was written by an older railcosim, which stored a swept number "
                                      "as a text unless it was written in its shortest form (34.0, 3.5e1) and a quoted "
                                      "number (\"34\") as a number; this one stores what the run read, and a resume "
                                      "would mix the two in one column (" + difference + "): use another --out"));
    }
    EXPECT_EQ(sql(db, "SELECT group_concat(run_id || typeof(\"attacks[0].end\") || \"attacks[0].end\") FROM runs"), before);
    EXPECT_EQ(sql(db, "SELECT count(*) FROM runs"), "1") << name;
  };
  // 34.0 was the text '34.0'.
  refused(make_older("written", "  attacks[0].end: [34.0, 35]\n",
                     "CASE run_id WHEN 1 THEN '34.0' ELSE 35 END", "scalar"),
          "written", "attacks[0].end = 34.0: before the text '34.0', now the number 34");
  // "34" was the number 34 (the run failed: it reads a text).
  refused(make_older("quoted", "  attacks[0].end: [\"34\", 35]\n", "CASE run_id WHEN 1 THEN 34 ELSE 35 END", "scalar"),
          "quoted", "attacks[0].end = \"34\": before the number 34, now the text '34'");
  // Before value_text too (where no value is quoted).
  refused(make_older("oldest", "  attacks[0].end: [35, 1e2]\n", "CASE run_id WHEN 1 THEN 35 ELSE '1e2' END", nullptr),
          "oldest", "attacks[0].end = 1e2: before the text '1e2', now the number 100");

  // Every value in its shortest form, unquoted: both forms store the same; resumed and marked.
  const std::string same = make_older("same", "  attacks[0].end: [34, 35.5]\n  amets.threshold: [adaptive]\n",
                                      "CASE run_id WHEN 1 THEN 34 ELSE 35.5 END", "scalar");
  EXPECT_EQ(run_campaign(same, options_for(dir / "same", 1)).ran, 1u);
  const fs::path same_db = dir / "same" / "campaign.sqlite";
  EXPECT_EQ(sql(same_db, "SELECT value FROM meta WHERE key = 'value_text'"), "typed");
  run_campaign(same, options_for(dir / "fresh", 2));
  EXPECT_EQ(deterministic_rows(read(dir / "same")), deterministic_rows(read(dir / "fresh")));
  // ... and merged with a folder of this railcosim (the forms are then equal).
  merge_databases((dir / "merged.sqlite").string(), {same_db.string(), (dir / "fresh" / "campaign.sqlite").string()});
  const std::string oldest_same = make_older("oldest-same", "  attacks[0].end: [34, 35.5]\n",
                                             "CASE run_id WHEN 1 THEN 34 ELSE 35.5 END", nullptr);
  EXPECT_EQ(run_campaign(oldest_same, options_for(dir / "oldest-same", 2)).ran, 1u);
  EXPECT_EQ(sql(dir / "oldest-same" / "campaign.sqlite", "SELECT value FROM meta WHERE key = 'value_text'"), "typed");
}

// Shards of one campaign whose folders store values in different forms are not merged.
TEST(CampaignRunner, MergeRefusesShardsWhoseValuesAreStoredInDifferentForms) {
  const fs::path dir = fresh_dir("runner-typed-merge");
  const std::string file = small_campaign(dir);
  CampaignOptions s1 = options_for(dir / "s1", 1), s2 = options_for(dir / "s2", 1);
  s1.shard = Shard{1, 2};
  s2.shard = Shard{2, 2};
  run_campaign(file, s1);
  run_campaign(file, s2);
  sql(dir / "s2" / "campaign.sqlite", "UPDATE meta SET value = 'scalar' WHERE key = 'value_text'");
  try {
    merge_databases((dir / "merged.sqlite").string(),
                    {(dir / "s1" / "campaign.sqlite").string(), (dir / "s2" / "campaign.sqlite").string()});
    FAIL() << "merged";
  } catch (const CampaignMismatchError& e) {
    EXPECT_THAT(e.what(), HasSubstr("store swept values in different forms"));
  }
  EXPECT_FALSE(fs::exists(dir / "merged.sqlite"));
}

TEST(CampaignRunner, AnAttackFreeRunIsItsOwnGoldenRunAndNonEffective) {
  const fs::path dir = fresh_dir("runner-no-attack");
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("no-attack.yaml") +
                                                          "\ngrid:\n  simulation.duration: [30]\n"
                                                          "  simulation.sampling_period: [0.01]\n"
                                                          "replicates: 2\n");
  const CampaignOutcome o = run_campaign(file, options_for(dir / "out", 2));
  EXPECT_EQ(o.golden_runs, 2u);  // one simulation per run: the run is its golden run
  for (const RunRow& r : read(dir / "out").runs) {
    EXPECT_EQ(r.outcome, OutcomeClass::non_effective);
    EXPECT_EQ(r.position_deviation_m, 0.0);
    EXPECT_FALSE(r.golden_id.empty());
  }
}

TEST(CampaignRunner, PointsAreTheGridsEvenWhenASampledColumnHappensToBeConstant) {
  const fs::path dir = fresh_dir("runner-point-columns");
  // One draw per point: the sampled column is constant within each point, and still not a point column.
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("attack-train3.yaml") +
                                                          "\ngrid:\n  simulation.duration: [35]\n"
                                                          "  simulation.sampling_period: [0.01]\n"
                                                          "  attacks[0].end: [31, 33]\n"
                                                          "monte_carlo:\n  runs: 1\n"
                                                          "  sample:\n    attacks[0].start: {uniform: [29, 30]}\n");
  run_campaign(file, options_for(dir / "out", 1));
  const CampaignStats stats = compute_statistics(read(dir / "out"));
  EXPECT_EQ(stats.point_columns,
            (std::vector<std::string>{"simulation.duration", "simulation.sampling_period", "attacks[0].end"}));
  EXPECT_EQ(stats.points.size(), 2u);
}

TEST(CampaignRunner, SynthesisesEachDistinctGainProblemOnce) {
  const fs::path dir = fresh_dir("runner-gains");
  const std::string file = write_file(dir / "c.yaml", "base: " + paper("attack-train3.yaml") +
                                                          "\ngrid:\n  simulation.duration: [35]\n"
                                                          "  simulation.sampling_period: [0.01]\n"
                                                          "  gains: [synthesize]\n"
                                                          "  attacks[0].end: [31, 33]\n"
                                                          "replicates: 2\n");
  const CampaignOutcome o = run_campaign(file, options_for(dir / "out", 2));
  EXPECT_EQ(o.ran, 4u);
  EXPECT_EQ(o.syntheses, 1u);  // four runs, golden runs included, one gain problem
}

// Each distinct golden run computed once (golden_order_campaign: the key order that recomputed
// every run's golden run, 96 for 96 runs, and the other, 24), at -j 1 and -j 2, with the same
// rows at both.
TEST(CampaignRunner, EachDistinctGoldenRunIsComputedOnceWhateverTheOrderOfTheKeys) {
  const fs::path dir = fresh_dir("runner-golden-order");
  for (const bool attack_key_first : {true, false}) {
    const std::string file = golden_order_campaign(dir, attack_key_first);
    const std::string name = attack_key_first ? "ends-first" : "laws-first";
    for (const unsigned jobs : {1u, 2u}) {
      SCOPED_TRACE(name + " at -j " + std::to_string(jobs));
      const CampaignOutcome o = run_campaign(file, options_for(dir / (name + std::to_string(jobs)), jobs));
      EXPECT_EQ(o.ran, 96u);
      EXPECT_EQ(o.progress.failed, 0u);
      EXPECT_EQ(o.golden_runs, 24u);  // (threshold law, seed)
    }
    const CampaignData one = read(dir / (name + "1"));
    EXPECT_EQ(one.goldens.size(), 24u);
    EXPECT_EQ(deterministic_rows(one), deterministic_rows(read(dir / (name + "2"))));
  }
}

// A run kept in two shards (one run again into another folder): results.mat holds the run's wall
// time (in its compressed summary), so its bytes always differ; merge refused every such pair
// with outputs.mat (exit 2, "results.mat differs"). It is compared by presence; the CSVs are not.
TEST(KeptRunsMerge, ResultsMatIsComparedByPresenceAndACsvByItsBytes) {
  const fs::path dir = fresh_dir("kept-merge-mat");
  for (const char* shard : {"a", "b"}) {
    fs::create_directories(dir / shard / "runs/000001");
    std::ofstream(dir / shard / "runs/000001/events.csv") << "t_s,train,event,value,detail\n";
    std::ofstream(dir / shard / "runs/000001/results.mat") << "compressed, with wall time " << shard;
  }
  EXPECT_NO_THROW(merge_kept_runs((dir / "out1").string(), {(dir / "a").string(), (dir / "b").string()}));
  EXPECT_TRUE(fs::exists(dir / "out1/runs/000001/results.mat"));
  std::ofstream(dir / "b/runs/000001/events.csv", std::ios::app) << "1,1,trigger,0.1,\n";
  try {
    merge_kept_runs((dir / "out2").string(), {(dir / "a").string(), (dir / "b").string()});
    ADD_FAILURE() << "merged";
  } catch (const CampaignMismatchError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("(events.csv differs)"));
  }
  fs::remove(dir / "b/runs/000001/results.mat");
  try {
    merge_kept_runs((dir / "out3").string(), {(dir / "a").string(), (dir / "a").string(), (dir / "b").string()});
    ADD_FAILURE() << "merged";
  } catch (const CampaignMismatchError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("results.mat is only in"));
  }
}

}  // namespace
}  // namespace railcosim::campaigns
