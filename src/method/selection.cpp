#include "method/selection.hpp"

#include <algorithm>
#include <numeric>
#include <string>
#include <unordered_map>

namespace slamtune::method {

std::vector<std::size_t> best_first(std::span<const double> objectives, std::size_t top_k) {
  std::vector<std::size_t> order(objectives.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto better = [&](std::size_t a, std::size_t b) {
    return objectives[a] < objectives[b] || (objectives[a] == objectives[b] && a < b);
  };
  const std::size_t keep = top_k > 0 ? std::min(top_k, order.size()) : order.size();
  const auto end = order.begin() + static_cast<std::ptrdiff_t>(keep);
  std::partial_sort(order.begin(), end, order.end(), better);
  order.erase(end, order.end());
  return order;
}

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
  std::vector<double> ates;
  ates.reserve(passed.size());
  for (const auto& candidate : passed) ates.push_back(*candidate.ate);
  std::vector<TrainedCandidate> best;
  for (const std::size_t i : best_first(ates, rule.top_k)) best.push_back(std::move(passed[i]));
  return best;
}

}  // namespace slamtune::method
