#pragma once
// Residuals of one keypoint observation of a 3D point, for Ceres: (u, v) for a monocular
// keypoint, (u, v, uR) for a stereo one, each whitened by the keypoint's level scale
// (sigma = scale), so chi-square gates apply to the squared residual norm.
// The pose is a unit quaternion (Eigen order x, y, z, w) and a translation, world -> camera.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct Observation {
  double u = 0, v = 0, ur = -1;  // ur < 0: monocular
  double inv_sigma = 1;
  bool stereo() const { return ur >= 0; }
};

template <typename T>
void project_residual(const StereoCamera& cam, const Observation& obs, const T* q, const T* t,
                      const T* x, T* residual) {
  const Eigen::Map<const Eigen::Quaternion<T>> rotation(q);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> translation(t);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> point(x);
  const Eigen::Matrix<T, 3, 1> pc = rotation * point + translation;
  const T inv_z = T(1.0) / pc.z();
  const T u = T(cam.fx) * pc.x() * inv_z + T(cam.cx);
  residual[0] = (u - T(obs.u)) * T(obs.inv_sigma);
  residual[1] = (T(cam.fy) * pc.y() * inv_z + T(cam.cy) - T(obs.v)) * T(obs.inv_sigma);
  if (obs.stereo()) residual[2] = (u - T(cam.bf()) * inv_z - T(obs.ur)) * T(obs.inv_sigma);
}

// Pose and point both free (bundle adjustment).
template <int kResiduals>
struct BundleResidual {
  StereoCamera camera;
  Observation obs;
  template <typename T>
  bool operator()(const T* q, const T* t, const T* x, T* residual) const {
    project_residual(camera, obs, q, t, x, residual);
    return true;
  }
  static ceres::CostFunction* create(const StereoCamera& camera, const Observation& obs) {
    return new ceres::AutoDiffCostFunction<BundleResidual, kResiduals, 4, 3, 3>(
        new BundleResidual{camera, obs});
  }
};

// The point held fixed (pose-only optimisation).
template <int kResiduals>
struct PoseResidual {
  StereoCamera camera;
  Observation obs;
  Eigen::Vector3d point;
  template <typename T>
  bool operator()(const T* q, const T* t, T* residual) const {
    const T x[3] = {T(point.x()), T(point.y()), T(point.z())};
    project_residual(camera, obs, q, t, x, residual);
    return true;
  }
  static ceres::CostFunction* create(const StereoCamera& camera, const Observation& obs,
                                     const Eigen::Vector3d& point) {
    return new ceres::AutoDiffCostFunction<PoseResidual, kResiduals, 4, 3>(
        new PoseResidual{camera, obs, point});
  }
};

// Squared whitened error of an observation at the given pose and point (for outlier gates).
double squared_error(const StereoCamera& camera, const Observation& obs,
                     const Eigen::Isometry3d& Tcw, const Eigen::Vector3d& point);

// "huber" or "cauchy" with width sqrt(chi2) (Ceres owns the returned loss).
ceres::LossFunction* make_robust_loss(const std::string& kind, double chi2);

}  // namespace slamtune::vo
