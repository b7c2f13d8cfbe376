#pragma once
// ASL sequences (EuRoC MAV, TUM-VI, and what `slamtune dataset from-bag` writes):
//   [DIR/]mav0/cam0/sensor.yaml  data.csv  data/<stamp>.png     left camera
//   [DIR/]mav0/cam1/...                                          right camera
//   [DIR/]mav0/state_groundtruth_estimate0/data.csv (EuRoC) or mav0/mocap0/data.csv (TUM-VI):
//       the body (IMU) frame's poses, ~200 Hz, EuRoC CSV
// The two cameras' images are paired by equal stamps; a stamp only one camera has is left out
// and reported. The images are distorted and unrectified: the sequence carries a rectifier
// whose maps the image loader applies, and the rectified pinhole calibration.

#include <filesystem>

#include "dataset/stereo_sequence.hpp"

namespace slamtune::dataset {

// True when `folder` holds mav0/ or is a mav0 folder itself (holds cam0/ and cam1/ beside
// ASL descriptors).
bool is_asl_folder(const std::filesystem::path& folder);
// The mav0 folder of an ASL sequence folder.
std::filesystem::path asl_root(const std::filesystem::path& folder);

// Throws InputError naming the file and line for anything missing or malformed (see
// asl_sensor.hpp and asl_stamps.hpp), for a missing image, or an image of another size than
// its sensor.yaml says.
StereoSequence open_asl_sequence(const std::filesystem::path& folder,
                                 const FrameRangeSpec& range = {},
                                 const SequenceOptions& options = {});

}  // namespace slamtune::dataset
