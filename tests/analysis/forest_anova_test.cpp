// fANOVA of regression trees and forests: exact on trees whose decomposition is known by hand,
// equal to a brute-force computation (every marginal summed leaf by leaf on every cell) on
// random trees, and within 0.02 of the analytic fractions when a forest (OpenCV's RTrees) is
// fitted to functions with a known variance decomposition.
#include "analysis/forest_anova.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "analysis/regression_forest.hpp"
#include "core/random.hpp"
#include "core/random_draw.hpp"

namespace slamtune::analysis {
namespace {

TreeBoxes unit_tree(std::size_t dimensions) {
  TreeBoxes tree;
  tree.dimensions = dimensions;
  return tree;
}

TEST(ForestAnova, PairIndexCountsThePairsInRowOrder) {
  std::size_t expected = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    for (std::size_t j = i + 1; j < 5; ++j) EXPECT_EQ(pair_index(i, j, 5), expected++);
  }
}

TEST(ForestAnova, OneSplitIsAllMainEffect) {
  // f = 0 for x0 <= 0.3, 1 above: variance 0.3 * 0.7, all of it x0's.
  auto tree = unit_tree(2);
  tree.add_leaf(std::vector{0.0, 0.0}, std::vector{0.3, 1.0}, 0.0);
  tree.add_leaf(std::vector{0.3, 0.0}, std::vector{1.0, 1.0}, 1.0);
  const auto parts = decompose_tree(tree);
  EXPECT_NEAR(parts.total, 0.21, 1e-12);
  EXPECT_NEAR(parts.main[0], 0.21, 1e-12);
  EXPECT_NEAR(parts.main[1], 0.0, 1e-12);
  EXPECT_NEAR(parts.interaction[0], 0.0, 1e-12);
}

TEST(ForestAnova, ACheckerboardIsAllInteraction) {
  // +1 / -1 in the quadrants: both marginals are constant 0, so the variance 1 is the pair's.
  auto tree = unit_tree(2);
  tree.add_leaf(std::vector{0.0, 0.0}, std::vector{0.5, 0.5}, 1.0);
  tree.add_leaf(std::vector{0.0, 0.5}, std::vector{0.5, 1.0}, -1.0);
  tree.add_leaf(std::vector{0.5, 0.0}, std::vector{1.0, 0.5}, -1.0);
  tree.add_leaf(std::vector{0.5, 0.5}, std::vector{1.0, 1.0}, 1.0);
  const auto parts = decompose_tree(tree);
  EXPECT_NEAR(parts.total, 1.0, 1e-12);
  EXPECT_NEAR(parts.main[0], 0.0, 1e-12);
  EXPECT_NEAR(parts.main[1], 0.0, 1e-12);
  EXPECT_NEAR(parts.interaction[0], 1.0, 1e-12);
}

TEST(ForestAnova, AConstantTreeHasNoFractions) {
  auto tree = unit_tree(3);
  tree.add_leaf(std::vector{0.0, 0.0, 0.0}, std::vector{0.5, 1.0, 1.0}, 2.0);
  tree.add_leaf(std::vector{0.5, 0.0, 0.0}, std::vector{1.0, 1.0, 1.0}, 2.0);
  EXPECT_EQ(decompose_tree(tree).total, 0.0);
  const std::vector<TreeBoxes> trees = {tree};
  EXPECT_EQ(decompose_forest(trees).trees, 0u);
}

// A random tree: each box is split in a random dimension at a random point until `leaves`.
TreeBoxes random_tree(std::size_t dimensions, std::size_t leaves, Rng& rng) {
  struct Box {
    std::vector<double> lower, upper;
  };
  std::vector<Box> boxes = {
      {std::vector<double>(dimensions, 0.0), std::vector<double>(dimensions, 1.0)}};
  while (boxes.size() < leaves) {
    const auto k = draw_index(rng, boxes.size());
    const auto dim = draw_index(rng, dimensions);
    Box box = boxes[k];
    const double at = box.lower[dim] + (box.upper[dim] - box.lower[dim]) * draw_unit(rng);
    Box above = box;
    box.upper[dim] = at;
    above.lower[dim] = at;
    boxes[k] = box;
    boxes.push_back(above);
  }
  auto tree = unit_tree(dimensions);
  for (const auto& b : boxes) tree.add_leaf(b.lower, b.upper, draw_normal(rng));
  return tree;
}

// The variance of the marginal over the dims `dims`, by brute force: on every cell of the
// grid of all the tree's bounds in those dims, the marginal is the sum over the leaves that
// cover the cell of value x volume in the other dims.
double brute_force_marginal_variance(const TreeBoxes& tree, const std::vector<std::size_t>& dims) {
  const std::size_t d = tree.dimensions;
  std::vector<std::vector<double>> bounds;
  for (const auto dim : dims) {
    std::vector<double> b = {0.0, 1.0};
    for (std::size_t k = 0; k < tree.leaves(); ++k) {
      b.push_back(tree.lower[k * d + dim]);
      b.push_back(tree.upper[k * d + dim]);
    }
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    bounds.push_back(b);
  }
  double mean = 0.0;
  for (std::size_t k = 0; k < tree.leaves(); ++k) {
    double volume = 1.0;
    for (std::size_t i = 0; i < d; ++i) volume *= tree.upper[k * d + i] - tree.lower[k * d + i];
    mean += volume * tree.values[k];
  }
  double variance = 0.0;
  const std::function<void(std::size_t, std::vector<double>&, double)> visit =
      [&](std::size_t level, std::vector<double>& centre, double area) {
        if (level == dims.size()) {
          double marginal = 0.0;
          for (std::size_t k = 0; k < tree.leaves(); ++k) {
            double rest = 1.0;
            bool covers = true;
            for (std::size_t i = 0; i < d; ++i) {
              const auto at = std::find(dims.begin(), dims.end(), i);
              const double lo = tree.lower[k * d + i], hi = tree.upper[k * d + i];
              if (at == dims.end()) {
                rest *= hi - lo;
              } else if (const double x = centre[static_cast<std::size_t>(at - dims.begin())];
                         x < lo || x > hi) {
                covers = false;
              }
            }
            if (covers) marginal += tree.values[k] * rest;
          }
          variance += area * (marginal - mean) * (marginal - mean);
          return;
        }
        const auto& b = bounds[level];
        for (std::size_t c = 0; c + 1 < b.size(); ++c) {
          centre[level] = 0.5 * (b[c] + b[c + 1]);
          visit(level + 1, centre, area * (b[c + 1] - b[c]));
        }
      };
  std::vector<double> centre(dims.size());
  visit(0, centre, 1.0);
  return variance;
}

TEST(ForestAnova, DifferenceArraysMatchBruteForceOnRandomTrees) {
  Rng rng(3);
  for (int t = 0; t < 5; ++t) {
    const auto tree = random_tree(3, 40, rng);
    const auto parts = decompose_tree(tree);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(parts.main[i], brute_force_marginal_variance(tree, {i}), 1e-12);
      for (std::size_t j = i + 1; j < 3; ++j) {
        const double pair = brute_force_marginal_variance(tree, {i, j});
        EXPECT_NEAR(parts.interaction[pair_index(i, j, 3)], pair - parts.main[i] - parts.main[j],
                    1e-12);
      }
    }
    // The full marginal is the tree itself.
    EXPECT_NEAR(parts.total, brute_force_marginal_variance(tree, {0, 1, 2}), 1e-12);
  }
}

