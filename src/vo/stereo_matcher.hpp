#pragma once
// Left-right matching on a rectified pair (the method of ORB-SLAM2's stereo frames): a left
// keypoint's candidates are right keypoints on the same rows within the disparity range and at
// an adjacent pyramid level; the best descriptor match is refined by SAD block matching along the
// row at the keypoint's level and a parabola through the three best offsets (sub-pixel), then
// matches with an SAD far above the median are dropped.

#include <opencv2/core/mat.hpp>
#include <vector>

#include "vo/features.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct StereoOptions {
  double min_depth = 0.5;
  double min_disparity = 0.5;
  double row_tolerance = 2.0;
  int th_orb = 75;
  int sad_window = 5;
  int sad_search = 5;
  double sad_outlier_factor = 2.1;
};

struct StereoMeasurements {
  std::vector<float> right_u;  // per left keypoint; < 0 when unmatched
  std::vector<float> depth;    // per left keypoint; < 0 when unmatched
  int matched = 0;
};

StereoMeasurements match_stereo(
    const std::vector<KeyPoint>& left, const std::vector<Descriptor>& left_descriptors,
    const std::vector<cv::Mat>& left_pyramid, const std::vector<KeyPoint>& right,
    const std::vector<Descriptor>& right_descriptors, const std::vector<cv::Mat>& right_pyramid,
    const std::vector<double>& scales, const StereoCamera& camera, const StereoOptions& options);

}  // namespace slamtune::vo
