#include "traj/rotation_projection.hpp"

#include <cmath>

namespace slamtune::traj {

std::optional<Eigen::Quaterniond> nearest_rotation(const Eigen::Matrix3d& matrix) {
  const double det = matrix.determinant();
  if (!(det > 1e-12)) return std::nullopt;
  // Newton's iteration for the polar factor, R <- (R + R^-T) / 2, converges quadratically; a
  // matrix that is orthonormal to 1e-6 needs two or three steps. SVD would give the same
  // rotation but costs several times more, which shows on a million poses.
  Eigen::Matrix3d r = matrix;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const double deviation =
        (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (deviation < 1e-15) break;
    r = 0.5 * (r + r.inverse().transpose());
  }
  Eigen::Quaterniond q(r);
  q.normalize();
  return q;
}

}  // namespace slamtune::traj
