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

// Bundle adjustment parametrises a pose by a 6-vector increment on the pose it starts from,
// delta = [w tau]: R = Exp(w) R0, t = t0 + tau. The block is plain Euclidean and the Jacobian
// exact (it carries SO(3)'s left Jacobian of w), so Ceres needs no manifold and no per-residual
// product with a Plus-Jacobian.
struct PoseReference {
  Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t0 = Eigen::Vector3d::Zero();
};
Eigen::Isometry3d compose_increment(const PoseReference& reference, const double* delta);

// Pose increment (6) and point (3) free: bundle adjustment. Every residual block has two rows,
// so that Ceres' Schur eliminator specialised for (2 rows, 3-point, 6-pose) blocks applies
// instead of the dynamic-size one (which allocates in every iteration): a stereo observation is
// split into its (u, v) rows and its uR row padded with a zero.
class BundleCost final : public ceres::SizedCostFunction<2, 6, 3> {
 public:
  enum class Rows { left, right };  // (u, v) or (uR, 0); `right` needs a stereo observation
  BundleCost(const StereoCamera& camera, const Observation& obs, const PoseReference& reference,
             Rows rows);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const StereoCamera& camera_;
  const PoseReference& reference_;
  Observation obs_;
  Rows rows_;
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
