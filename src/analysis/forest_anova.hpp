#pragma once
// fANOVA (Hutter, Hoos & Leyton-Brown 2014, "An efficient approach for assessing
// hyperparameter importance"): the functional ANOVA of a regression forest, computed exactly
// from each tree's leaves. A tree is piecewise constant on axis-aligned boxes of the unit cube
// [0,1]^d; under the uniform measure its variance splits into the variance of each marginal
// f_i (main effects), of each f_ij less the two main effects (pairwise interactions), and a rest
// (higher orders). Each tree gives fractions of its own variance; a forest gives their mean and
// spread over its trees.
//
// Cost per tree: a marginal over the dims S is constant on the grid of that tree's split points
// in S, so each leaf adds its value x (its volume in the other dims) to its range of grid cells
// through a difference array, and prefix sums give the marginal: O(leaves + cells) for a dim
// or a pair, never leaves x leaves.

#include <cstddef>
#include <span>
#include <vector>

namespace slamtune::analysis {

// One regression tree as the boxes of its leaves: leaf k covers [lower, upper] (row k of the
// row-major leaves x dimensions arrays) and predicts values[k]. The boxes partition [0,1]^d.
struct TreeBoxes {
  std::size_t dimensions = 0;
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<double> values;

  std::size_t leaves() const { return values.size(); }
  void add_leaf(std::span<const double> leaf_lower, std::span<const double> leaf_upper,
                double value);
};

// Position of the pair (i, j), i < j < dimensions, in the interaction lists: (0,1), (0,2), ...,
// (0,d-1), (1,2), ...
std::size_t pair_index(std::size_t i, std::size_t j, std::size_t dimensions);

// One tree's variance and its parts (absolute, not fractions).
struct TreeVariance {
  double total = 0.0;
  std::vector<double> main;         // V_i, one per dimension
  std::vector<double> interaction;  // V_ij in pair_index order
};

TreeVariance decompose_tree(const TreeBoxes& tree);

// A fraction of the variance over the trees: the mean of the trees' fractions and their
// standard deviation (over trees, as the fANOVA reference implementation reports it).
struct FractionSpread {
  double mean = 0.0;
  double std = 0.0;
};

struct ForestVariance {
  std::size_t dimensions = 0;
  std::size_t trees = 0;  // trees with a variance above 0 (a constant tree has no fractions)
  std::vector<FractionSpread> main;
  std::vector<FractionSpread> interaction;  // pair_index order
};

// Throws std::invalid_argument when the trees disagree on the dimensions.
ForestVariance decompose_forest(std::span<const TreeBoxes> trees);

}  // namespace slamtune::analysis
