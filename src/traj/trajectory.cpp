#include "traj/trajectory.hpp"

#include <cassert>

namespace slamtune::traj {

Eigen::Isometry3d Trajectory::pose(std::size_t i) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = orientations[i].toRotationMatrix();
  pose.translation() = positions[i];
  return pose;
}

void Trajectory::push_back(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  assert(stamps.empty());
  positions.push_back(position);
  orientations.push_back(orientation);
}

void Trajectory::push_back(double stamp, const Eigen::Vector3d& position,
                           const Eigen::Quaterniond& orientation) {
  assert(stamps.size() == positions.size());
  stamps.push_back(stamp);
  positions.push_back(position);
  orientations.push_back(orientation);
}

void Trajectory::push_back(const Eigen::Isometry3d& pose) {
  push_back(Eigen::Vector3d(pose.translation()), Eigen::Quaterniond(pose.rotation()).normalized());
}

void Trajectory::reserve(std::size_t n, bool with_stamps) {
  if (with_stamps) stamps.reserve(n);
  positions.reserve(n);
  orientations.reserve(n);
}

Trajectory Trajectory::slice(std::size_t first, std::size_t count) const {
  Trajectory out;
  const auto begin = static_cast<std::ptrdiff_t>(first);
  const auto end = static_cast<std::ptrdiff_t>(first + count);
  if (has_stamps()) out.stamps.assign(stamps.begin() + begin, stamps.begin() + end);
  if (has_file_rotations())
    out.file_rotations.assign(file_rotations.begin() + begin, file_rotations.begin() + end);
  out.positions.assign(positions.begin() + begin, positions.begin() + end);
  if (has_orientations())
    out.orientations.assign(orientations.begin() + begin, orientations.begin() + end);
  return out;
}

Trajectory Trajectory::select(const std::vector<std::size_t>& indices) const {
  Trajectory out;
  out.reserve(indices.size(), has_stamps());
  for (const std::size_t i : indices) {
    if (has_stamps()) out.stamps.push_back(stamps[i]);
    if (has_file_rotations()) out.file_rotations.push_back(file_rotations[i]);
    out.positions.push_back(positions[i]);
    if (has_orientations()) out.orientations.push_back(orientations[i]);
  }
  return out;
}

double Trajectory::path_length() const {
  double length = 0.0;
  for (std::size_t i = 1; i < positions.size(); ++i)
    length += (positions[i] - positions[i - 1]).norm();
  return length;
}

std::vector<double> Trajectory::cumulative_distances() const {
  std::vector<double> distances(positions.size(), 0.0);
  for (std::size_t i = 1; i < positions.size(); ++i)
    distances[i] = distances[i - 1] + (positions[i] - positions[i - 1]).norm();
  return distances;
}

void transform_in_place(Trajectory& trajectory, const Eigen::Isometry3d& transform) {
  const Eigen::Matrix3d rotation = transform.rotation();
  const Eigen::Quaterniond q(rotation);
  const Eigen::Vector3d t = transform.translation();
  const bool orientations = trajectory.has_orientations();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    trajectory.positions[i] = rotation * trajectory.positions[i] + t;
    if (orientations) trajectory.orientations[i] = (q * trajectory.orientations[i]).normalized();
  }
  for (auto& m : trajectory.file_rotations) m = rotation * m;
}

void camera_to_body_frame_in_place(Trajectory& trajectory,
                                   const Eigen::Isometry3d& body_from_camera) {
  const Eigen::Isometry3d camera_from_body = body_from_camera.inverse();
  trajectory.file_rotations.clear();
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Eigen::Isometry3d pose = body_from_camera * trajectory.pose(i) * camera_from_body;
    trajectory.positions[i] = pose.translation();
    trajectory.orientations[i] = Eigen::Quaterniond(pose.linear()).normalized();
  }
}

void scale_positions_in_place(Trajectory& trajectory, double scale) {
  for (auto& p : trajectory.positions) p *= scale;
}

}  // namespace slamtune::traj
