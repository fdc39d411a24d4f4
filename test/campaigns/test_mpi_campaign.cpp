// The MPI campaign (campaigns/mpi_campaign.h) over an in-process transport: K ranks as K threads
// exchanging messages through one hub, so that rank 0's hand-out loop, the workers and the
// start-up verdicts are tested without mpirun (test/campaigns/cli_campaign.sh runs the real
// module under mpirun). And the loader's refusals (campaigns/mpi_transport.h).
#include <sys/wait.h>
#include <unistd.h>

#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "campaign_test_support.h"
#include "campaigns/campaign_runner.h"
#include "campaigns/mpi_campaign.h"
#include "campaigns/mpi_transport.h"
#include "campaigns/results_db.h"
#include "outputs/buffered_file.h"
#include "scenarios/validation_error.h"

namespace railcosim::campaigns {
namespace {

using namespace campaign_testing;
using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace fs = std::filesystem;

// The mailboxes of one job's ranks. A message is taken by the first receive that matches it, in
// arrival order (MPI's order between messages of one source and tag).
class Hub {
 public:
  static constexpr int kBroadcastTag = -2;  // never matched by a receive of any tag

  explicit Hub(int size) : boxes_(static_cast<std::size_t>(size)) {}
  int size() const { return static_cast<int>(boxes_.size()); }
  void post(int to, MpiTransport::Message m) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      boxes_.at(static_cast<std::size_t>(to)).push_back(std::move(m));
    }
    changed_.notify_all();
  }
  MpiTransport::Message take(int me, int source, int tag) {
    std::unique_lock<std::mutex> lock(mutex_);
    auto& box = boxes_.at(static_cast<std::size_t>(me));
    for (;;) {
      for (auto it = box.begin(); it != box.end(); ++it) {
        const bool tag_ok = tag == MpiTransport::kAny ? it->tag >= 0 : it->tag == tag;
        if (tag_ok && (source == MpiTransport::kAny || it->source == source)) {
          MpiTransport::Message m = std::move(*it);
          box.erase(it);
          return m;
        }
      }
      changed_.wait(lock);
    }
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::deque<MpiTransport::Message>> boxes_;
};

class ThreadRank final : public MpiTransport {
 public:
  ThreadRank(Hub& hub, int rank) : hub_(hub), rank_(rank) {}
  int rank() const override { return rank_; }
  int size() const override { return hub_.size(); }
  void broadcast(std::string& text) override {
    if (rank_ == 0) {
      for (int r = 1; r < size(); ++r) hub_.post(r, {0, Hub::kBroadcastTag, text});
    } else {
      text = hub_.take(rank_, 0, Hub::kBroadcastTag).bytes;
    }
  }
  void send(int destination, int tag, const std::string& bytes) override { hub_.post(destination, {rank_, tag, bytes}); }
  Message receive(int source, int tag) override { return hub_.take(rank_, source, tag); }
  void abort(int status) override {
    ADD_FAILURE() << "rank " << rank_ << " aborted the job with " << status;
    std::abort();
  }

