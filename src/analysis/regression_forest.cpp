#include "analysis/regression_forest.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <algorithm>
#include <future>
#include <stdexcept>

namespace slamtune::analysis {

namespace {

// The leaves of the tree under `root` as boxes: walking down, a split on dimension v at c
// narrows the left child to values <= c and the right child to values > c (swapped when the
// split is "inversed"), which is how RTrees::predict walks a point.
TreeBoxes boxes_of_tree(const cv::ml::DTrees& forest, int root, std::size_t dimensions) {
  const auto& nodes = forest.getNodes();
  const auto& splits = forest.getSplits();
  TreeBoxes tree;
  tree.dimensions = dimensions;
  struct Pending {
    int node;
    std::vector<double> lower, upper;
  };
  std::vector<Pending> stack;
  stack.push_back(
      {root, std::vector<double>(dimensions, 0.0), std::vector<double>(dimensions, 1.0)});
  while (!stack.empty()) {
    Pending at = std::move(stack.back());
    stack.pop_back();
    const auto& node = nodes.at(static_cast<std::size_t>(at.node));
    if (node.left < 0 || node.right < 0 || node.split < 0) {
      tree.add_leaf(at.lower, at.upper, node.value);
      continue;
    }
    // Every dimension is declared ordered, so each split is a threshold (subsetOfs, the bitset
    // of a categorical split, means nothing here).
    const auto& split = splits.at(static_cast<std::size_t>(node.split));
    const auto v = static_cast<std::size_t>(split.varIdx);
    const double c = std::clamp(static_cast<double>(split.c), at.lower[v], at.upper[v]);
    Pending below{split.inversed ? node.right : node.left, at.lower, at.upper};
    Pending above{split.inversed ? node.left : node.right, std::move(at.lower),
                  std::move(at.upper)};
    below.upper[v] = c;
    above.lower[v] = c;
    stack.push_back(std::move(above));
    stack.push_back(std::move(below));
  }
  return tree;
}

// One RTrees of `trees` trees drawn from `seed`, as leaf boxes.
std::vector<TreeBoxes> fit_part(const cv::Mat& samples, const cv::Mat& targets,
                                std::size_t dimensions, const ForestOptions& options,
                                std::size_t trees, std::uint64_t seed) {
  const int cols = static_cast<int>(dimensions);
  // Every input ordered and the response ordered: a regression forest.
  const cv::Mat variable_types(cols + 1, 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  const auto data = cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, targets, cv::noArray(),
                                              cv::noArray(), cv::noArray(), variable_types);

  auto forest = cv::ml::RTrees::create();
  forest->setMaxDepth(static_cast<int>(std::min<std::size_t>(options.max_depth, 25)));
  forest->setMinSampleCount(static_cast<int>(std::max<std::size_t>(options.min_node_points, 2)));
  forest->setRegressionAccuracy(0.0f);
  forest->setUseSurrogates(false);
  forest->setCVFolds(0);
  forest->setCalculateVarImportance(false);
  const std::size_t tried =
      options.split_dimensions == 0
          ? std::max(std::min<std::size_t>(dimensions, 3), (dimensions + 2) / 3)
          : std::min(options.split_dimensions, dimensions);
  forest->setActiveVarCount(static_cast<int>(tried));
  // A fixed number of trees: with an epsilon, RTrees would also compute out-of-bag errors.
  forest->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, static_cast<int>(trees), 0.0));
  // RTrees draws from this thread's cv::theRNG(): seed it for the fit, then put it back.
  cv::RNG& thread_rng = cv::theRNG();
  const std::uint64_t saved_state = thread_rng.state;
  thread_rng = cv::RNG(seed);
  bool trained = false;
  try {
    trained = forest->train(data);
  } catch (...) {
    thread_rng.state = saved_state;
    throw;
  }
  thread_rng.state = saved_state;
  if (!trained) throw std::runtime_error("OpenCV could not train the random forest");

  std::vector<TreeBoxes> boxes;
  boxes.reserve(forest->getRoots().size());
  for (const int root : forest->getRoots())
    boxes.push_back(boxes_of_tree(*forest, root, dimensions));
  return boxes;
}

}  // namespace

std::vector<TreeBoxes> fit_forest_boxes(std::span<const double> points, std::size_t dimensions,
                                        std::span<const double> responses,
                                        const ForestOptions& options) {
  if (dimensions == 0 || points.size() != responses.size() * dimensions) {
    throw std::invalid_argument("a forest needs one row of coordinates per response");
  }
  const std::size_t n = responses.size();
  if (n < 2) throw std::invalid_argument("a forest needs at least 2 points");
  if (options.trees == 0) throw std::invalid_argument("a forest needs at least one tree");

  const int rows = static_cast<int>(n);
  cv::Mat samples(rows, static_cast<int>(dimensions), CV_32F);
  cv::Mat targets(rows, 1, CV_32F);
  for (std::size_t r = 0; r < n; ++r) {
    auto* row = samples.ptr<float>(static_cast<int>(r));
    for (std::size_t c = 0; c < dimensions; ++c) {
      row[c] = static_cast<float>(points[r * dimensions + c]);
    }
    targets.at<float>(static_cast<int>(r)) = static_cast<float>(responses[r]);
  }
  // OpenCV grows its trees one after the other on one thread. The forest is grown in parts of
  // kTreesPerPart trees, each from a seed of its own (the first part's is options.seed), the
  // parts on threads of their own: the same forest whatever the number of cores, and the
  // importance step's 16 trees take half the time on two.
  const std::size_t parts = (options.trees + kTreesPerPart - 1) / kTreesPerPart;
  const auto grow = [&](std::size_t part) {
    const std::size_t trees = std::min(kTreesPerPart, options.trees - part * kTreesPerPart);
    return fit_part(samples, targets, dimensions, options, trees,
                    options.seed + part * 0x9E3779B97F4A7C15ull);
  };
  // The later parts on threads of their own, the first on this one meanwhile.
  std::vector<std::future<std::vector<TreeBoxes>>> later;
  for (std::size_t part = 1; part < parts; ++part)
    later.push_back(std::async(std::launch::async, grow, part));
  std::vector<TreeBoxes> forest = grow(0);
  forest.reserve(options.trees);
  for (auto& part : later)
    for (auto& tree : part.get()) forest.push_back(std::move(tree));
  return forest;
}

}  // namespace slamtune::analysis
