#include "synth/stereo_rig.hpp"

#include "core/input_error.hpp"

namespace slamtune::synth {

StereoRig kitti_rig() {
  StereoRig rig;
  rig.width = 1241;
  rig.height = 376;
  rig.fx = 718.856;
  rig.fy = 718.856;
  rig.cx = 607.1928;
  rig.cy = 185.2157;
  rig.baseline = 0.537;
  return rig;
}

StereoRig small_rig() {
  // Scale the KITTI image by 640/1241 and keep the principal point at the same relative place;
  // the height is cropped to 192 (a multiple of 32, convenient for pyramids).
  const StereoRig kitti = kitti_rig();
  const double scale = 640.0 / 1241.0;
  StereoRig rig;
  rig.width = 640;
  rig.height = 192;
  rig.fx = kitti.fx * scale;
  rig.fy = kitti.fy * scale;
  rig.cx = (kitti.cx + 0.5) * scale - 0.5;
  rig.cy = (kitti.cy + 0.5) * scale - 0.5 - 0.5 * (kitti.height * scale - rig.height);
  rig.baseline = kitti.baseline;
  return rig;
}

StereoRig rig_from_preset(const std::string& preset) {
  if (preset == "kitti") return kitti_rig();
  if (preset == "small") return small_rig();
  throw InputError("--preset", 0, "unknown preset '" + preset + "': use kitti or small");
}

}  // namespace slamtune::synth
