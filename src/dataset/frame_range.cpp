#include "dataset/frame_range.hpp"

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"

namespace slamtune::dataset {
namespace {
std::optional<std::size_t> parse_index(std::string_view token, std::string_view text,
                                       const std::string& option) {
  if (token.empty()) return std::nullopt;
  const auto value = parse_int64(token);
  if (!value || *value < 0)
    throw InputError(option, 0,
                     fmt::format("'{}' is not a frame range: '{}' is not a frame index >= 0 "
                                 "(use A:B, A:, :B)",
                                 text, token));
  return static_cast<std::size_t>(*value);
}
}  // namespace

FrameRangeSpec parse_frame_range(std::string_view text, const std::string& option) {
  FrameRangeSpec spec;
  if (text.empty()) return spec;
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || text.find(':', colon + 1) != std::string_view::npos)
    throw InputError(
        option, 0,
        fmt::format("'{}' is not a frame range: expected A:B (frames A..B-1), A: or :B", text));
  spec.begin = parse_index(text.substr(0, colon), text, option).value_or(0);
  spec.end = parse_index(text.substr(colon + 1), text, option);
  if (spec.end && *spec.end <= spec.begin)
    throw InputError(option, 0,
                     fmt::format("frame range '{}' is empty: B must be greater than A", text));
  return spec;
}

FrameRange resolve_frame_range(const FrameRangeSpec& spec, std::size_t count,
                               const std::string& source) {
  const std::size_t end = spec.end.value_or(count);
  if (end > count || spec.begin >= end)
    throw InputError(source, 0,
                     fmt::format("frame range {}:{} does not fit the {} frames of the sequence "
                                 "(valid: 0 <= A < B <= {})",
                                 spec.begin, end, count, count));
  return FrameRange{spec.begin, end};
}

std::string to_string(const FrameRange& range) {
  return fmt::format("{}:{}", range.begin, range.end);
}

}  // namespace slamtune::dataset
