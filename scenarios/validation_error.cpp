#include "scenarios/validation_error.h"

#include <utility>

namespace railcosim::scenarios {

const std::string& SourceFile::str() const {
  static const std::string none;
  return name_ ? *name_ : none;
}

std::string format_validation_message(const SourceMark& where, const std::string& problem,
                                      const std::string& expected) {
  std::string out = where.file;
  // No line (a --set argument, scenarios/overrides.h): the file part names the whole source.
  if (where.line > 0) out += ':' + std::to_string(where.line) + ':' + std::to_string(where.column);
  out += ": error: " + problem;
  if (!expected.empty()) out += "; " + expected;
  // One line, always: a multi-line YAML scalar quoted in a message must not break it.
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

ValidationError::ValidationError(SourceMark where, std::string problem, std::string expected)
    : std::runtime_error(format_validation_message(where, problem, expected)),
      where_(std::move(where)),
      problem_(std::move(problem)),
      expected_(std::move(expected)) {}

}  // namespace railcosim::scenarios
