#pragma once
// Nearest rotation to a 3x3 matrix that is almost one (a KITTI file's rotation written with
// limited digits or accumulated in float): the orthogonal factor of the polar decomposition,
// i.e. the rotation closest in the Frobenius norm.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace slamtune::traj {

// The nearest rotation as a unit quaternion; nullopt when the matrix is singular or a
// reflection (determinant <= 0), which no re-orthonormalisation can turn into a pose.
std::optional<Eigen::Quaterniond> nearest_rotation(const Eigen::Matrix3d& matrix);

}  // namespace slamtune::traj
