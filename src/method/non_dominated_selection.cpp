#include "method/non_dominated_selection.hpp"

#include <algorithm>

#include "optim/pareto.hpp"

namespace slamtune::method {

std::vector<std::size_t> select_non_dominated(std::span<const ConfigObjectives> configs,
                                              bool require_eq_4_1, std::size_t top) {
  std::vector<std::size_t> competing;
  std::vector<optim::Evaluation> points;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const auto& c = configs[i];
    if (c.failed || (require_eq_4_1 && !c.passed_eq_4_1)) continue;
    competing.push_back(i);
    points.push_back({c.values, c.violation});
  }
  if (points.empty()) return {};
  const auto fronts = optim::non_dominated_fronts(points);
  std::vector<std::size_t> front = fronts.front();  // indices into points
  if (top > 0 && front.size() > top) {
    const auto distances = optim::crowding_distances(points, front);
    std::vector<std::size_t> order(front.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return distances[a] > distances[b]; });
    std::vector<std::size_t> kept;
    for (std::size_t k = 0; k < top; ++k) kept.push_back(front[order[k]]);
    front = std::move(kept);
  }
  std::stable_sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
    if (points[a].values.front() != points[b].values.front())
      return points[a].values.front() < points[b].values.front();
    return a < b;
  });
  std::vector<std::size_t> out;
  for (const std::size_t p : front) out.push_back(competing[p]);
  return out;
}

std::vector<std::size_t> non_dominated(std::span<const std::vector<double>> points) {
  if (points.empty()) return {};
  std::vector<optim::Evaluation> evaluations;
  for (const auto& p : points) evaluations.push_back({p, 0.0});
  return optim::non_dominated_fronts(evaluations).front();
}

double dominated_hypervolume(std::span<const std::vector<double>> points,
                             std::span<const double> reference) {
  return optim::hypervolume(points, reference);
}

double minimised(const ObjectiveSpec& objective, double value) {
  return objective.lower_is_better ? value : -value;
}

double constraint_violation(const std::vector<ObjectiveSpec>& constraints,
                            const std::map<ObjectiveMetric, double>& values) {
  double violation = 0.0;
  for (const auto& c : constraints) {
    const auto it = values.find(c.metric);
    if (it == values.end()) {
      violation += 1.0;
      continue;
    }
    const double bound = c.at_most.value_or(0.0);
    const double excess = it->second - bound;
    if (excess > 0.0) violation += bound > 0.0 ? excess / bound : excess;
  }
  return violation;
}

}  // namespace slamtune::method
