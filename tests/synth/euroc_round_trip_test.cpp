// synth's EuRoC layout through the ASL loader: for each lens model, the sequence synth writes is
// opened and rectified, and a known 3D point, rendered through the lens exactly as synth renders
// its street, lands in the rectified images within 0.3 px of its pinhole projection (left and
// right, so also on the same row).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>

#include "core/input_error.hpp"
#include "dataset/asl_sensor.hpp"
#include "dataset/asl_sequence.hpp"
#include "dataset/asl_stamps.hpp"
#include "dataset/stereo_images.hpp"
#include "dataset/stereo_rectification.hpp"
#include "synth/euroc_sequence.hpp"
#include "synth/lens_render.hpp"
#include "temp_folder.hpp"
#include "traj/trajectory_io.hpp"

using namespace slamtune;
using namespace slamtune::synth;
using slamtune::synth::testing::TempFolder;

namespace {

SynthOptions euroc_options(dataset::DistortionModel model, int frames) {
  SynthOptions o;
  o.layout = SynthLayout::euroc;
  o.camera_model = model;
  o.preset = "small";
  o.frames = frames;
  o.trajectory = TrajectoryKind::straight;
  o.edge_samples = 1;
  o.noise_sigma = 0.0;
  return o;
}

// A bright Gaussian dot at the pinhole projection of `point` in the wide image, taken through
// the lens, as an 8-bit image of the camera's size.
cv::Mat dot_through_lens(const dataset::CameraLens& lens, int width, int height,
                         const Eigen::Vector3d& point) {
  const LensResampler resampler(lens, width, height);
  const StereoRig& wide = resampler.pinhole();
  const double u = wide.fx * point.x() / point.z() + wide.cx;
  const double v = wide.fy * point.y() / point.z() + wide.cy;
  std::vector<float> radiance(static_cast<std::size_t>(wide.width) * wide.height, 0.0f);
  constexpr double kSigma = 3.0;  // wide pixels: 1.5 output pixels
  for (int y = 0; y < wide.height; ++y)
    for (int x = 0; x < wide.width; ++x) {
      const double d2 = (x - u) * (x - u) + (y - v) * (y - v);
      if (d2 < 100.0 * kSigma * kSigma)
        radiance[static_cast<std::size_t>(y) * wide.width + x] =
            static_cast<float>(250.0 * std::exp(-0.5 * d2 / (kSigma * kSigma)));
    }
  std::vector<float> out;
  resampler.resample(radiance, out);
  cv::Mat image(height, width, CV_8UC1);
  for (int i = 0; i < width * height; ++i)
    image.data[i] = static_cast<std::uint8_t>(
        std::lround(std::clamp(out[static_cast<std::size_t>(i)], 0.0f, 255.0f)));
  return image;
}

// Intensity-weighted centre of the dot within 8 px of `guess`.
Eigen::Vector2d centroid(const cv::Mat& image, const Eigen::Vector2d& guess) {
  double sum = 0.0, sx = 0.0, sy = 0.0;
  for (int y = static_cast<int>(guess.y()) - 8; y <= static_cast<int>(guess.y()) + 8; ++y)
    for (int x = static_cast<int>(guess.x()) - 8; x <= static_cast<int>(guess.x()) + 8; ++x) {
      if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) continue;
      const double w = image.at<std::uint8_t>(y, x);
      sum += w;
      sx += w * x;
      sy += w * y;
    }
  return sum > 0.0 ? Eigen::Vector2d(sx / sum, sy / sum) : Eigen::Vector2d(-1e9, -1e9);
}

Eigen::Vector2d project(const cv::Matx34d& p, const Eigen::Vector3d& x) {
  const cv::Vec4d h(x.x(), x.y(), x.z(), 1.0);
  const cv::Vec3d q = p * h;
  return {q[0] / q[2], q[1] / q[2]};
}

Eigen::Vector3d rotate(const cv::Matx33d& r, const Eigen::Vector3d& x) {
  const cv::Vec3d q = r * cv::Vec3d(x.x(), x.y(), x.z());
  return {q[0], q[1], q[2]};
}

class EurocRoundTrip : public ::testing::TestWithParam<dataset::DistortionModel> {};

}  // namespace

