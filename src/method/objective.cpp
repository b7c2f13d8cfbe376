#include "method/objective.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace slamtune::method {

ObjectiveValue training_objective(const std::vector<SequenceScore>& scores,
                                  const std::vector<double>& default_means) {
  if (scores.empty()) throw std::invalid_argument("training objective needs a sequence");
  const bool normalised = !default_means.empty();
  if (normalised && default_means.size() != scores.size()) {
    throw std::invalid_argument("one default mean per training sequence");
  }
  if (scores.size() > 1 && !normalised) {
    throw std::invalid_argument("several training sequences need the default's mean on each");
  }
  ObjectiveValue result;
  double total = 0.0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const auto& score = scores[i];
    if (score.ates.empty()) {
      result.failure = fmt::format("no run on {}", score.sequence);
      return result;
    }
    double sum = 0.0;
    for (const auto& ate : score.ates) {
      if (!ate) {
        result.failure = fmt::format("a run failed on {}", score.sequence);
        return result;
      }
      sum += *ate;
    }
    const double mean_ate = sum / static_cast<double>(score.ates.size());
    if (normalised) {
      if (!(default_means[i] > 0.0)) {
        throw std::invalid_argument(
            fmt::format("default mean ATE on {} must be positive", score.sequence));
      }
      total += mean_ate / default_means[i];
    } else {
      total += mean_ate;
    }
  }
  result.value = total / static_cast<double>(scores.size());
  return result;
}

}  // namespace slamtune::method
