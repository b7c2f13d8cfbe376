#pragma once
// The rectified stereo rig a sequence is rendered with: one pinhole model shared by both
// cameras, the right camera displaced by `baseline` along the left camera's x axis (KITTI's
// camera 0 / camera 1). A point at depth Z therefore has disparity fx * baseline / Z exactly.

#include <string>

namespace slamtune::synth {

struct StereoRig {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;  // pixel centres sit at integer coordinates (KITTI / OpenCV convention)
  double cy = 0.0;
  double baseline = 0.0;  // metres, right camera at +baseline along x

  double disparity_at_depth(double depth) const { return fx * baseline / depth; }
};

// KITTI odometry geometry (sequences 00-02): 1241x376, fx = fy = 718.856, baseline 0.537 m.
StereoRig kitti_rig();
// About half the KITTI size (640x192) with the intrinsics scaled accordingly, for fast tests.
StereoRig small_rig();
// "kitti" or "small"; anything else throws InputError naming the option.
StereoRig rig_from_preset(const std::string& preset);

}  // namespace slamtune::synth
