#pragma once
// One stereo frame as tracking sees it: keypoints with descriptors and stereo measurements, the
// map points they are matched to, and the estimated pose (world -> camera).

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "vo/features.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct MapPoint;

// Keypoint indices bucketed by image cell, for radius searches around a projection.
class FeatureGrid {
 public:
  void build(const std::vector<KeyPoint>& keypoints, int width, int height);
  // Indices of keypoints within `radius` (square window) of (x, y) found at octaves
  // [min_level, max_level] (max_level < 0: no upper bound).
  std::vector<std::size_t> in_area(const std::vector<KeyPoint>& keypoints, double x, double y,
                                   double radius, int min_level, int max_level) const;

 private:
  static constexpr int kCell = 16;
  int cols_ = 0, rows_ = 0;
  std::vector<std::vector<std::size_t>> cells_;
};

struct Frame {
  std::uint64_t id = 0;
  double time = 0.0;
  std::vector<KeyPoint> keypoints;
  std::vector<Descriptor> descriptors;
  std::vector<float> right_u;                     // < 0: no stereo match
  std::vector<float> depth;                       // < 0: no stereo match
  std::vector<std::shared_ptr<MapPoint>> points;  // matched map point per keypoint (or null)
  std::vector<bool> outlier;
  Eigen::Isometry3d Tcw = Eigen::Isometry3d::Identity();
  FeatureGrid grid;
  std::shared_ptr<const std::vector<double>> scales;  // per pyramid level

  std::size_t size() const { return keypoints.size(); }
  double scale(std::size_t i) const {
    return (*scales)[static_cast<std::size_t>(keypoints[i].octave)];
  }
  bool has_stereo(std::size_t i) const { return depth[i] > 0.0f; }
  Eigen::Vector3d camera_center() const { return Tcw.inverse().translation(); }
  // The keypoint's stereo point in world coordinates (has_stereo(i) must hold).
  Eigen::Vector3d unproject_world(std::size_t i, const StereoCamera& camera) const;
  // Matched, non-outlier map points.
  int tracked_points() const;
};

}  // namespace slamtune::vo
