#include "outputs/buffered_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace railcosim::outputs {

void throw_write_error(const std::string& action, const std::string& path, int error) {
  throw WriteError("cannot " + action + " " + path + ": " + std::strerror(error));
}

BufferedFile::FdBuf::FdBuf(const std::string& path, std::size_t buffer_bytes)
    : path_(path), buffer_(new char[buffer_bytes]), size_(buffer_bytes) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw_write_error("create", path_, errno);
  setp(buffer_.get(), buffer_.get() + size_);
}

BufferedFile::FdBuf::~FdBuf() {
  if (fd_ >= 0) ::close(fd_);  // an abandoned file: what is still buffered is dropped
}

void BufferedFile::FdBuf::write_all(const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw_write_error("write", path_, errno);
    }
    if (w == 0) throw_write_error("write", path_, EIO);
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

void BufferedFile::FdBuf::flush_buffer() {
  const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
  setp(buffer_.get(), buffer_.get() + size_);  // emptied even if the write throws
  write_all(buffer_.get(), n);
}

BufferedFile::FdBuf::int_type BufferedFile::FdBuf::overflow(int_type c) {
  flush_buffer();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

int BufferedFile::FdBuf::sync() {
  flush_buffer();
  return 0;
}

std::streamsize BufferedFile::FdBuf::xsputn(const char* s, std::streamsize n) {
  const auto count = static_cast<std::size_t>(n);
  if (count <= static_cast<std::size_t>(epptr() - pptr())) {
    std::memcpy(pptr(), s, count);
    pbump(static_cast<int>(n));
  } else {
    flush_buffer();
    if (count < size_) {
      std::memcpy(pptr(), s, count);
      pbump(static_cast<int>(n));
    } else {
      write_all(s, count);
    }
  }
  return n;
}

void BufferedFile::FdBuf::close() {
  flush_buffer();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw_write_error("write", path_, errno);  // e.g. a deferred error of NFS
}

void BufferedFile::FdBuf::set_permissions(std::filesystem::perms mode) {
  if (::fchmod(fd_, static_cast<mode_t>(mode)) != 0) throw_write_error("set the mode of", path_, errno);
}

BufferedFile::BufferedFile(std::string path, std::size_t buffer_bytes)
    : path_(std::move(path)), tmp_(path_ + ".tmp"), buf_(tmp_, buffer_bytes), out_(&buf_) {
  // The streambuf throws WriteError; with badbit in the mask the stream rethrows it unchanged.
  out_.exceptions(std::ios::badbit);
}

BufferedFile::~BufferedFile() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove(tmp_, ec);
}

void BufferedFile::set_permissions(std::filesystem::perms mode) { buf_.set_permissions(mode); }

void BufferedFile::commit() {
  buf_.close();
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw WriteError("cannot rename " + tmp_ + " to " + path_ + ": " + ec.message());
  committed_ = true;
}

}  // namespace railcosim::outputs
