#pragma once
// Keeping a bad-input message on a line the file has. yaml-cpp marks an empty value or an
// unexpected end of the text at the end of the text, which is one line past the last when the
// text ends with a newline (line 3 of a file of 2 lines, which no editor shows): the readers
// of text pass their errors through within_lines(), which names the last line instead.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/input_error.hpp"

namespace slamtune {

// The lines of `text` as an editor counts them: a last line without a newline counts, an empty
// text has one (empty) line.
std::size_t editor_line_count(std::string_view text);

// `error` as it is, unless it is about `source` and names a line past the end of `text`: then
// the same message on the last line of `text`.
InputError within_lines(const InputError& error, const std::string& source, std::string_view text);

// within_lines() with the text of the file `error` names (read now; `error` as it is when it
// names no line or the file cannot be read): for a reader given a parsed node, not the text.
InputError within_lines_of_its_file(const InputError& error);

}  // namespace slamtune
