#pragma once
// Pareto dominance for minimised objectives, and what multi-objective optimisers and reports
// build on it: non-dominated sorting with constraint domination, crowding distance, exact
// hypervolume and a greedy hypervolume subset (Deb et al., "A fast and elitist multiobjective
// genetic algorithm: NSGA-II", IEEE TEC 2002; Deb 2000 for constraint domination).
//
// Constraint domination: a feasible point (violation 0) dominates every infeasible one; of two
// infeasible points the one with the smaller total violation dominates; two feasible points
// compare by Pareto dominance (no worse in every objective, better in one). Equal points,
// duplicates included, dominate neither way and so share a front.

#include <cstddef>
#include <span>
#include <vector>

namespace slamtune::optim {

// A told success: its objective values (minimised) and its constraint violation (0: feasible).
struct Evaluation {
  std::vector<double> values;
  double violation = 0.0;
};

// a is no worse than b in every objective and better in one (same length expected).
bool dominates(std::span<const double> a, std::span<const double> b);
bool constrained_dominates(const Evaluation& a, const Evaluation& b);

// The fronts of `points` under constraint domination, best first: front 0 holds the points no
// other point dominates, front 1 those only front 0 dominates, ... Each front lists indices
// into `points` in ascending order. Feasible points are sorted by the efficient non-dominated
// sort (Zhang et al., IEEE TEC 2015: lexicographic order, then each point into the first front
// none of whose members dominates it), with a binary search over the fronts for two objectives,
// O(n log n); infeasible ones follow, one front per distinct violation, smallest first.
std::vector<std::vector<std::size_t>> non_dominated_fronts(std::span<const Evaluation> points);

// The front index of every point (0 = non-dominated), by the same sort.
std::vector<std::size_t> non_domination_ranks(std::span<const Evaluation> points);

// Crowding distance of each member of one front (same order as `front`): per objective, the
// members sorted by value (ties by index), the first and last get infinity, each other one the
// gap between its neighbours divided by the objective's range there; an objective with no range
// adds nothing. A front of one or two members is all infinity. Copies of a point are each
// other's neighbours at distance 0 (ties ordered by index), so copies do not make each other
// look isolated.
std::vector<double> crowding_distances(std::span<const Evaluation> points,
                                       std::span<const std::size_t> front);

// The exact hypervolume that `points` dominate, bounded by `reference` (all minimised): the
// measure of the union of the boxes [p, reference]. Points not strictly below the reference in
// every objective add nothing. Any number of objectives: 1 (the longest segment), 2 (a sweep,
// O(n log n)), 3 and more by slicing along the last objective (Hypervolume by Slicing
// Objectives, While et al. 2006; O(n^(m-1) log n), meant for fronts of hundreds of points).
// Throws std::invalid_argument when a point's length differs from the reference's.
double hypervolume(std::span<const std::vector<double>> points, std::span<const double> reference);

// Greedy hypervolume subset selection: k of `candidates` (indices into points), each step
// taking the one adding the most hypervolume to those taken (ties: the lower index). The
// selection MO-TPE (Optuna's) uses to cut the last front that fits into its good group.
std::vector<std::size_t> greedy_hypervolume_subset(std::span<const std::vector<double>> points,
                                                   std::span<const std::size_t> candidates,
                                                   std::size_t k,
                                                   std::span<const double> reference);

}  // namespace slamtune::optim
