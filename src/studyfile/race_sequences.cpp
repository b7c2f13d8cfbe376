#include "studyfile/race_sequences.hpp"

#include <algorithm>
#include <cmath>

namespace slamtune::studyfile {

std::size_t race_sequences_needed(std::size_t candidates, std::size_t looks, double alpha) {
  const double threshold = alpha / static_cast<double>(std::max<std::size_t>(looks, 1));
  std::size_t m = 1;
  while (static_cast<double>(std::max<std::size_t>(candidates, 1)) *
             std::ldexp(1.0, -static_cast<int>(m)) >=
         threshold)
    ++m;
  return m;
}

}  // namespace slamtune::studyfile
