#include "method/selection.hpp"

#include <algorithm>
#include <numeric>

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

}  // namespace slamtune::method
