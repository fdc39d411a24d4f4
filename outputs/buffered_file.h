#pragma once
// An output file written through a large buffer under a temporary name (NAME.tmp) and renamed to
// NAME by commit(). Destroyed without commit() (a failed run), it removes the temporary file.
// Every write is checked: the first one that fails (disk full, file size limit — the CLI ignores
// SIGXFSZ so that it is an EFBIG error, not a kill —, I/O error) throws a WriteError naming the
// file and the reason, out of whatever `stream() << ...` was writing.
#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string>

namespace railcosim::outputs {

// A file could not be created or written (disk full, file size limit, I/O error, ...): the text
// names the path and the reason (strerror).
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "cannot ACTION PATH: strerror(errno)" as a WriteError.
[[noreturn]] void throw_write_error(const std::string& action, const std::string& path, int error);

class BufferedFile {
 public:
  // Throws WriteError if the file cannot be created.
  explicit BufferedFile(std::string path, std::size_t buffer_bytes = std::size_t{1} << 20);
  ~BufferedFile();
  BufferedFile(const BufferedFile&) = delete;
  BufferedFile& operator=(const BufferedFile&) = delete;

  // Writes that fail throw WriteError (the stream's exceptions() include badbit).
  std::ostream& stream() { return out_; }
  // Gives the temporary file exactly `mode` (fchmod(2) on the open file, no umask), so that the
  // rename of commit() stays the last step. Throws WriteError.
  void set_permissions(std::filesystem::perms mode);
  // Flushes, closes (both checked) and renames. Throws WriteError.
  void commit();
  const std::string& path() const { return path_; }

 private:
  // A file descriptor behind a buffer; a failed write() throws WriteError.
  class FdBuf : public std::streambuf {
   public:
    FdBuf(const std::string& path, std::size_t buffer_bytes);
    ~FdBuf() override;
    void close();  // flush and close, checked
    void set_permissions(std::filesystem::perms mode);  // fchmod, checked
   protected:
    int_type overflow(int_type c) override;
    int sync() override;
    std::streamsize xsputn(const char* s, std::streamsize n) override;
   private:
    void flush_buffer();
    void write_all(const char* data, std::size_t n);
    std::string path_;
    std::unique_ptr<char[]> buffer_;
    std::size_t size_;
    int fd_ = -1;
  };

  std::string path_, tmp_;
  FdBuf buf_;
  std::ostream out_;
  bool committed_ = false;
};

}  // namespace railcosim::outputs
