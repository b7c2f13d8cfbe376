#include "method/selection.hpp"

#include <algorithm>
#include <map>

namespace slamtune::method {

std::vector<TrainedCandidate> select_candidates(const std::vector<TrainedCandidate>& trained,
                                                const SelectionRule& rule) {
  std::vector<TrainedCandidate> passed;
  std::map<std::string, std::size_t> index_of;
  for (const auto& candidate : trained) {
    if (!candidate.ate || *candidate.ate > rule.default_lower) continue;
    const auto found = index_of.find(candidate.id);
    if (found == index_of.end()) {
      index_of.emplace(candidate.id, passed.size());
      passed.push_back(candidate);
    } else if (*candidate.ate < *passed[found->second].ate) {
      passed[found->second].ate = candidate.ate;
    }
  }
  std::stable_sort(passed.begin(), passed.end(),
                   [](const auto& a, const auto& b) { return *a.ate < *b.ate; });
  if (rule.top_k > 0 && passed.size() > rule.top_k) passed.resize(rule.top_k);
  return passed;
}

}  // namespace slamtune::method
