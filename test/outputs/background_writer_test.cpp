// The run's CSV formatting on a thread of its own (outputs/background_writer.h, run_streams.h):
// jobs in order, one at a time, off the calling thread; a job's error surfaces once and stops the
// jobs after it; a run whose writer fails leaves no folder behind.
#include "outputs/background_writer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "outputs/run.h"
#include "scenarios/scenario_loader.h"

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;

TEST(BackgroundWriter, RunsTheJobsInOrderOneAtATimeOffTheCallingThread) {
  std::vector<int> done;  // touched only by the jobs: post() waits for the job before
  std::atomic<int> running{0};
  std::atomic<bool> overlapped{false};
  std::atomic<bool> on_caller{false};
  const std::thread::id caller = std::this_thread::get_id();
  {
    BackgroundWriter writer;
    for (int i = 0; i < 20; ++i) {
      writer.post([&, i] {
        if (running.fetch_add(1) != 0) overlapped = true;
        if (std::this_thread::get_id() == caller) on_caller = true;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        done.push_back(i);
        running.fetch_sub(1);
      });
    }
    writer.wait();
    EXPECT_EQ(done.size(), 20u);
    writer.post([&] { done.push_back(20); });
  }  // the destructor waits for the last job
  std::vector<int> expected(21);
  for (int i = 0; i <= 20; ++i) expected[static_cast<std::size_t>(i)] = i;
  EXPECT_EQ(done, expected);
  EXPECT_FALSE(overlapped);
  EXPECT_FALSE(on_caller);
}

TEST(BackgroundWriter, AJobsErrorSurfacesOnceAndTheJobAfterItIsNotRun) {
  BackgroundWriter writer;
  bool ran_after = false;
  writer.post([] { throw std::runtime_error("disk full"); });
  try {
    writer.post([&] { ran_after = true; });
    FAIL() << "post() after a failed job must rethrow its error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full");
  }
  writer.wait();  // nothing pending: reported once
  EXPECT_FALSE(ran_after);
  writer.post([] { throw std::logic_error("second"); });
  EXPECT_THROW(writer.wait(), std::logic_error);
  EXPECT_NO_THROW(writer.wait());
}

// The series observer runs on the writer's thread: its error ends the run (at the next hand-over
// or in finish()) like any other, and the temporary folder is removed.
TEST(BackgroundWriter, ARunWhoseWriterFailsThrowsAndLeavesNoFolder) {
  struct FailingObserver : core::RowSink {
    std::size_t rows = 0;
    void row(const core::RecordTable&, std::size_t) override {
      if (++rows == 100) throw std::runtime_error("observer failed at row 100");
    }
  } observer;
  const fs::path parent = fs::path(RAILCOSIM_BINARY_DIR) / "test-background-writer";
  fs::remove_all(parent);
  scenarios::Scenario s =
      scenarios::load_scenario((fs::path(RAILCOSIM_SOURCE_DIR) / "scenarios/paper/no-attack.yaml").string());
  s.simulation.duration_s = 20;
  scenarios::RunOptions options;
  options.out_dir = (parent / "run").string();
  RunHooks hooks;
  hooks.series_observer = &observer;
  try {
    run_scenario(s, options, hooks);
    FAIL() << "the run must fail";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "observer failed at row 100");
  }
  EXPECT_EQ(observer.rows, 100u);  // nothing after the failing row
  EXPECT_FALSE(fs::exists(parent / "run"));
  EXPECT_FALSE(fs::exists(parent / ".run.partial"));
}

}  // namespace
}  // namespace railcosim::outputs
