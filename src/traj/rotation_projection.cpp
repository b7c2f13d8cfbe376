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

double rotation_angle_markley(const Eigen::Matrix3d& m) {
  const double trace = m.trace();
  // Pick the best-conditioned of four formulas: the one with the largest diagonal or trace.
  int k = 3;
  double best = trace;
  for (int i = 0; i < 3; ++i) {
    if (m(i, i) > best) {
      best = m(i, i);
      k = i;
    }
  }
  Eigen::Vector3d v;
  double w = 0.0;
  if (k == 3) {
    v << m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1);
    w = 1.0 + trace;
  } else {
    const int i = k, j = (i + 1) % 3, l = (j + 1) % 3;
    v(i) = 1.0 - trace + 2.0 * m(i, i);
    v(j) = m(j, i) + m(i, j);
    v(l) = m(l, i) + m(i, l);
    w = m(l, j) - m(j, l);
  }
  const double norm = std::sqrt(v.squaredNorm() + w * w);
  v /= norm;
  w /= norm;
  return 2.0 * std::atan2(v.norm(), std::abs(w));
}

}  // namespace slamtune::traj
