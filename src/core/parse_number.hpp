#pragma once
// Locale-free number parsing with std::from_chars: a whole token must be a number, nothing else.

#include <cstdint>
#include <optional>
#include <string_view>

namespace slamtune {

// The token as a double, or nullopt if it is not entirely a number. "nan"/"inf" parse (as
// from_chars does); callers that need finite values check with parse_finite_double.
std::optional<double> parse_double(std::string_view token);
// As parse_double, but nullopt also for NaN and infinities.
std::optional<double> parse_finite_double(std::string_view token);
std::optional<std::int64_t> parse_int64(std::string_view token);

}  // namespace slamtune