// `count` uniform points of [0,1]^d (row-major) and f at each, plus normal noise of that std.
struct Sample {
  std::vector<double> points, responses;
};
Sample sampled(std::size_t d, std::size_t count, const std::function<double(const double*)>& f,
               std::uint64_t seed, double noise = 0.0) {
  Rng rng(seed);
  Sample sample{std::vector<double>(count * d), std::vector<double>(count)};
  for (std::size_t n = 0; n < count; ++n) {
    for (std::size_t i = 0; i < d; ++i) sample.points[n * d + i] = draw_unit(rng);
    sample.responses[n] = f(&sample.points[n * d]);
    if (noise > 0.0) sample.responses[n] += noise * draw_normal(rng);
  }
  return sample;
}

// Fits a forest to `count` uniform points of [0,1]^d through f and decomposes it.
ForestVariance fitted(std::size_t d, std::size_t count,
                      const std::function<double(const double*)>& f) {
  const auto [points, responses] = sampled(d, count, f, 11);
  const auto trees = fit_forest_boxes(points, d, responses);
  EXPECT_EQ(trees.size(), ForestOptions{}.trees);
  return decompose_forest(trees);
}

TEST(ForestAnovaOfAForest, AdditiveFunction) {
  // f = x1 + 2 x2: Var = 1/12 + 4/12, so x1 has 1/5 and x2 4/5; no interaction.
  const auto forest = fitted(2, 3000, [](const double* x) { return x[0] + 2.0 * x[1]; });
  EXPECT_NEAR(forest.main[0].mean, 0.2, 0.02);
  EXPECT_NEAR(forest.main[1].mean, 0.8, 0.02);
  EXPECT_NEAR(forest.interaction[0].mean, 0.0, 0.02);
  EXPECT_LT(forest.main[1].std, 0.02);  // the trees agree
}

