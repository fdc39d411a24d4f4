#pragma once
// The one kind of error a user sees for bad input: a position in a scenario file and a single line
//   file:line:col: error: what is wrong; what is expected
// Lines and columns are 1-based; without a line (line 0: a `--set` argument) the message is
//   --set 'key=value': error: what is wrong; what is expected Thrown by the loader before anything runs; the CLI prints what()
// and exits with status 2.
#include <memory>
#include <stdexcept>
#include <string>

namespace railcosim::scenarios {

// A file name, shared by every copy: a scenario of 10^4 trains has ~10^5 marks (every node and
// key of its tree), and a name longer than 15 characters was a heap copy in each (5 MB of the
// loading peak at 10^4 trains; issue 12, scale). Reads as a const std::string&.
class SourceFile {
 public:
  SourceFile() = default;
  SourceFile(std::string name) : name_(std::make_shared<const std::string>(std::move(name))) {}
  SourceFile(const char* name) : SourceFile(std::string(name)) {}
  const std::string& str() const;
  operator const std::string&() const { return str(); }
  bool empty() const { return str().empty(); }
  friend bool operator==(const SourceFile& a, const SourceFile& b) { return a.str() == b.str(); }

 private:
  std::shared_ptr<const std::string> name_;
};

struct SourceMark {
  SourceFile file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
};

class ValidationError : public std::runtime_error {
 public:
  ValidationError(SourceMark where, std::string problem, std::string expected);
  const SourceMark& where() const { return where_; }
  const std::string& problem() const { return problem_; }
  const std::string& expected() const { return expected_; }

 private:
  SourceMark where_;
  std::string problem_;
  std::string expected_;
};

// "file:line:col: error: problem; expected" (the text of ValidationError::what()).
std::string format_validation_message(const SourceMark& where, const std::string& problem,
                                      const std::string& expected);

}  // namespace railcosim::scenarios
