#include "outputs/buffered_file.h"

#include <filesystem>
#include <stdexcept>

namespace railcosim::outputs {

BufferedFile::BufferedFile(std::string path, std::size_t buffer_bytes)
    : path_(std::move(path)), tmp_(path_ + ".tmp"), buffer_(new char[buffer_bytes]) {
  // The buffer must be installed before open() to take effect with libstdc++.
  out_.rdbuf()->pubsetbuf(buffer_.get(), static_cast<std::streamsize>(buffer_bytes));
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + tmp_);
}

BufferedFile::~BufferedFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

void BufferedFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + tmp_);
  out_.close();
  if (out_.fail()) throw std::runtime_error("cannot write " + tmp_);
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp_ + " to " + path_);
  committed_ = true;
}

}  // namespace railcosim::outputs