TEST(ForestAnovaOfAForest, PureInteraction) {
  // f = x1 x2 on [-1,1]^2 (x = 2u - 1): both marginals are 0, the variance is all the pair's.
  const auto forest =
      fitted(2, 3000, [](const double* u) { return (2 * u[0] - 1) * (2 * u[1] - 1); });
  EXPECT_NEAR(forest.main[0].mean, 0.0, 0.02);
  EXPECT_NEAR(forest.main[1].mean, 0.0, 0.02);
  EXPECT_NEAR(forest.interaction[0].mean, 1.0, 0.02);
}

TEST(ForestAnovaOfAForest, SobolGFunction) {
  // G(x) = prod_i (|4 x_i - 2| + a_i) / (1 + a_i) on [0,1]^3, a = (0, 1, 9). Each factor has
  // mean 1 and variance V_i = (1/3) / (1 + a_i)^2, and the product's variance is
  // V = prod_i (1 + V_i) - 1; a subset S has V_S = prod_{i in S} V_i. So
  // V_1 = 1/3, V_2 = 1/12, V_3 = 1/300, V = 0.449259 and the fractions are
  // S_1 = 0.74196, S_2 = 0.18549, S_3 = 0.00742, S_12 = 0.06183, S_13 = 0.00247,
  // S_23 = 0.00062 (S_123 = 0.00021 is the rest).
  const double a[] = {0.0, 1.0, 9.0};
  const auto forest = fitted(3, 5000, [&](const double* x) {
    double g = 1.0;
    for (int i = 0; i < 3; ++i) g *= (std::abs(4 * x[i] - 2) + a[i]) / (1 + a[i]);
    return g;
  });
  double v[3], total = 1.0;
  for (int i = 0; i < 3; ++i) {
    v[i] = (1.0 / 3.0) / ((1 + a[i]) * (1 + a[i]));
    total *= 1 + v[i];
  }
  total -= 1.0;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(forest.main[i].mean, v[i] / total, 0.02) << "S_" << i + 1;
    for (std::size_t j = i + 1; j < 3; ++j) {
      EXPECT_NEAR(forest.interaction[pair_index(i, j, 3)].mean, v[i] * v[j] / total, 0.02)
          << "S_" << i + 1 << j + 1;
    }
  }
}

TEST(ForestAnovaOfAForest, TheSameSeedGivesTheSameForestAndAnotherSeedAnother) {
  const auto [points, responses] = sampled(
      2, 400, [](const double* x) { return x[0]; }, 5, 0.3);
  ForestOptions options;
  const auto first = decompose_forest(fit_forest_boxes(points, 2, responses, options));
  const auto again = decompose_forest(fit_forest_boxes(points, 2, responses, options));
  options.seed = 2;
  const auto other = decompose_forest(fit_forest_boxes(points, 2, responses, options));
  EXPECT_EQ(first.main[0].mean, again.main[0].mean);
  EXPECT_EQ(first.interaction[0].std, again.interaction[0].std);
  EXPECT_NE(first.main[0].mean, other.main[0].mean);
}

// A forest grows in parts of kTreesPerPart trees, each part on a thread with a seed of its own:
// 20 trees are parts of 8, 8 and 4; the first part is the forest of 8 from the same seed, the
// second grows other trees, and the whole is the same from one fit to the next.
TEST(ForestAnovaOfAForest, AForestGrowsInSeededPartsTheSameOnAnyCores) {
  const auto [points, responses] = sampled(
      2, 300, [](const double* x) { return x[0] * x[1]; }, 7, 0.2);
  ForestOptions options;
  options.trees = 20;
  const auto forest = fit_forest_boxes(points, 2, responses, options);
  ASSERT_EQ(forest.size(), 20u);
  const auto again = fit_forest_boxes(points, 2, responses, options);
  const auto whole = decompose_forest(forest);
  EXPECT_EQ(whole.main[0].mean, decompose_forest(again).main[0].mean);
  EXPECT_EQ(whole.interaction[0].std, decompose_forest(again).interaction[0].std);
  options.trees = kTreesPerPart;
  const auto eight = decompose_forest(fit_forest_boxes(points, 2, responses, options));
  const std::span<const TreeBoxes> trees(forest);
  const auto first_part = decompose_forest(trees.first(kTreesPerPart));
  EXPECT_EQ(first_part.main[0].mean, eight.main[0].mean);
  EXPECT_EQ(first_part.main[1].mean, eight.main[1].mean);
  const auto second_part = decompose_forest(trees.subspan(kTreesPerPart, kTreesPerPart));
  EXPECT_NE(second_part.main[0].mean, first_part.main[0].mean);
}

}  // namespace
}  // namespace slamtune::analysis
