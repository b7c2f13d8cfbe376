#include "target/outcome.hpp"

namespace slamtune::target {

std::string_view to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::ok:
      return "ok";
    case Outcome::crashed:
      return "crashed";
    case Outcome::timeout:
      return "timeout";
    case Outcome::no_trajectory:
      return "no_trajectory";
    case Outcome::incomplete:
      return "incomplete";
    case Outcome::invalid_trajectory:
      return "invalid_trajectory";
    case Outcome::interrupted:
      return "interrupted";
  }
  return "unknown";
}

std::optional<Outcome> parse_outcome(std::string_view word) {
  for (const Outcome outcome : kAllOutcomes)
    if (to_string(outcome) == word) return outcome;
  return std::nullopt;
}

}  // namespace slamtune::target
