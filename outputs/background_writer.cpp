#include "outputs/background_writer.h"

#include <boost/asio/post.hpp>

namespace railcosim::outputs {

BackgroundWriter::BackgroundWriter() = default;

BackgroundWriter::~BackgroundWriter() {
  if (last_.valid()) last_.wait();
  thread_.join();
}

void BackgroundWriter::post(std::function<void()> job) {
  wait();
  std::packaged_task<void()> task(std::move(job));
  last_ = task.get_future();
  boost::asio::post(thread_, std::move(task));
}

void BackgroundWriter::wait() {
  if (!last_.valid()) return;
  std::future<void> last = std::move(last_);
  last.get();
}

}  // namespace railcosim::outputs
