#pragma once
// The order in which trained configs go on to testing: best first. (Which of them pass,
// thesis eq. 4.1, is select_configs' part, in study_results.cpp.)

#include <cstddef>
#include <span>
#include <vector>

namespace slamtune::method {

// Indices of `objectives` best (smallest) first, equal ones in index order; only the first
// `top_k` (0: all). The order every selection uses; only the kept ones are fully sorted (a
// train step can offer a million).
std::vector<std::size_t> best_first(std::span<const double> objectives, std::size_t top_k);

}  // namespace slamtune::method
