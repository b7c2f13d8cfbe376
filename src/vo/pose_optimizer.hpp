#pragma once
// Pose-only optimisation of a frame against its matched map points (points fixed), with a robust
// kernel, in rounds: after each round observations over the chi-square gate become outliers and
// are left out of the next round (ORB-SLAM2's PoseOptimization, solved with Ceres).

#include "vo/frame.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct PoseOptimizerOptions {
  int rounds = 4;
  int iterations = 10;
  double chi2_mono = 5.991;
  double chi2_stereo = 7.815;
  std::string robust_kernel = "huber";
  int threads = 1;
};

// Refines frame.Tcw from frame.points (non-null), sets frame.outlier; returns the inlier count.
int optimize_pose(Frame& frame, const StereoCamera& camera, const PoseOptimizerOptions& options);

}  // namespace slamtune::vo