 private:
  Hub& hub_;
  int rank_;
};

struct RankResult {
  CampaignOutcome outcome;
  std::exception_ptr error;
};

// run_campaign_mpi on `ranks` threads, one transport each.
std::vector<RankResult> run_job(int ranks, const std::string& file, const CampaignOptions& options) {
  Hub hub(ranks);
  std::vector<RankResult> results(static_cast<std::size_t>(ranks));
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] {
      ThreadRank mpi(hub, r);
      try {
        results[static_cast<std::size_t>(r)].outcome = run_campaign_mpi(mpi, file, options);
      } catch (...) {
        results[static_cast<std::size_t>(r)].error = std::current_exception();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  return results;
}

// 3 points x 2 seeds of the attack on train 3, 40 s at h = 10 ms: 6 runs, 2 golden runs.
std::string campaign_file(const fs::path& dir) {
  return write_file(dir / "campaign.yaml", "name: mpi\nbase: " + paper("attack-train3.yaml") +
                                               "\ngrid:\n  simulation.duration: [40]\n"
                                               "  simulation.sampling_period: [0.01]\n"
                                               "  attacks[0].end: [31, 33, 36]\n"
                                               "replicates: 2\n");
}

CampaignOptions options_for(const fs::path& out, unsigned jobs = 1) {
  CampaignOptions o;
  o.out_dir = out.string();
  o.jobs = jobs;
  return o;
}

CampaignData read(const fs::path& dir) { return ResultsDb::open_read_only((dir / "campaign.sqlite").string()).read_all(); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(MpiCampaign, ThreeRanksRecordTheRowsOfOneThread) {
  const fs::path dir = fresh_dir("mpi-three-ranks");
  const std::string file = campaign_file(dir);
  const CampaignOutcome one = run_campaign(file, options_for(dir / "j1"));
  ASSERT_EQ(one.ran, 6u);
  const std::vector<RankResult> job = run_job(3, file, options_for(dir / "mpi"));
  for (const RankResult& r : job) ASSERT_FALSE(r.error);
  const CampaignOutcome& root = job[0].outcome;
  EXPECT_EQ(root.ran, 6u);
  EXPECT_EQ(root.progress.recorded, 6u);
  EXPECT_EQ(root.progress.total, 6u);
  EXPECT_EQ(root.progress.failed, 0u);
  // Each worker keeps its own golden cache: 2 golden runs in all, at most once per worker.
  EXPECT_GE(root.golden_runs, one.golden_runs);
  EXPECT_LE(root.golden_runs, 2 * one.golden_runs);
  EXPECT_EQ(root.database, (dir / "mpi" / "campaign.sqlite").string());
  for (std::size_t r = 1; r < job.size(); ++r) EXPECT_EQ(job[r].outcome.ran, 0u);  // workers: empty
  EXPECT_EQ(deterministic_rows(read(dir / "j1")), deterministic_rows(read(dir / "mpi")));
  EXPECT_EQ(slurp(dir / "j1" / "summary.json"), slurp(dir / "mpi" / "summary.json"));

  // Resumed with nothing left to run: every worker is stopped at once.
  const std::vector<RankResult> again = run_job(3, file, options_for(dir / "mpi"));
  for (const RankResult& r : again) ASSERT_FALSE(r.error);
  EXPECT_EQ(again[0].outcome.ran, 0u);
  EXPECT_EQ(again[0].outcome.progress.resumed, 6u);
}

// Rank 0 hands a worker the runs of one golden run after another (campaigns/golden_order.h): in
// the key order that made every run recompute its golden run (each worker's cache held 8 + 12 of
// the 24), each is computed once, but for one a worker took over when no golden run was left to
// start; the rows are those of one thread.
TEST(MpiCampaign, EachGoldenRunOnOneWorkerWhateverTheOrderOfTheKeys) {
  const fs::path dir = fresh_dir("mpi-golden-order");
  const std::string file = golden_order_campaign(dir, true);
  run_campaign(file, options_for(dir / "j1"));
  const std::vector<RankResult> job = run_job(3, file, options_for(dir / "mpi"));
  for (const RankResult& r : job) ASSERT_FALSE(r.error);
  EXPECT_EQ(job[0].outcome.ran, 96u);
  EXPECT_GE(job[0].outcome.golden_runs, 24u);
  EXPECT_LE(job[0].outcome.golden_runs, 25u);  // 2 workers: at most one taken over
  EXPECT_EQ(deterministic_rows(read(dir / "j1")), deterministic_rows(read(dir / "mpi")));
}

// A worker's kept file that cannot be written (the file size limit, EFBIG) stops the job as on a
// thread: rank 0 throws the WriteError, the workers end normally, no run is recorded, and a
// resumed job runs them all.
TEST(MpiCampaign, AWorkersWriteErrorStopsTheCampaignAndRecordsNothingOfIt) {
  const fs::path dir = fresh_dir("mpi-write-error");
  // 100 s of the paper case: packets.csv is ~1.2 MB a run, over the limit below.
  const std::string file = write_file(dir / "campaign.yaml", "name: mpi\nbase: " + paper("attack-train3.yaml") +
                                                                 "\ngrid:\n  attacks[0].end: [31, 36]\n"
                                                                 "replicates: 2\nkeep: [packets]\n");
  const int status = with_file_size_limit(512 * 1024, [&] {
    const std::vector<RankResult> job = run_job(3, file, options_for(dir / "mpi"));
    for (std::size_t r = 1; r < job.size(); ++r) {
      if (job[r].error) _exit(5);  // a worker must end normally
    }
    if (job[0].error) std::rethrow_exception(job[0].error);
  }, (dir / "message").string());
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  ASSERT_EQ(WEXITSTATUS(status), 10) << "the job did not stop with a WriteError on rank 0";
  EXPECT_THAT(slurp(dir / "message"), HasSubstr(std::strerror(EFBIG)));
  EXPECT_THAT(slurp(dir / "message"), HasSubstr("the campaign stopped with 0 of 4 runs recorded"));
  EXPECT_TRUE(read(dir / "mpi").runs.empty());

  const std::vector<RankResult> resumed = run_job(3, file, options_for(dir / "mpi"));
  for (const RankResult& r : resumed) ASSERT_FALSE(r.error);
  EXPECT_EQ(resumed[0].outcome.ran, 4u);
  EXPECT_EQ(resumed[0].outcome.progress.failed, 0u);
}

// As on threads: a kept run folder the database does not record is replaced by the worker, but
// not while a file of the user's is in it: the job stops as on a write error, the file kept.
TEST(MpiCampaign, AResumeReplacesAKeptRunFolderItHadNotRecorded) {
  const fs::path dir = fresh_dir("mpi-keep-leftover");
  const std::string file = write_file(dir / "campaign.yaml", slurp(campaign_file(dir)) + "keep: [timeseries]\n");
  run_campaign(file, options_for(dir / "j1"));
  CampaignOptions half = options_for(dir / "mpi");
  half.shard = Shard{1, 2};  // runs 1, 3, 5
  run_campaign(file, half);
  fs::copy(dir / "mpi/runs/000001", dir / "mpi/runs/000002", fs::copy_options::recursive);
  // A file railcosim writes that this campaign does not keep: replaced, not merged into.
  write_file(dir / "mpi/runs/000002/packets.csv", "of the attempt the database does not know");
  write_file(dir / "mpi/runs/000002/notes.txt", "mine");
  const std::vector<RankResult> stopped = run_job(3, file, options_for(dir / "mpi"));
  for (std::size_t r = 1; r < stopped.size(); ++r) EXPECT_FALSE(stopped[r].error) << "rank " << r;
  ASSERT_TRUE(stopped[0].error);
  try {
    std::rethrow_exception(stopped[0].error);
  } catch (const outputs::WriteError& e) {
    EXPECT_THAT(e.what(), HasSubstr("runs/000002 holds notes.txt, which railcosim does not write"));
  } catch (...) {
    ADD_FAILURE() << "rank 0 did not stop with a WriteError";
  }
  EXPECT_EQ(slurp(dir / "mpi/runs/000002/notes.txt"), "mine");
  fs::remove(dir / "mpi/runs/000002/notes.txt");
  const std::vector<RankResult> job = run_job(3, file, options_for(dir / "mpi"));
  for (const RankResult& r : job) ASSERT_FALSE(r.error);
  EXPECT_EQ(job[0].outcome.progress.recorded, 6u);
  EXPECT_EQ(job[0].outcome.progress.failed, 0u);
  EXPECT_FALSE(fs::exists(dir / "mpi/runs/000002/packets.csv"));
  // summary.json scenario_sha256 (the resolved scenario's) as on threads, for the workers' runs too.
  for (const char* run : {"000001", "000002", "000006"}) {
    const auto sha = [&](const char* folder) {
      const std::string text = slurp(dir / folder / "runs" / run / "summary.json");
      const std::size_t at = text.find("\"scenario_sha256\": \"");
      return at == std::string::npos ? std::string() : text.substr(at + 20, 64);
    };
    EXPECT_EQ(sha("mpi").size(), 64u) << run;
    EXPECT_EQ(sha("mpi"), sha("j1")) << run;
  }
  EXPECT_TRUE(slurp(dir / "mpi/runs/000002/timeseries.csv") == slurp(dir / "j1/runs/000002/timeseries.csv"));
  EXPECT_EQ(deterministic_rows(read(dir / "j1")), deterministic_rows(read(dir / "mpi")));
}

TEST(MpiCampaign, OneRankRunsOnThreads) {
  const fs::path dir = fresh_dir("mpi-one-rank");
  const std::string file = campaign_file(dir);
  const std::vector<RankResult> job = run_job(1, file, options_for(dir / "mpi", 2));
  ASSERT_FALSE(job[0].error);
  EXPECT_EQ(job[0].outcome.ran, 6u);
  run_campaign(file, options_for(dir / "j1"));
  EXPECT_EQ(deterministic_rows(read(dir / "j1")), deterministic_rows(read(dir / "mpi")));
}

// Every rank of a job that could not start ends with rank 0's status and message.
void expect_verdict(const std::vector<RankResult>& job, int status, const std::string& message_part) {
  ASSERT_TRUE(job[0].error);
  std::string root_message;
  try {
    std::rethrow_exception(job[0].error);
  } catch (const std::exception& e) {
    root_message = e.what();
  }
  EXPECT_THAT(root_message, HasSubstr(message_part));
  for (std::size_t r = 1; r < job.size(); ++r) {
    ASSERT_TRUE(job[r].error) << "rank " << r;
    try {
      std::rethrow_exception(job[r].error);
    } catch (const MpiWorkerAbort& e) {
      EXPECT_EQ(e.exit_status(), status) << "rank " << r;
      EXPECT_EQ(std::string(e.what()), root_message) << "rank " << r;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "rank " << r << " threw " << e.what() << " instead of MpiWorkerAbort";
    }
  }
}

TEST(MpiCampaign, AnInvalidCampaignEndsEveryRankWithStatus2) {
  const fs::path dir = fresh_dir("mpi-invalid");
  const std::string file =
      write_file(dir / "bad.yaml", "base: " + paper("attack-train3.yaml") + "\ngrid:\n  amets.rho_maxx: [0.2]\n");
  const std::vector<RankResult> job = run_job(3, file, options_for(dir / "out"));
  expect_verdict(job, 2, "bad.yaml:3:");
  EXPECT_THROW(std::rethrow_exception(job[0].error), scenarios::ValidationError);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(MpiCampaign, ARefusedFolderEndsEveryRankWithStatus3AndKeepsItsFiles) {
  const fs::path dir = fresh_dir("mpi-refused");
  const std::string file = campaign_file(dir);
  fs::create_directories(dir / "someone");
  write_file(dir / "someone" / "thesis.tex", "precious");
  const std::vector<RankResult> job = run_job(2, file, options_for(dir / "someone"));
  expect_verdict(job, 3, "someone");
  EXPECT_THROW(std::rethrow_exception(job[0].error), NotACampaignFolderError);
  EXPECT_EQ(slurp(dir / "someone" / "thesis.tex"), "precious");
}

TEST(MpiTransportLoader, AMissingModuleIsAnErrorNamingThePathAndDlopensReason) {
  int argc = 0;
  char** argv = nullptr;
  try {
    open_mpi_transport("/nonexistent/librailcosim_mpi.so", argc, argv);
    FAIL() << "no error";
  } catch (const MpiModuleError& e) {
    EXPECT_THAT(e.what(), StartsWith("cannot load /nonexistent/librailcosim_mpi.so: "));
    EXPECT_THAT(e.what(), HasSubstr("No such file"));
  }
}

TEST(MpiTransportLoader, ALibraryWithoutTheFactoryIsAnErrorNamingTheFactory) {
  int argc = 0;
  char** argv = nullptr;
  try {
    open_mpi_transport("libm.so.6", argc, argv);
    FAIL() << "no error";
  } catch (const MpiModuleError& e) {
    EXPECT_THAT(e.what(), StartsWith("cannot load libm.so.6: "));
    EXPECT_THAT(e.what(), HasSubstr(kMpiTransportFactory));
  }
}

}  // namespace
}  // namespace railcosim::campaigns
