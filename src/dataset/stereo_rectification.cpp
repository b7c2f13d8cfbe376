#include "dataset/stereo_rectification.hpp"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/input_error.hpp"

namespace slamtune::dataset {
namespace {

cv::Matx33d camera_matrix(const CameraLens& lens) {
  return {lens.fx, 0.0, lens.cx, 0.0, lens.fy, lens.cy, 0.0, 0.0, 1.0};
}

cv::Mat coefficients(const CameraLens& lens) {
  cv::Mat d(1, 4, CV_64F);
  for (int i = 0; i < 4; ++i) d.at<double>(0, i) = lens.coefficients[static_cast<std::size_t>(i)];
  return d;
}

}  // namespace

StereoRectifier::StereoRectifier(const AslCameraSensor& left, const AslCameraSensor& right,
                                 double alpha)
    : left_(left), right_(right) {
  if (!(alpha >= 0.0 && alpha <= 1.0))
    throw InputError("--rectify-alpha", 0,
                     fmt::format("{} is not in [0, 1]: 0 keeps only pixels both cameras see, 1 "
                                 "keeps every pixel",
                                 alpha));
  if (left.width != right.width || left.height != right.height)
    throw InputError(
        right.file.string(), right.resolution_line,
        fmt::format("the right camera is {}x{}, the left one ({}) {}x{}: a stereo "
                    "pair needs equal resolutions",
                    right.width, right.height, left.file.string(), left.width, left.height));
  const bool fisheye = left.lens.model == DistortionModel::equidistant;
  if (fisheye != (right.lens.model == DistortionModel::equidistant))
    throw InputError(right.file.string(), 0,
                     fmt::format("the right camera's distortion model is {}, the left one's {}: "
                                 "both must be equidistant or neither",
                                 to_string(right.lens.model), to_string(left.lens.model)));
  // x_right = R x_left + T: the left camera's frame seen from the right one.
  const Eigen::Isometry3d right_from_left =
      right.body_from_sensor.inverse() * left.body_from_sensor;
  cv::Matx33d rotation;
  cv::Vec3d translation;
  for (int r = 0; r < 3; ++r) {
    translation[r] = right_from_left.translation()[r];
    for (int c = 0; c < 3; ++c) rotation(r, c) = right_from_left.linear()(r, c);
  }
  const cv::Size size(left.width, left.height);
  const auto k1 = camera_matrix(left.lens), k2 = camera_matrix(right.lens);
  const cv::Mat d1 = coefficients(left.lens), d2 = coefficients(right.lens);
  cv::Mat r1, r2, p1, p2, q;
  if (fisheye) {
    cv::fisheye::stereoRectify(k1, d1, k2, d2, size, rotation, translation, r1, r2, p1, p2, q,
                               cv::CALIB_ZERO_DISPARITY, size, alpha);
  } else {
    cv::stereoRectify(k1, d1, k2, d2, size, rotation, translation, r1, r2, p1, p2, q,
                      cv::CALIB_ZERO_DISPARITY, alpha, size);
  }
  r1.convertTo(r1_, CV_64F);
  r2.convertTo(r2_, CV_64F);
  p1.convertTo(p1_, CV_64F);
  p2.convertTo(p2_, CV_64F);
  if (std::abs(p2_(1, 3)) > 1e-9 * std::abs(p2_(0, 0)) || !(p2_(0, 3) < 0.0))
    throw InputError(right.file.string(), 0,
                     "the right camera is not to the right of the left one (T_BS of cam0 and "
                     "cam1): cam0 must be the left camera of a horizontal stereo pair");

  calibration_.fx = p1_(0, 0);
  calibration_.fy = p1_(1, 1);
  calibration_.cx = p1_(0, 2);
  calibration_.cy = p1_(1, 2);
  calibration_.baseline = -p2_(0, 3) / p2_(0, 0);
  calibration_.width = left.width;
  calibration_.height = left.height;
  validate_calibration(calibration_, right.file);

  // p_cam0 = R1^T p_rect: the rectified left camera is cam0 turned by R1.
  Eigen::Isometry3d sensor_from_rectified = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) sensor_from_rectified.linear()(r, c) = r1_(c, r);
  body_from_rectified_ = left.body_from_sensor * sensor_from_rectified;
}

void StereoRectifier::prepare_maps() const {
  std::call_once(maps_once_, [this] {
    const cv::Size size(left_.width, left_.height);
    const bool fisheye = left_.lens.model == DistortionModel::equidistant;
    const auto make = [&](const AslCameraSensor& sensor, const cv::Matx33d& rotation,
                          const cv::Matx34d& projection, cv::Mat& map1, cv::Mat& map2) {
      const cv::Matx33d new_camera = projection.get_minor<3, 3>(0, 0);
      // Fixed-point maps: cv::remap's fastest bilinear path.
      if (fisheye)
        cv::fisheye::initUndistortRectifyMap(camera_matrix(sensor.lens), coefficients(sensor.lens),
                                             rotation, new_camera, size, CV_16SC2, map1, map2);
      else
        cv::initUndistortRectifyMap(camera_matrix(sensor.lens), coefficients(sensor.lens), rotation,
                                    new_camera, size, CV_16SC2, map1, map2);
    };
    make(left_, r1_, p1_, left_map1_, left_map2_);
    make(right_, r2_, p2_, right_map1_, right_map2_);
  });
}

void StereoRectifier::rectify(const cv::Mat& left_raw, const cv::Mat& right_raw, cv::Mat& left,
                              cv::Mat& right) const {
  prepare_maps();
  cv::remap(left_raw, left, left_map1_, left_map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right_raw, right, right_map1_, right_map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

}  // namespace slamtune::dataset
