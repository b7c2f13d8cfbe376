#pragma once
// Nearest rotation to a 3x3 matrix that is almost one (a KITTI file's rotation written with
// limited digits or accumulated in float): the orthogonal factor of the polar decomposition,
// i.e. the rotation closest in the Frobenius norm.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace slamtune::traj {

// A matrix nearest_rotation accepts: determinant > 1e-12 (not singular, not a reflection).
inline bool is_proper_rotation_candidate(const Eigen::Matrix3d& matrix) {
  return matrix.determinant() > 1e-12;
}

// The nearest rotation as a unit quaternion; nullopt when the matrix is singular or a
// reflection (determinant <= 0), which no re-orthonormalisation can turn into a pose.
std::optional<Eigen::Quaterniond> nearest_rotation(const Eigen::Matrix3d& matrix);

// Rotation angle (radians, [0, pi]) of a matrix that is a rotation up to small errors, computed
// as scipy's Rotation.from_matrix(m).magnitude() does (Markley 2008: quaternion from the largest
// of the diagonal and the trace, normalised), which is what evo reports for rotation errors.
double rotation_angle_markley(const Eigen::Matrix3d& m);

}  // namespace slamtune::traj
