#pragma once
// An output file written through a large buffer under a temporary name (NAME.tmp) and renamed to
// NAME by commit(). Destroyed without commit() (a failed run), it removes the temporary file.
#include <fstream>
#include <memory>
#include <string>

namespace railcosim::outputs {

class BufferedFile {
 public:
  // Throws std::runtime_error if the file cannot be created.
  explicit BufferedFile(std::string path, std::size_t buffer_bytes = std::size_t{1} << 20);
  ~BufferedFile();
  BufferedFile(const BufferedFile&) = delete;
  BufferedFile& operator=(const BufferedFile&) = delete;

  std::ostream& stream() { return out_; }
  // Flushes, checks that every write succeeded, closes and renames. Throws std::runtime_error.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  std::unique_ptr<char[]> buffer_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace railcosim::outputs
