#pragma once
// Camera pose from 3D-2D correspondences by RANSAC: minimal 4-point hypotheses (AP3P from
// OpenCV), scored by inliers under a reprojection threshold scaled by each keypoint's level.
// Samples are drawn from the caller's seeded engine, so a seed reproduces the result.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/random.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct Correspondence {
  Eigen::Vector3d world;
  Eigen::Vector2d pixel;
  double scale = 1.0;  // level scale of the keypoint
};

struct PnpOptions {
  int max_iterations = 100;
  double threshold = 3.0;  // px at level 0
  double confidence = 0.99;
  int min_inliers = 15;
};

struct PnpResult {
  Eigen::Isometry3d Tcw = Eigen::Isometry3d::Identity();
  std::vector<bool> inliers;
  int inlier_count = 0;
};

std::optional<PnpResult> pnp_ransac(const std::vector<Correspondence>& correspondences,
                                    const StereoCamera& camera, const PnpOptions& options,
                                    Rng& rng);

}  // namespace slamtune::vo
