#pragma once
// One job at a time on a thread of its own, in the order posted: the run's CSV formatting while
// the simulation goes on (outputs/run_streams.h). Formatting timeseries.csv and packets.csv was
// 45 M of the paper case's 660 M instructions on the main thread (issue 12, point 3).
//
// post() first waits for the job before it, so that at most one job runs and one is being
// prepared; wait() waits for the last one. Both rethrow, once, what a job threw; a job that
// follows a failed one is not run. The destructor waits and swallows (a run that failed is
// abandoned anyway). The files a job writes must outlive the writer: declare it after them.
#include <functional>
#include <future>

#include <boost/asio/thread_pool.hpp>

namespace railcosim::outputs {

class BackgroundWriter {
 public:
  BackgroundWriter();
  ~BackgroundWriter();
  BackgroundWriter(const BackgroundWriter&) = delete;
  BackgroundWriter& operator=(const BackgroundWriter&) = delete;

  // After wait(): `job` runs on the writer's thread. Whatever it touches, the caller leaves alone
  // until the next wait() returns.
  void post(std::function<void()> job);
  // The last job has finished; rethrows what it threw.
  void wait();

 private:
  boost::asio::thread_pool thread_{1};
  std::future<void> last_;
};

}  // namespace railcosim::outputs
