#pragma once
// Residuals of one keypoint observation of a 3D point, for Ceres: (u, v) for a monocular
// keypoint, (u, v, uR) for a stereo one, each whitened by the keypoint's level scale
// (sigma = scale), so chi-square gates apply to the squared residual norm.
//
// A pose (world -> camera) is one 7-number block [qx qy qz qw tx ty tz] on PoseManifold, whose
// tangent step is a rotation vector applied on the left and a translation increment. The cost
// functions give analytic Jacobians in that tangent space (stored in the first 6 of the 7
// ambient columns; PoseManifold's PlusJacobian selects exactly those), which is several times
// cheaper than automatic differentiation through the quaternion.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct Observation {
  double u = 0, v = 0, ur = -1;  // ur < 0: monocular
  double inv_sigma = 1;
  bool stereo() const { return ur >= 0; }
};

using PoseBlock7 = std::array<double, 7>;
PoseBlock7 to_block(const Eigen::Isometry3d& Tcw);
Eigen::Isometry3d from_block(const double* block);

class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

// Pose (7) and point (3) free: bundle adjustment.
class BundleCost final : public ceres::CostFunction {
 public:
  BundleCost(const StereoCamera& camera, const Observation& obs);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  StereoCamera camera_;
  Observation obs_;
};

// The point held fixed: pose-only optimisation.
class PoseCost final : public ceres::CostFunction {
 public:
  PoseCost(const StereoCamera& camera, const Observation& obs, const Eigen::Vector3d& point);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  StereoCamera camera_;
  Observation obs_;
  Eigen::Vector3d point_;
};

// Squared whitened error of an observation at the given pose and point (for outlier gates).
double squared_error(const StereoCamera& camera, const Observation& obs,
                     const Eigen::Isometry3d& Tcw, const Eigen::Vector3d& point);

// "huber" or "cauchy" with width sqrt(chi2) (Ceres owns the returned loss).
ceres::LossFunction* make_robust_loss(const std::string& kind, double chi2);

}  // namespace slamtune::vo
