#include "core/distinct_configs.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include "core/config_identity.hpp"

namespace slamtune {

std::vector<DistinctConfig> best_of_each_config(std::span<const Config* const> configs,
                                                std::span<const double> objectives) {
  if (configs.size() != objectives.size())
    throw std::invalid_argument("best_of_each_config: one objective per config");
  const ConfigIdentityHash hash;
  const ConfigIdentityEqual equal;
  // (hash, position), sorted: equal configs are adjacent, each run of them in list order.
  std::vector<std::pair<std::size_t, std::size_t>> keyed(configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i) keyed[i] = {hash(configs[i]), i};
  std::sort(keyed.begin(), keyed.end());

  // best_at_first[i]: the best position of the config first met at i (npos: not a first).
  constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::vector<std::size_t> best_at_first(configs.size(), npos);
  std::size_t count = 0;
  std::vector<DistinctConfig> group;  // the distinct configs of one hash, rarely more than one
  for (std::size_t begin = 0; begin < keyed.size();) {
    std::size_t end = begin + 1;
    while (end < keyed.size() && keyed[end].first == keyed[begin].first) ++end;
    group.clear();
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t at = keyed[k].second;
      const auto same = std::find_if(group.begin(), group.end(), [&](const DistinctConfig& d) {
        return equal(configs[d.first], configs[at]);
      });
      if (same == group.end()) {
        group.push_back({at, at});  // positions rise within a hash: this is its first
      } else if (objectives[at] < objectives[same->best]) {
        same->best = at;
      }
    }
    for (const auto& d : group) best_at_first[d.first] = d.best;
    count += group.size();
    begin = end;
  }
  // In the order first met: a walk over the positions, not a second sort.
  std::vector<DistinctConfig> distinct;
  distinct.reserve(count);
  for (std::size_t i = 0; i < best_at_first.size(); ++i)
    if (best_at_first[i] != npos) distinct.push_back({i, best_at_first[i]});
  return distinct;
}

}  // namespace slamtune
