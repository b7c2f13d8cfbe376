#include "analysis/forest_anova.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slamtune::analysis {

void TreeBoxes::add_leaf(std::span<const double> leaf_lower, std::span<const double> leaf_upper,
                         double value) {
  if (leaf_lower.size() != dimensions || leaf_upper.size() != dimensions) {
    throw std::invalid_argument("a leaf box must have one interval per dimension");
  }
  lower.insert(lower.end(), leaf_lower.begin(), leaf_lower.end());
  upper.insert(upper.end(), leaf_upper.begin(), leaf_upper.end());
  values.push_back(value);
}

std::size_t pair_index(std::size_t i, std::size_t j, std::size_t dimensions) {
  // Pairs (i, i+1..d-1) come after the d-1 + d-2 + ... + (d-i) pairs of the rows before i.
  return i * dimensions - i * (i + 1) / 2 + (j - i - 1);
}

namespace {

// The grid of one tree in one dimension: the sorted distinct leaf bounds (0 and 1 among them),
// and each leaf's range of cells [first, end) on it.
struct DimensionGrid {
  std::vector<double> bounds;
  std::vector<std::size_t> first;  // per leaf
  std::vector<std::size_t> end;    // per leaf
  std::size_t cells() const { return bounds.size() - 1; }
  double width(std::size_t cell) const { return bounds[cell + 1] - bounds[cell]; }
};

DimensionGrid grid_of(const TreeBoxes& tree, std::size_t dim) {
  const std::size_t d = tree.dimensions;
  DimensionGrid grid;
  grid.bounds = {0.0, 1.0};
  for (std::size_t k = 0; k < tree.leaves(); ++k) {
    grid.bounds.push_back(tree.lower[k * d + dim]);
    grid.bounds.push_back(tree.upper[k * d + dim]);
  }
  std::sort(grid.bounds.begin(), grid.bounds.end());
  grid.bounds.erase(std::unique(grid.bounds.begin(), grid.bounds.end()), grid.bounds.end());
  const auto cell_of = [&](double bound) {
    return static_cast<std::size_t>(
        std::lower_bound(grid.bounds.begin(), grid.bounds.end(), bound) - grid.bounds.begin());
  };
  grid.first.resize(tree.leaves());
  grid.end.resize(tree.leaves());
  for (std::size_t k = 0; k < tree.leaves(); ++k) {
    grid.first[k] = cell_of(tree.lower[k * d + dim]);
    grid.end[k] = cell_of(tree.upper[k * d + dim]);
  }
  return grid;
}

}  // namespace

