#include "core/input_lines.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <iterator>

namespace slamtune {

std::size_t editor_line_count(std::string_view text) {
  const auto newlines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  return newlines + (text.empty() || text.back() != '\n' ? 1 : 0);
}

InputError within_lines(const InputError& error, const std::string& source, std::string_view text) {
  const auto last = editor_line_count(text);
  if (error.source() != source || error.line() <= last) return error;
  // what() is "SOURCE:LINE: MESSAGE" (input_error.cpp): the message is what follows.
  const std::string located = fmt::format("{}:{}: ", error.source(), error.line());
  std::string message = error.what();
  if (message.starts_with(located)) message.erase(0, located.size());
  return InputError(error.source(), last, message);
}

InputError within_lines_of_its_file(const InputError& error) {
  if (error.line() == 0 || error.source().empty()) return error;
  std::ifstream in(error.source(), std::ios::binary);
  if (!in) return error;
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return within_lines(error, error.source(), text);
}

}  // namespace slamtune
