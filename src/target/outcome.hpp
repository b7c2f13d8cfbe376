#pragma once
// What became of one run of a SLAM system. A failure is an outcome with a cause, never a number:
// only `ok` runs carry an ATE, so a crash can never be mistaken for a perfect score (the thesis
// scored failed runs as ATE 0).

#include <optional>
#include <string>
#include <string_view>

namespace slamtune::target {

enum class Outcome {
  ok,                  // exited 0, trajectory read, enough frames tracked, scored
  crashed,             // killed by a signal or a non-zero exit status (kept beside it)
  timeout,             // still running at the wall-clock limit; the process group was killed
  no_trajectory,       // finished but wrote no trajectory file (or an empty one)
  incomplete,          // the trajectory covers fewer frames than the minimum tracked fraction
  invalid_trajectory,  // unparsable, NaN/inf values, or more poses than frames
  interrupted,         // stopped by the user (Ctrl-C); not a property of the config
};

std::string_view to_string(Outcome outcome);
// Inverse of to_string; nullopt for an unknown word.
std::optional<Outcome> parse_outcome(std::string_view word);

// True for every outcome that says something bad about the config (all but ok and interrupted).
inline bool is_failure(Outcome outcome) {
  return outcome != Outcome::ok && outcome != Outcome::interrupted;
}

inline constexpr Outcome kAllOutcomes[] = {Outcome::ok,         Outcome::crashed,
                                           Outcome::timeout,    Outcome::no_trajectory,
                                           Outcome::incomplete, Outcome::invalid_trajectory,
                                           Outcome::interrupted};

}  // namespace slamtune::target
