#pragma once
// Scale-pyramid ORB: FAST corners bucketed on a grid per level (iniThFAST first, minThFAST in
// cells that have no corner above it, as ORB-SLAM2 does), spread over the cells by rank so every
// textured region keeps its best corners, oriented by the intensity centroid, described by a
// rotated BRIEF pattern of 256 pairs on a blurred image.

#include <opencv2/core/mat.hpp>
#include <vector>

#include "vo/features.hpp"

namespace slamtune::vo {

struct OrbOptions {
  int n_features = 2000;
  double scale_factor = 1.2;
  int n_levels = 8;
  int ini_th_fast = 20;
  int min_th_fast = 7;
  int cell_size = 32;
  int edge_threshold = 19;
  double blur_sigma = 2.0;
};

struct ExtractedFeatures {
  std::vector<KeyPoint> keypoints;
  std::vector<Descriptor> descriptors;
  std::vector<cv::Mat> pyramid;  // level 0 = the input image
};

class OrbExtractor {
 public:
  explicit OrbExtractor(const OrbOptions& options);

  ExtractedFeatures extract(const cv::Mat& image) const;

  // Pyramid only.
  std::vector<cv::Mat> build_pyramid(const cv::Mat& image) const;

  const std::vector<double>& scales() const { return scales_; }
  const OrbOptions& options() const { return options_; }

  // Corners of one level image after grid bucketing (level coordinates, octave set); exposed for
  // tests of the threshold fallback.
  std::vector<KeyPoint> detect_level(const cv::Mat& level_image, int level, int wanted) const;

 private:
  OrbOptions options_;
  std::vector<double> scales_;
  std::vector<int> features_per_level_;
  std::vector<int> circle_extent_;  // half-width of the orientation disc per row offset
  std::vector<std::array<signed char, 4>> pattern_;  // 256 point pairs (x1, y1, x2, y2)
  // The pattern rotated to each of kAngleBins orientations (rounded pixel offsets), so that a
  // descriptor costs 512 table look-ups instead of 512 rotations.
  static constexpr int kAngleBins = 72;  // 5 degrees
  std::vector<std::array<std::array<signed char, 4>, 256>> rotated_;
};

// Number of pyramid levels and features per level as ORB-SLAM2 distributes them (a geometric
// series with ratio 1/scale); exposed for tests.
std::vector<int> features_per_level(int n_features, double scale_factor, int n_levels);

}  // namespace slamtune::vo
