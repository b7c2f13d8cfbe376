#include "method/selection.hpp"

#include <algorithm>
#include <numeric>
#include <string>
#include <unordered_map>

namespace slamtune::method {

std::vector<TrainedCandidate> select_candidates(const std::vector<TrainedCandidate>& trained,
                                                const SelectionRule& rule) {
  // Each id once at its best ATE, in the order first met; then best first, ties in that order.
  // A train step can offer a million: a hash index, and only the top k fully ordered.
  std::vector<TrainedCandidate> passed;
  std::unordered_map<std::string, std::size_t> index_of;
  for (const auto& candidate : trained) {
    if (!candidate.ate || *candidate.ate > rule.default_lower) continue;
    const auto [found, added] = index_of.try_emplace(candidate.id, passed.size());
    if (added) {
      passed.push_back(candidate);
    } else if (*candidate.ate < *passed[found->second].ate) {
      passed[found->second].ate = candidate.ate;
    }
  }
  std::vector<std::size_t> order(passed.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto better = [&](std::size_t a, std::size_t b) {
    return *passed[a].ate < *passed[b].ate || (*passed[a].ate == *passed[b].ate && a < b);
  };
  const std::size_t keep =
      rule.top_k > 0 ? std::min<std::size_t>(rule.top_k, order.size()) : order.size();
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                    better);
  std::vector<TrainedCandidate> best;
  best.reserve(keep);
  for (std::size_t k = 0; k < keep; ++k) best.push_back(std::move(passed[order[k]]));
  return best;
}

}  // namespace slamtune::method
