#pragma once
// The geometry of a rectified stereo rig: both cameras share intrinsics and image rows, the right
// camera sits `baseline` metres along the left camera's +x axis.

#include <filesystem>

namespace slamtune::dataset {

struct StereoCalibration {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double baseline = 0.0;  // metres, > 0
  int width = 0;          // pixels (0 when not known from the calibration file)
  int height = 0;

  // fx * baseline: disparity (px) times depth (m).
  double bf() const { return fx * baseline; }
};

// KITTI odometry `calib.txt`: lines "P0: 12 numbers" ... ; uses P0 (intrinsics) and P1
// (baseline = -P1[0][3] / fx). Throws InputError naming the file and line on anything unusable.
StereoCalibration read_kitti_odometry_calibration(const std::filesystem::path& file);

// KITTI raw `calib_cam_to_cam.txt`: uses P_rect_00, P_rect_01 and S_rect_00 (image size).
StereoCalibration read_kitti_raw_calibration(const std::filesystem::path& file);

// Checks the values a rectified stereo pipeline needs (positive focal lengths and baseline,
// principal point inside the image when the size is known); throws InputError naming `source`.
void validate_calibration(const StereoCalibration& calibration,
                          const std::filesystem::path& source);

}  // namespace slamtune::dataset
