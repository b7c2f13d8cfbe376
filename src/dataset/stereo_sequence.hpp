#pragma once
// What a stereo sequence on disk is, without loading any image: where its frames are, which part
// of it is used, its calibration, timestamps and ground truth. Targets and studies pass this
// around; only the SLAM itself (vo/) decodes images, through stereo_images.hpp.

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dataset/frame_range.hpp"
#include "dataset/stereo_calibration.hpp"

namespace slamtune::dataset {

enum class SequenceLayout {
  kitti_odometry,  // image_0/%06d.png, image_1/%06d.png, times.txt, calib.txt
  kitti_raw,  // image_00/data/%010d.png, image_01/data/..., timestamps.txt, calib_cam_to_cam.txt
  asl,  // mav0/cam0/{sensor.yaml,data.csv,data/}, mav0/cam1/..., ground truth in the body frame
};
std::string to_string(SequenceLayout layout);

class StereoRectifier;

// How a sequence is opened (only ASL sequences use these).
struct SequenceOptions {
  // How much of a distorted image rectification keeps: 0 only pixels both cameras see, 1 all.
  double rectify_alpha = 0.0;
};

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
  // How it was opened: a program that opens it again (stvo run by a target, ORB-SLAM2's
  // settings) must use the same options, or its rectification is another one.
  SequenceOptions options;

  // ASL only. Per used frame, the stamp in nanoseconds as data.csv has it (times holds the same
  // in seconds, which a double cannot hold to the nanosecond).
  std::vector<std::int64_t> stamps_ns;
  // The ground truth is a stamped trajectory (EuRoC CSV, 200 Hz, body frame) associated with the
  // frames by time, not a pose per frame.
  bool ground_truth_stamped = false;
  // The rectified left camera in the body frame (T_BS times the rectifying rotation): camera
  // poses are moved by it before they are compared with a body-frame ground truth.
  std::optional<Eigen::Isometry3d> body_from_camera;
  // Rectification maps of the distorted raw images, shared by every frame (null: the images on
  // disk are rectified already).
  std::shared_ptr<const StereoRectifier> rectifier;
  // Stamps that only one camera has an image for: left out of the pairs, and reported.
  std::vector<std::int64_t> left_only_stamps;
  std::vector<std::int64_t> right_only_stamps;

  std::size_t frame_count() const { return range.size(); }
  // The index of used frame i in the files on disk (and in the ground-truth file).
  std::size_t file_index(std::size_t i) const { return range.begin + i; }
};

// Recognises the layout, counts and checks the image files (left/right counts must match and be
// numbered without gaps), reads calibration and timestamps, and finds ground truth. Throws
// InputError naming the offending file for anything missing or malformed.
// An ASL folder (one holding mav0/, or mav0/ itself) is read by open_asl_sequence
// (asl_sequence.hpp).
StereoSequence open_stereo_sequence(const std::filesystem::path& folder,
                                    const FrameRangeSpec& range = {},
                                    const SequenceOptions& options = {});

// Width and height from a PNG header (no decoding); throws InputError naming the file.
std::pair<int, int> png_size(const std::filesystem::path& file);

}  // namespace slamtune::dataset
