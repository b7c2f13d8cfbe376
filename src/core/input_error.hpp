#pragma once
// The one error type for bad input anywhere in slamtune: a file (or option) that cannot be used
// as given. It names where the problem is and what to change, and the CLI turns it into exit 2.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace slamtune {

class InputError : public std::runtime_error {
 public:
  // `source` is a file path or an option name; `line` is 1-based, 0 when no line applies.
  InputError(std::string source, std::size_t line, const std::string& message);
  // "SOURCE:LINE:COLUMN: message", for a value located to its column (schema checks).
  InputError(std::string source, std::size_t line, std::size_t column, const std::string& message);
  explicit InputError(const std::string& message);

  const std::string& source() const { return source_; }
  std::size_t line() const { return line_; }

 private:
  std::string source_;
  std::size_t line_ = 0;
};

// Exit codes shared by every slamtune program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace slamtune
