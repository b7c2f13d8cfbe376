#pragma once
// Selection for a multi-objective study (issue 34): the trained configs that no other beats
// in every objective, the non-dominated set, instead of the lowest training ATE.
//
// Each config comes with its objective values, minimised (a `better: higher` objective is
// negated by minimised()), and its constraint violation (constraint_violation: 0 when every
// `at_most` holds). Constraint domination decides (optim/pareto.hpp): a feasible config beats
// an infeasible one, and a config with a failed training run is never selected. Where the study
// applies thesis eq. 4.1 to accuracy (select's rule), only configs that passed it compete. When
// the front is larger than `top`, those kept are spread along it: largest crowding distance
// first (the extremes, the most accurate and the fastest, always), ties in the configs' order.
// The kept configs are listed by their first objective, then in the configs' order.

#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "method/objective_values.hpp"

namespace slamtune::method {

struct ConfigObjectives {
  std::vector<double> values;  // one per objective, minimised
  double violation = 0.0;
  bool failed = false;  // a training run failed: never selected
  bool passed_eq_4_1 = true;
};

std::vector<std::size_t> select_non_dominated(std::span<const ConfigObjectives> configs,
                                              bool require_eq_4_1, std::size_t top);

// For the layers above (the report): the indices of the points no other dominates (all
// minimised, ascending), and the hypervolume they dominate up to `reference` (optim/pareto.hpp).
std::vector<std::size_t> non_dominated(std::span<const std::vector<double>> points);
double dominated_hypervolume(std::span<const std::vector<double>> points,
                             std::span<const double> reference);

// An objective's value as selection minimises it.
double minimised(const ObjectiveSpec& objective, double value);

// How far `values` (metric -> a config's value) exceed the constraints, summed, each relative
// to its bound ((value - at_most) / at_most; the plain excess for a bound of 0), so constraints
// in different units add up; 0 when all hold. A metric without a value counts as violated by 1.
double constraint_violation(const std::vector<ObjectiveSpec>& constraints,
                            const std::map<ObjectiveMetric, double>& values);

}  // namespace slamtune::method
