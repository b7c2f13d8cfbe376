#pragma once
// The training objective. On one sequence: the mean ATE over the runs of a trial. On several:
// the mean over sequences of (mean ATE on it / the default's mean on it), so sequences of
// different scale weigh alike and 1.0 means "as good as the default".

#include <optional>
#include <string>
#include <vector>

namespace slamtune::method {

struct SequenceScore {
  std::string sequence;
  std::vector<std::optional<double>> ates;  // one per repeat; nullopt = failed
};

struct ObjectiveValue {
  std::optional<double> value;  // nullopt when the trial failed (any sequence without a success)
  std::string failure;          // why, for the report
};

// `default_means` is empty for the single-sequence objective, else one mean per sequence.
// Rule: a trial with any failed run counts as failed, as the thesis's selection discards
// failed runs; a config that crashes some of the time is not a config to recommend.
ObjectiveValue training_objective(const std::vector<SequenceScore>& scores,
                                  const std::vector<double>& default_means);

}  // namespace slamtune::method
