#pragma once
// The lens models of the ASL (EuRoC MAV / TUM-VI) camera descriptors, in OpenCV's conventions:
// a pinhole projection after a distortion of the normalised image coordinates (x, y) = (X/Z, Y/Z).
// - radial-tangential (EuRoC, OpenCV's default model): k1, k2 radial, p1, p2 tangential;
// - equidistant (TUM-VI, Kannala-Brandt as cv::fisheye): theta_d = theta (1 + k1 theta^2 + k2
//   theta^4 + k3 theta^6 + k4 theta^8), theta the angle of the ray from the optical axis;
// - none: an ideal pinhole.
// The forward model is what OpenCV's rectification inverts; the inverse (a Newton solve) is what
// the synthetic renderer casts its rays with, so a rendered image truly goes through the lens.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace slamtune::dataset {

enum class DistortionModel { none, radial_tangential, equidistant };

// "none", "radial-tangential" (also "radtan") or "equidistant" (also "fisheye"); nullopt otherwise.
std::optional<DistortionModel> parse_distortion_model(std::string_view text);
// The name sensor.yaml uses: "none", "radial-tangential", "equidistant".
std::string to_string(DistortionModel model);

struct CameraLens {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  DistortionModel model = DistortionModel::none;
  std::array<double, 4> coefficients{};  // k1 k2 p1 p2 (radtan) or k1 k2 k3 k4 (equidistant)

  // Pixel of a point in the camera frame (Z > 0).
  Eigen::Vector2d project(const Eigen::Vector3d& point) const;
  // Distorted normalised coordinates of the undistorted ones (x, y) = (X/Z, Y/Z).
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted) const;
  // The undistorted normalised coordinates (X/Z, Y/Z) of the ray seen at `pixel`; nullopt when
  // the model cannot be inverted there (the ray would be 90 degrees or more off the axis, or the
  // Newton solve does not converge to 1e-10).
  std::optional<Eigen::Vector2d> unproject(const Eigen::Vector2d& pixel) const;
};

}  // namespace slamtune::dataset