TEST_P(EurocRoundTrip, AKnownPointLandsOnItsPinholeProjectionAfterRectification) {
  const auto model = GetParam();
  const TempFolder dir("euroc-" + dataset::to_string(model));
  generate_sequence(euroc_options(model, 2), dir.path());
  const auto sequence = dataset::open_stereo_sequence(dir.path());
  ASSERT_EQ(sequence.layout, dataset::SequenceLayout::asl);
  ASSERT_EQ(sequence.frame_count(), 2u);
  ASSERT_TRUE(sequence.rectifier);
  const auto& rectifier = *sequence.rectifier;
  // The written sensor.yaml files are the rig synth rendered with.
  const EurocRig rig = euroc_rig("small", model);
  const Eigen::Isometry3d right_from_left =
      rig.right.body_from_sensor.inverse() * rig.left.body_from_sensor;

  // The street's rectified images: alpha 0 leaves no black corner.
  const auto images = dataset::load_stereo_images(sequence, 1);
  for (const cv::Mat* image : {&images.left, &images.right}) {
    EXPECT_GT(image->at<std::uint8_t>(0, 0), 0);
    EXPECT_GT(image->at<std::uint8_t>(image->rows - 1, image->cols - 1), 0);
  }

  double worst = 0.0;
  for (const Eigen::Vector3d& point :
       {Eigen::Vector3d(0.0, 0.0, 10.0), Eigen::Vector3d(-3.5, -2.0, 9.0),
        Eigen::Vector3d(3.0, 2.2, 8.0), Eigen::Vector3d(-3.0, 2.0, 8.5),
        Eigen::Vector3d(3.2, -2.1, 9.5)}) {
    const Eigen::Vector3d in_right = right_from_left * point;
    const cv::Mat left = dot_through_lens(rig.left.lens, rig.left.width, rig.left.height, point);
    const cv::Mat right =
        dot_through_lens(rig.right.lens, rig.right.width, rig.right.height, in_right);
    cv::Mat left_rect, right_rect;
    rectifier.rectify(left, right, left_rect, right_rect);
    // Where a pinhole camera with the rectified intrinsics sees the point.
    const Eigen::Vector3d rectified = rotate(rectifier.left_rotation(), point);
    const Eigen::Vector2d expect_left = project(rectifier.left_projection(), rectified);
    const Eigen::Vector2d expect_right = project(rectifier.right_projection(), rectified);
    ASSERT_GT(expect_left.x(), 8);
    ASSERT_LT(expect_left.x(), left.cols - 8);
    const double el = (centroid(left_rect, expect_left) - expect_left).norm();
    const double er = (centroid(right_rect, expect_right) - expect_right).norm();
    EXPECT_LT(el, 0.3) << "left, point " << point.transpose();
    EXPECT_LT(er, 0.3) << "right, point " << point.transpose();
    worst = std::max({worst, el, er});
    // The same row in both rectified images, the disparity of the point's depth.
    EXPECT_NEAR(expect_left.y(), expect_right.y(), 1e-9);
    EXPECT_NEAR(expect_left.x() - expect_right.x(), sequence.calibration.bf() / rectified.z(),
                1e-6);
  }
  RecordProperty("worst_px", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(LensModels, EurocRoundTrip,
                         ::testing::Values(dataset::DistortionModel::none,
                                           dataset::DistortionModel::radial_tangential,
                                           dataset::DistortionModel::equidistant),
                         [](const ::testing::TestParamInfo<dataset::DistortionModel>& param_info) {
                           return param_info.param == dataset::DistortionModel::none
                                      ? std::string("pinhole")
                                  : param_info.param == dataset::DistortionModel::equidistant
                                      ? std::string("equidistant")
                                      : std::string("radtan");
                         });

TEST(EurocLayout, WritesNanosecondStampsTwentyHertzFramesAndBodyGroundTruthAt200Hz) {
  const TempFolder dir("euroc-files");
  generate_sequence(euroc_options(dataset::DistortionModel::radial_tangential, 3), dir.path());
  const auto mav0 = dir.path() / "mav0";
  const auto left = dataset::read_asl_image_list(mav0 / "cam0" / "data.csv");
  ASSERT_EQ(left.size(), 3u);
  EXPECT_EQ(left[0].stamp_ns, kEurocFirstStamp);
  EXPECT_EQ(left[1].stamp_ns - left[0].stamp_ns, 50'000'000);
  const auto truth = traj::read_trajectory(mav0 / "state_groundtruth_estimate0" / "data.csv");
  ASSERT_EQ(truth.size(), 21u);  // 200 Hz over 0.1 s
  EXPECT_NEAR(truth.stamps[1] - truth.stamps[0], 0.005, 1e-6);
  // Non-identity T_BS: the camera is not at the body's origin.
  const auto sensor = dataset::read_asl_camera_sensor(mav0 / "cam0" / "sensor.yaml");
  EXPECT_GT(sensor.body_from_sensor.translation().norm(), 0.3);
  EXPECT_EQ(sensor.lens.model, dataset::DistortionModel::radial_tangential);
  EXPECT_DOUBLE_EQ(sensor.rate_hz, 20.0);
}

TEST(EurocLayout, RefusesAKittiPresetAndTooShortALoop) {
  auto options = euroc_options(dataset::DistortionModel::none, 100);
  options.preset = "kitti";
  const TempFolder dir("euroc-bad");
  EXPECT_THROW(generate_sequence(options, dir.path()), InputError);
  options.preset = "small";
  options.trajectory = TrajectoryKind::loop;
  EXPECT_THROW(generate_sequence(options, dir.path()), InputError);
  EXPECT_THROW(camera_model_from_string("fisheye62"), InputError);
}
