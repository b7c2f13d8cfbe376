#pragma once
// What a stereo sequence on disk is, without loading any image: where its frames are, which part
// of it is used, its calibration, timestamps and ground truth. Targets and studies pass this
// around; only the SLAM itself (vo/) decodes images, through stereo_images.hpp.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dataset/frame_range.hpp"
#include "dataset/stereo_calibration.hpp"

namespace slamtune::dataset {

enum class SequenceLayout {
  kitti_odometry,  // image_0/%06d.png, image_1/%06d.png, times.txt, calib.txt
  kitti_raw,  // image_00/data/%010d.png, image_01/data/..., timestamps.txt, calib_cam_to_cam.txt
};
std::string to_string(SequenceLayout layout);

struct StereoSequence {
  std::filesystem::path path;  // the sequence folder as given
  SequenceLayout layout = SequenceLayout::kitti_odometry;
  StereoCalibration calibration;  // width/height filled from the first image
  std::size_t total_frames = 0;   // frames on disk
  FrameRange range;               // frames used (file index = range.begin + i)
  // Per used frame i (size range.size()): image files and time in seconds (KITTI odometry:
  // times.txt; KITTI raw: date-times converted to seconds after the first frame on disk).
  std::vector<std::filesystem::path> left_images;
  std::vector<std::filesystem::path> right_images;
  std::vector<double> times;
  // Ground truth of the whole sequence on disk (KITTI pose format, one line per file index):
  // poses.txt beside the images, or ../poses/NN.txt (KITTI odometry's dataset/poses/NN.txt).
  std::optional<std::filesystem::path> ground_truth;
  std::filesystem::path calibration_file;

  std::size_t frame_count() const { return range.size(); }
  // The index of used frame i in the files on disk (and in the ground-truth file).
  std::size_t file_index(std::size_t i) const { return range.begin + i; }
};

// Recognises the layout, counts and checks the image files (left/right counts must match and be
// numbered without gaps), reads calibration and timestamps, and finds ground truth. Throws
// InputError naming the offending file for anything missing or malformed.
StereoSequence open_stereo_sequence(const std::filesystem::path& folder,
                                    const FrameRangeSpec& range = {});

// Width and height from a PNG header (no decoding); throws InputError naming the file.
std::pair<int, int> png_size(const std::filesystem::path& file);

}  // namespace slamtune::dataset
