#pragma once
// Local bundle adjustment: the newest keyframe and its best covisible keyframes, with every point
// they see, are optimised together (Ceres, robust kernel); keyframes outside the window that see
// those points hold the gauge fixed. Observations still over the chi-square gate after the first
// pass are removed from the map, the rest refined without the kernel (as ORB-SLAM2 does).

#include <string>

#include "vo/map.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct LocalBAOptions {
  int window = 6;
  int iterations = 5;
  int refine_iterations = 5;
  double function_tolerance = 1e-6;  // relative cost decrease at which Ceres stops early
  double chi2_mono = 5.991;
  double chi2_stereo = 7.815;
  std::string robust_kernel = "huber";
  double scale_factor = 1.2;
  int n_levels = 8;
  int threads = 1;
};

struct LocalBAReport {
  int keyframes = 0, fixed_keyframes = 0, points = 0, observations = 0;
  int removed_observations = 0;
  int iterations = 0;                        // Levenberg-Marquardt iterations of both passes
  double rms_before = 0.0, rms_after = 0.0;  // whitened reprojection error over all observations
};

LocalBAReport local_bundle_adjustment(Map& map, KeyFrame& newest, const StereoCamera& camera,
                                      const LocalBAOptions& options);

}  // namespace slamtune::vo
