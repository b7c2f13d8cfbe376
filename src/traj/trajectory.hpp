#pragma once
// A trajectory: a sequence of rigid poses, optionally time-stamped. Stored as positions plus unit
// quaternions (56 bytes per pose, 64 with a stamp) rather than 4x4 matrices, so a pair of
// 1,000,000-pose trajectories fits comfortably in memory. Pose i maps the body frame at i into
// the world frame of the trajectory: p_world = orientations[i] * p_body + positions[i].

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace slamtune::traj {

struct Trajectory {
  std::vector<double> stamps;  // seconds, strictly increasing; empty when the poses have none
  std::vector<Eigen::Vector3d> positions;
  // Unit quaternions; empty when the file was read positions-only (ReadOptions::positions_only).
  std::vector<Eigen::Quaterniond> orientations;
  // KITTI rotation matrices exactly as the file wrote them (before re-orthonormalisation).
  // Empty unless the reader was asked to keep them (ReadOptions::keep_file_rotations). evo
  // computes RPE and rotation errors from these matrices, inverting by transpose; files written
  // with 6-7 digits deviate from orthonormal by ~1e-6, which moves evo's RPE by ~1e-7
  // relative. Keeping them lets slamtune reproduce evo to 1e-12 (see RotationArithmetic).
  std::vector<Eigen::Matrix3d> file_rotations;

  std::size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty(); }
  bool has_stamps() const { return !stamps.empty(); }
  bool has_file_rotations() const { return !file_rotations.empty(); }
  bool has_orientations() const { return orientations.size() == positions.size(); }

  Eigen::Isometry3d pose(std::size_t i) const;
  // The rotation of pose i: the file's matrix when kept, else from the quaternion.
  Eigen::Matrix3d rotation_matrix(std::size_t i) const {
    return file_rotations.empty() ? orientations[i].toRotationMatrix() : file_rotations[i];
  }
  // Appends a pose; `stamp` is ignored (and must not be given) for stamp-less trajectories.
  void push_back(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);
  void push_back(double stamp, const Eigen::Vector3d& position,
                 const Eigen::Quaterniond& orientation);
  void push_back(const Eigen::Isometry3d& pose);
  void reserve(std::size_t n, bool with_stamps);

  // Copy of poses [first, first + count) (stamps included when present).
  Trajectory slice(std::size_t first, std::size_t count) const;
  // Subset of poses by index (stamps included when present).
  Trajectory select(const std::vector<std::size_t>& indices) const;

  // Sum of the distances between consecutive positions, metres.
  double path_length() const;
  // Distance travelled from pose 0 to pose i, for every i (first element 0).
  std::vector<double> cumulative_distances() const;
};

// Applies `transform` on the left of every pose: T * P_i (moves the trajectory rigidly); file
// rotations, when kept, become R_T * M_i.
void transform_in_place(Trajectory& trajectory, const Eigen::Isometry3d& transform);
// Re-expresses poses of one rigidly mounted frame (a camera) as poses of another (the body),
// given the camera's pose in the body frame T_BC: each pose P_i becomes T_BC * P_i * T_BC^-1.
// A camera trajectory starting at identity becomes the body's, starting at identity: the lever
// arm between them is then no error of the estimate. Requires orientations; file rotations are
// dropped.
void camera_to_body_frame_in_place(Trajectory& trajectory,
                                   const Eigen::Isometry3d& body_from_camera);
// Multiplies every position by `scale` (about the origin); orientations are unchanged.
void scale_positions_in_place(Trajectory& trajectory, double scale);

}  // namespace slamtune::traj
