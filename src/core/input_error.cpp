#include "core/input_error.hpp"

#include <fmt/format.h>

namespace slamtune {
namespace {
std::string format_location(const std::string& source, std::size_t line,
                            const std::string& message) {
  if (source.empty()) return message;
  if (line == 0) return fmt::format("{}: {}", source, message);
  return fmt::format("{}:{}: {}", source, line, message);
}
}  // namespace

InputError::InputError(std::string source, std::size_t line, const std::string& message)
    : std::runtime_error(format_location(source, line, message)),
      source_(std::move(source)),
      line_(line) {}

InputError::InputError(std::string source, std::size_t line, std::size_t column,
                       const std::string& message)
    : std::runtime_error(column == 0 || line == 0 || source.empty()
                             ? format_location(source, line, message)
                             : fmt::format("{}:{}:{}: {}", source, line, column, message)),
      source_(std::move(source)),
      line_(line) {}

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

}  // namespace slamtune
