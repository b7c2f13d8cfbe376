#include "dataset/camera_lens.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace slamtune::dataset {
namespace {

constexpr int kNewtonIterations = 50;
constexpr double kNewtonTolerance = 1e-12;

// theta_d(theta) of the equidistant model and its derivative.
double equidistant_theta_d(const std::array<double, 4>& k, double theta, double* derivative) {
  const double t2 = theta * theta;
  const double poly = 1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3])));
  if (derivative)
    *derivative = 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
  return theta * poly;
}

}  // namespace

std::optional<DistortionModel> parse_distortion_model(std::string_view text) {
  if (text == "none") return DistortionModel::none;
  if (text == "radial-tangential" || text == "radtan") return DistortionModel::radial_tangential;
  if (text == "equidistant" || text == "fisheye") return DistortionModel::equidistant;
  return std::nullopt;
}

std::string to_string(DistortionModel model) {
  switch (model) {
    case DistortionModel::none:
      return "none";
    case DistortionModel::radial_tangential:
      return "radial-tangential";
    case DistortionModel::equidistant:
      return "equidistant";
  }
  return "none";
}

Eigen::Vector2d CameraLens::distort(const Eigen::Vector2d& u) const {
  const auto& k = coefficients;
  switch (model) {
    case DistortionModel::none:
      return u;
    case DistortionModel::radial_tangential: {
      const double x = u.x(), y = u.y(), r2 = x * x + y * y;
      const double radial = 1.0 + r2 * (k[0] + r2 * k[1]);
      return {x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x),
              y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y};
    }
    case DistortionModel::equidistant: {
      const double r = u.norm();
      if (r < 1e-15) return u;
      const double theta_d = equidistant_theta_d(k, std::atan(r), nullptr);
      return u * (theta_d / r);
    }
  }
  return u;
}

Eigen::Vector2d CameraLens::project(const Eigen::Vector3d& point) const {
  const Eigen::Vector2d d = distort(Eigen::Vector2d(point.x() / point.z(), point.y() / point.z()));
  return {fx * d.x() + cx, fy * d.y() + cy};
}

std::optional<Eigen::Vector2d> CameraLens::unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
  switch (model) {
    case DistortionModel::none:
      return d;
    case DistortionModel::radial_tangential: {
      // Newton on distort(u) = d with the analytic Jacobian, from u = d.
      Eigen::Vector2d u = d;
      const auto& k = coefficients;
      for (int i = 0; i < kNewtonIterations; ++i) {
        const Eigen::Vector2d residual = distort(u) - d;
        if (residual.norm() < kNewtonTolerance) return u;
        const double x = u.x(), y = u.y(), r2 = x * x + y * y;
        const double radial = 1.0 + r2 * (k[0] + r2 * k[1]);
        const double dradial = k[0] + 2.0 * r2 * k[1];  // d radial / d r2
        Eigen::Matrix2d jacobian;
        jacobian(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * k[2] * y + 6.0 * k[3] * x;
        jacobian(0, 1) = 2.0 * x * y * dradial + 2.0 * k[2] * x + 2.0 * k[3] * y;
        jacobian(1, 0) = 2.0 * x * y * dradial + 2.0 * k[2] * x + 2.0 * k[3] * y;
        jacobian(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * k[2] * y + 2.0 * k[3] * x;
        if (std::abs(jacobian.determinant()) < 1e-12) return std::nullopt;
        u -= jacobian.inverse() * residual;
        if (!u.allFinite()) return std::nullopt;
      }
      return (distort(u) - d).norm() < 1e-10 ? std::optional<Eigen::Vector2d>(u) : std::nullopt;
    }
    case DistortionModel::equidistant: {
      const double theta_d = d.norm();
      if (theta_d < 1e-15) return d;
      double theta = theta_d;
      for (int i = 0; i < kNewtonIterations; ++i) {
        double slope = 0.0;
        const double residual = equidistant_theta_d(coefficients, theta, &slope) - theta_d;
        if (std::abs(residual) < kNewtonTolerance) break;
        if (std::abs(slope) < 1e-12) return std::nullopt;
        theta -= residual / slope;
      }
      if (std::abs(equidistant_theta_d(coefficients, theta, nullptr) - theta_d) > 1e-10 ||
          !(theta > 0.0) || theta >= 0.5 * std::numbers::pi - 1e-6)
        return std::nullopt;
      return d * (std::tan(theta) / theta_d);
    }
  }
  return std::nullopt;
}

}  // namespace slamtune::dataset
