#include "method/repeat_copies.hpp"

namespace slamtune::method {

std::string stored_digest(const storage::RunResultRecord& result) {
  const auto it = result.metrics.find(kTrajectoryDigestMetric);
  if (it == result.metrics.end() || !it->is_string()) return "";
  return it->get<std::string>();
}

bool repeats_are_copies(const std::string& first_digest, const std::string& second_digest) {
  return !first_digest.empty() && first_digest == second_digest;
}

bool deterministic_on(const FinishedRuns& runs, const std::string& sequence) {
  const auto first = runs.find({sequence, 0});
  const auto second = runs.find({sequence, 1});
  return first != runs.end() && second != runs.end() && first->second.ate && second->second.ate &&
         repeats_are_copies(first->second.digest, second->second.digest);
}

std::size_t repeats_needed(const FinishedRuns& runs, const std::string& sequence,
                           std::size_t repeats) {
  if (repeats < 2) return repeats;
  if (!runs.contains({sequence, 0}) || !runs.contains({sequence, 1})) return 2;
  return deterministic_on(runs, sequence) ? 2 : repeats;
}

}  // namespace slamtune::method
