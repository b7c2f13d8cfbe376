#pragma once
// Rectification of a distorted, unrectified stereo pair (ASL sequences) with OpenCV: the
// rotations R1, R2 and projections P1, P2 of cv::stereoRectify for radial-tangential (and
// undistorted) lenses, of cv::fisheye::stereoRectify for equidistant ones; the pixel maps of
// initUndistortRectifyMap, computed once (on the first image) and shared by every frame of the
// sequence, so a pair costs two cv::remap calls.

#include <Eigen/Geometry>
#include <mutex>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/matx.hpp>

#include "dataset/asl_sensor.hpp"
#include "dataset/stereo_calibration.hpp"

namespace slamtune::dataset {

class StereoRectifier {
 public:
  // `alpha` in [0, 1] says how much of the images is kept: 0 only pixels both cameras see
  // (no black border), 1 every source pixel (cv::stereoRectify's alpha; cv::fisheye's balance for
  // equidistant lenses). Throws InputError naming the right camera's sensor.yaml when the
  // resolutions or lens models differ, or when the right camera is not beside the left one.
  StereoRectifier(const AslCameraSensor& left, const AslCameraSensor& right, double alpha);

  // The rectified pinhole rig stvo sees: shared intrinsics, baseline, image size.
  const StereoCalibration& calibration() const { return calibration_; }
  // The rotation of each camera into its rectified frame (x_rect = R x_cam) and the rectified
  // 3x4 projections, as ORB-SLAM2's settings carry them.
  const cv::Matx33d& left_rotation() const { return r1_; }
  const cv::Matx33d& right_rotation() const { return r2_; }
  const cv::Matx34d& left_projection() const { return p1_; }
  const cv::Matx34d& right_projection() const { return p2_; }
  // The rectified left camera in the body frame: T_BS of cam0 times the rectifying rotation.
  const Eigen::Isometry3d& body_from_rectified_left() const { return body_from_rectified_; }

  // Rectifies one pair of raw grey images (of the sensors' resolution) into `left`/`right`.
  void rectify(const cv::Mat& left_raw, const cv::Mat& right_raw, cv::Mat& left,
               cv::Mat& right) const;
  // Computes the maps now (rectify does on first use); for timing them apart.
  void prepare_maps() const;

 private:
  AslCameraSensor left_, right_;
  cv::Matx33d r1_, r2_;
  cv::Matx34d p1_, p2_;
  StereoCalibration calibration_;
  Eigen::Isometry3d body_from_rectified_ = Eigen::Isometry3d::Identity();
  mutable std::once_flag maps_once_;
  mutable cv::Mat left_map1_, left_map2_, right_map1_, right_map2_;
};

}  // namespace slamtune::dataset
