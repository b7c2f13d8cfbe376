#include "traj/rotation_projection.hpp"

#include <cmath>

namespace slamtune::traj {

std::optional<Eigen::Quaterniond> nearest_rotation(const Eigen::Matrix3d& matrix) {
  if (!is_proper_rotation_candidate(matrix)) return std::nullopt;
  // Newton-Schulz iteration for the polar factor, R <- R (3I - R^T R) / 2 = R (I - E / 2) with
  // E = R^T R - I. It converges quadratically from a nearly orthonormal start (1e-6 -> 1e-12
  // -> 1e-24), needs no inverse or SVD, and leaves an orthonormal matrix untouched; a million
  // KITTI poses take milliseconds. Far from orthonormal (|E| >= 0.5) it would not converge, so
  // such matrices start from the scaled Newton iteration's first step instead.
  Eigen::Matrix3d r = matrix;
  Eigen::Matrix3d e = r.transpose() * r - Eigen::Matrix3d::Identity();
  if (e.cwiseAbs().maxCoeff() >= 0.5) {
    r = 0.5 * (r + r.inverse().transpose());
    e = r.transpose() * r - Eigen::Matrix3d::Identity();
  }
  for (int iteration = 0; iteration < 30 && e.cwiseAbs().maxCoeff() > 4e-16; ++iteration) {
    if (e.cwiseAbs().maxCoeff() >= 0.5) {
      r = 0.5 * (r + r.inverse().transpose());
    } else {
      r = r * (Eigen::Matrix3d::Identity() - 0.5 * e);
    }
    const Eigen::Matrix3d next = r.transpose() * r - Eigen::Matrix3d::Identity();
    // Stop when rounding, not the error, dominates.
    if (next.cwiseAbs().maxCoeff() >= e.cwiseAbs().maxCoeff()) break;
    e = next;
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
