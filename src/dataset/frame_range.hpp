#pragma once
// A contiguous part of a sequence, "A:B" = frames A..B-1 (half-open, like Python slices), so a
// shortened ("m") sequence needs no copy of the images.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace slamtune::dataset {

struct FrameRangeSpec {
  std::size_t begin = 0;
  std::optional<std::size_t> end;  // nullopt: to the last frame
};

// "A:B", "A:", ":B", ":" or "" (everything). Throws InputError naming `option` when malformed.
FrameRangeSpec parse_frame_range(std::string_view text, const std::string& option = "--frames");

struct FrameRange {
  std::size_t begin = 0;
  std::size_t end = 0;  // exclusive
  std::size_t size() const { return end - begin; }
};

// Resolves a spec against a sequence of `count` frames; an empty or out-of-bounds range throws
// InputError naming `source`.
FrameRange resolve_frame_range(const FrameRangeSpec& spec, std::size_t count,
                               const std::string& source);

std::string to_string(const FrameRange& range);

}  // namespace slamtune::dataset
