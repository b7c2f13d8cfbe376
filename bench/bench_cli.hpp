#pragma once
// A CLI11 validator for the bench programs' numeric arguments. CLI11 2.1's CLI::PositiveNumber
// reports "abc" as "not in range 0.000000 to <DBL_MAX written out in 309 digits>", and
// CLI::Range lets "nan" through, so counts, seeds and budgets are checked with at_least(): the
// whole text must be a number of the option's type (no overflow, no trailing characters,
// finite) and at least `low`, else the message names the value and what to give.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

namespace slamtune::bench {

template <typename T>
CLI::Validator at_least(T low) {
  static_assert(std::is_arithmetic_v<T>);
  std::ostringstream bound;
  bound << low;
  std::string description = "MIN " + bound.str();
  if constexpr (std::is_integral_v<T>) {
    if (low == 0) description = "NONNEGATIVE";
    if (low == 1) description = "POSITIVE";
  }
  const std::string expected =
      (std::is_integral_v<T> ? "a whole number >= " : "a finite number >= ") + bound.str();
  return CLI::Validator(
      [low, expected](std::string& input) -> std::string {
        T value{};
        const char* end = input.data() + input.size();
        const auto [stop, error] = std::from_chars(input.data(), end, value);
        bool ok = error == std::errc{} && stop == end && value >= low;
        if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(value);
        return ok ? std::string{} : "'" + input + "' is not " + expected;
      },
      description);
}

}  // namespace slamtune::bench
