#include "vo/reprojection_error.hpp"

#include <cmath>

namespace slamtune::vo {

double squared_error(const StereoCamera& camera, const Observation& obs,
                     const Eigen::Isometry3d& Tcw, const Eigen::Vector3d& point) {
  const Eigen::Vector3d pc = Tcw * point;
  if (pc.z() <= 0.0) return 1e12;
  const Eigen::Vector2d uv = camera.project(pc);
  double e = (uv - Eigen::Vector2d(obs.u, obs.v)).squaredNorm();
  if (obs.stereo()) {
    const double dr = camera.project_right(pc) - obs.ur;
    e += dr * dr;
  }
  return e * obs.inv_sigma * obs.inv_sigma;
}

ceres::LossFunction* make_robust_loss(const std::string& kind, double chi2) {
  const double width = std::sqrt(chi2);
  if (kind == "cauchy") return new ceres::CauchyLoss(width);
  return new ceres::HuberLoss(width);
}

}  // namespace slamtune::vo
