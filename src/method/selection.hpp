#pragma once
// Which trained configs go on to testing (thesis eq. 4.1): the training ATE c <= l_d of the
// training sequence and the run did not fail; optionally only the best k of those.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace slamtune::method {

struct TrainedCandidate {
  std::string id;             // trial id or config key
  std::optional<double> ate;  // training objective in ATE units; nullopt = failed
};

struct SelectionRule {
  double default_lower = 0.0;  // l_d of the training sequence
  std::size_t top_k = 0;       // 0: every candidate that passes
};

// Indices of `objectives` best (smallest) first, equal ones in index order; only the first
// `top_k` (0: all). The order every selection uses; only the kept ones are fully sorted (a
// train step can offer a million).
std::vector<std::size_t> best_first(std::span<const double> objectives, std::size_t top_k);

// The candidates that pass, best (smallest ATE) first; ties keep their input order.
// Duplicated ids (the same config trained twice) are kept once, with their best ATE.
std::vector<TrainedCandidate> select_candidates(const std::vector<TrainedCandidate>& trained,
                                                const SelectionRule& rule);

}  // namespace slamtune::method
