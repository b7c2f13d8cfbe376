#pragma once
// Each distinct config of a list once, at its best objective: what selection asks of a train
// step, which can hold a million trials with a million configs. A hash table of a million
// configs spends its time allocating nodes and missing the cache; sorting the configs' hashes
// is one contiguous pass (the equal configs end up side by side) and a linear walk after it.

#include <cstddef>
#include <span>
#include <vector>

#include "core/config.hpp"

namespace slamtune {

struct DistinctConfig {
  std::size_t first = 0;  // where the config first occurs in the list
  std::size_t best = 0;   // where it has its lowest objective (the first of equal lowest ones)
};

// configs[i] scored objectives[i] (the two spans have the same length). Configs are the same as
// ConfigIdentityEqual says. The result is in the order configs are first met.
std::vector<DistinctConfig> best_of_each_config(std::span<const Config* const> configs,
                                                std::span<const double> objectives);

}  // namespace slamtune
