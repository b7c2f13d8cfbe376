#pragma once
// ORB-SLAM2's stereo_euroc on an ASL sequence:
//   stereo_euroc VOCABULARY SETTINGS LEFT_FOLDER RIGHT_FOLDER TIMES_FILE
// It reads LEFT_FOLDER/<stamp>.png for every nanosecond stamp of TIMES_FILE, rectifies each pair
// itself with cv::initUndistortRectifyMap from the settings' LEFT./RIGHT. K, D, R, P matrices,
// and tracks with Camera.fx/fy/cx/cy and Camera.bf, which must be the rectified projection's.
// Its CameraTrajectory.txt holds poses of the rectified left camera (TUM, seconds); the target
// moves them into the body frame (SequenceRef::body_from_camera) before they are scored.

#include <filesystem>
#include <string>

#include "dataset/stereo_rectification.hpp"
#include "dataset/stereo_sequence.hpp"

namespace slamtune::target {

// The settings text: `patched_template` (the user's EuRoC.yaml with the run's parameters) with
// its calibration keys (Camera.fx ... Camera.bf, Camera.width/height/fps, Camera.k1 ... p2,
// LEFT.* and RIGHT.*) replaced by those of `sequence`'s sensor.yaml and rectification. Throws
// InputError naming the sensor.yaml when the lenses are equidistant (stereo_euroc rectifies with
// the radial-tangential model only).
std::string orbslam2_euroc_settings(const std::string& patched_template,
                                    const dataset::StereoSequence& sequence);

struct EurocView {
  std::filesystem::path left;  // folder of <stamp>.png (symlinks to the sequence's images)
  std::filesystem::path right;
  std::filesystem::path times;  // one nanosecond stamp per line, the used frames only
};
// Writes the view of `sequence`'s used frames under `workdir`/sequence: no image is copied.
EurocView make_euroc_view(const dataset::StereoSequence& sequence,
                          const std::filesystem::path& workdir);

}  // namespace slamtune::target
