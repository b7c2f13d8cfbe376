#pragma once
// A random regression forest fitted to points of the unit cube, returned as each tree's leaf
// boxes (analysis/forest_anova.hpp decomposes them). The forest is OpenCV's cv::ml::RTrees
// (Breiman's random forest: bootstrap samples, a random subset of the dimensions tried at each
// split), read back through DTrees::getRoots/getNodes/getSplits; OpenCV stays inside the .cpp.
//
// Seeded: OpenCV 4.6's RTrees draws its bootstrap samples and split dimensions from the calling
// thread's cv::theRNG(), so the fit seeds it (and puts its state back afterwards, for any other
// OpenCV user in the process). The same seed and points give the same forest, on any number of
// cores; another seed, other bootstrap samples.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "analysis/forest_anova.hpp"

namespace slamtune::analysis {

struct ForestOptions {
  std::size_t trees = 16;
  // Dimensions tried at each split. 0: every dimension up to 3 (with one of two tried at
  // random, half the splits miss the better dimension: the fractions of the test functions
  // drifted by up to 0.1), a third of them beyond, rounded up: Breiman's rule for regression
  // forests (R's randomForest mtry = p/3). On bench/importance_speed's 8,871 successful trials
  // x 10 parameters the ATE forest trains in 0.57 s instead of 1.1 s with every dimension, for
  // fractions a little further from the truth (a pair of 0.11 comes out at 0.07, not 0.09).
  std::size_t split_dimensions = 0;
  std::size_t min_node_points = 5;  // a node with fewer points is a leaf (Breiman's nodesize 5)
  std::size_t max_depth = 25;       // OpenCV's own limit
  std::uint64_t seed = 1;
};

// Trees grown on one thread, each part of the forest from a seed of its own (see the .cpp).
inline constexpr std::size_t kTreesPerPart = 8;

// `points` is row-major, points.size() / dimensions rows, each coordinate in [0, 1];
// `responses` one per row. Throws std::invalid_argument on mismatched sizes or fewer than 2
// points.
std::vector<TreeBoxes> fit_forest_boxes(std::span<const double> points, std::size_t dimensions,
                                        std::span<const double> responses,
                                        const ForestOptions& options = {});

}  // namespace slamtune::analysis