TreeVariance decompose_tree(const TreeBoxes& tree) {
  const std::size_t d = tree.dimensions;
  const std::size_t leaves = tree.leaves();
  if (tree.lower.size() != leaves * d || tree.upper.size() != leaves * d) {
    throw std::invalid_argument("a tree's boxes and values disagree in size");
  }
  TreeVariance result;
  result.main.assign(d, 0.0);
  result.interaction.assign(d >= 2 ? d * (d - 1) / 2 : 0, 0.0);

  // Volumes and lengths; a leaf of volume 0 covers nothing and is left out of every sum.
  std::vector<double> length(leaves * d);
  std::vector<double> volume(leaves, 1.0);
  for (std::size_t k = 0; k < leaves; ++k) {
    for (std::size_t i = 0; i < d; ++i) {
      const double lo = std::clamp(tree.lower[k * d + i], 0.0, 1.0);
      const double hi = std::clamp(tree.upper[k * d + i], 0.0, 1.0);
      length[k * d + i] = std::max(hi - lo, 0.0);
      volume[k] *= length[k * d + i];
    }
  }
  double covered = 0.0, mean = 0.0;
  for (std::size_t k = 0; k < leaves; ++k) {
    covered += volume[k];
    mean += volume[k] * tree.values[k];
  }
  if (covered <= 0.0) return result;
  mean /= covered;
  double largest_deviation = 0.0;
  for (std::size_t k = 0; k < leaves; ++k) {
    if (volume[k] <= 0.0) continue;
    const double deviation = tree.values[k] - mean;
    largest_deviation = std::max(largest_deviation, std::abs(deviation));
    result.total += volume[k] * deviation * deviation;
  }
  result.total /= covered;
  // A constant tree (up to rounding) has no variance to split.
  if (largest_deviation <= 1e-12 * std::max(1.0, std::abs(mean))) {
    result.total = 0.0;
    return result;
  }

  std::vector<DimensionGrid> grids;
  grids.reserve(d);
  for (std::size_t i = 0; i < d; ++i) grids.push_back(grid_of(tree, i));

  // Main effects: f_i on the cells of dim i, built from a 1D difference array.
  std::vector<double> marginal;
  for (std::size_t i = 0; i < d; ++i) {
    const auto& grid = grids[i];
    marginal.assign(grid.cells() + 1, 0.0);
    for (std::size_t k = 0; k < leaves; ++k) {
      if (volume[k] <= 0.0) continue;
      const double weight = tree.values[k] * volume[k] / length[k * d + i];
      marginal[grid.first[k]] += weight;
      marginal[grid.end[k]] -= weight;
    }
    double running = 0.0, variance = 0.0;
    for (std::size_t c = 0; c < grid.cells(); ++c) {
      running += marginal[c];
      const double deviation = running / covered - mean;
      variance += grid.width(c) * deviation * deviation;
    }
    result.main[i] = variance;
  }

  // Pairs: f_ij on the cells of dims i x j from a 2D difference array (a leaf adds its weight
  // at the four corners of its rectangle of cells), then 2D prefix sums.
  std::vector<double> table;
  for (std::size_t i = 0; i < d; ++i) {
    for (std::size_t j = i + 1; j < d; ++j) {
      const auto& gi = grids[i];
      const auto& gj = grids[j];
      const std::size_t rows = gi.cells() + 1, cols = gj.cells() + 1;
      table.assign(rows * cols, 0.0);
      for (std::size_t k = 0; k < leaves; ++k) {
        if (volume[k] <= 0.0) continue;
        const double weight = tree.values[k] * volume[k] / (length[k * d + i] * length[k * d + j]);
        const std::size_t r0 = gi.first[k], r1 = gi.end[k], c0 = gj.first[k], c1 = gj.end[k];
        table[r0 * cols + c0] += weight;
        table[r1 * cols + c0] -= weight;
        table[r0 * cols + c1] -= weight;
        table[r1 * cols + c1] += weight;
      }
      for (std::size_t r = 0; r < gi.cells(); ++r) {
        for (std::size_t c = 1; c < gj.cells(); ++c) table[r * cols + c] += table[r * cols + c - 1];
      }
      double variance = 0.0;
      for (std::size_t r = 0; r < gi.cells(); ++r) {
        for (std::size_t c = 0; c < gj.cells(); ++c) {
          if (r > 0) table[r * cols + c] += table[(r - 1) * cols + c];
          const double deviation = table[r * cols + c] / covered - mean;
          variance += gi.width(r) * gj.width(c) * deviation * deviation;
        }
      }
      // Var f_ij = V_i + V_j + V_ij (the parts are orthogonal); rounding may leave a tiny
      // negative rest where there is no interaction.
      result.interaction[pair_index(i, j, d)] =
          std::max(variance - result.main[i] - result.main[j], 0.0);
    }
  }
  return result;
}

ForestVariance decompose_forest(std::span<const TreeBoxes> trees) {
  ForestVariance forest;
  if (trees.empty()) return forest;
  const std::size_t d = trees.front().dimensions;
  forest.dimensions = d;
  const std::size_t pairs = d >= 2 ? d * (d - 1) / 2 : 0;
  std::vector<std::vector<double>> main(d), interaction(pairs);
  for (const auto& tree : trees) {
    if (tree.dimensions != d) throw std::invalid_argument("the trees disagree on the dimensions");
    const auto parts = decompose_tree(tree);
    if (parts.total <= 0.0) continue;
    ++forest.trees;
    for (std::size_t i = 0; i < d; ++i) main[i].push_back(parts.main[i] / parts.total);
    for (std::size_t p = 0; p < pairs; ++p) {
      interaction[p].push_back(parts.interaction[p] / parts.total);
    }
  }
  const auto spread = [](const std::vector<double>& fractions) {
    FractionSpread s;
    if (fractions.empty()) return s;
    const double n = static_cast<double>(fractions.size());
    for (const double f : fractions) s.mean += f;
    s.mean /= n;
    double squares = 0.0;
    for (const double f : fractions) squares += (f - s.mean) * (f - s.mean);
    s.std = std::sqrt(squares / n);
    return s;
  };
  for (const auto& fractions : main) forest.main.push_back(spread(fractions));
  for (const auto& fractions : interaction) forest.interaction.push_back(spread(fractions));
  return forest;
}

}  // namespace slamtune::analysis
