#pragma once
// The rectified stereo pinhole model stvo works in: a point in left-camera coordinates projects
// to (u, v) in the left image and to column uR = u - bf / z in the right image.

#include <Eigen/Core>

namespace slamtune::vo {

struct StereoCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double baseline = 0;  // m
  int width = 0, height = 0;

  double bf() const { return fx * baseline; }
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }
  double project_right(const Eigen::Vector3d& p) const {
    return fx * p.x() / p.z() + cx - bf() / p.z();
  }
  Eigen::Vector3d unproject(double u, double v, double depth) const {
    return {(u - cx) * depth / fx, (v - cy) * depth / fy, depth};
  }
  bool inside(double u, double v, double margin = 0.0) const {
    return u >= margin && v >= margin && u < width - margin && v < height - margin;
  }
};

}  // namespace slamtune::vo
