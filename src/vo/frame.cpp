#include "vo/frame.hpp"

#include <algorithm>
#include <cmath>

#include "vo/map.hpp"

namespace slamtune::vo {

void FeatureGrid::build(const std::vector<KeyPoint>& keypoints, int width, int height) {
  cols_ = std::max(1, (width + kCell - 1) / kCell);
  rows_ = std::max(1, (height + kCell - 1) / kCell);
  cells_.assign(static_cast<std::size_t>(cols_ * rows_), {});
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const int cx = std::clamp(static_cast<int>(keypoints[i].x) / kCell, 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(keypoints[i].y) / kCell, 0, rows_ - 1);
    cells_[static_cast<std::size_t>(cy * cols_ + cx)].push_back(i);
  }
}

std::vector<std::size_t> FeatureGrid::in_area(const std::vector<KeyPoint>& keypoints, double x,
                                              double y, double radius, int min_level,
                                              int max_level) const {
  std::vector<std::size_t> out;
  const int x0 = std::max(0, static_cast<int>(std::floor((x - radius) / kCell)));
  const int x1 = std::min(cols_ - 1, static_cast<int>(std::floor((x + radius) / kCell)));
  const int y0 = std::max(0, static_cast<int>(std::floor((y - radius) / kCell)));
  const int y1 = std::min(rows_ - 1, static_cast<int>(std::floor((y + radius) / kCell)));
  for (int cy = y0; cy <= y1; ++cy)
    for (int cx = x0; cx <= x1; ++cx)
      for (const std::size_t i : cells_[static_cast<std::size_t>(cy * cols_ + cx)]) {
        const KeyPoint& k = keypoints[i];
        if (k.octave < min_level || (max_level >= 0 && k.octave > max_level)) continue;
        if (std::abs(k.x - x) <= radius && std::abs(k.y - y) <= radius) out.push_back(i);
      }
  return out;
}

Eigen::Vector3d Frame::unproject_world(std::size_t i, const StereoCamera& camera) const {
  return Tcw.inverse() * camera.unproject(keypoints[i].x, keypoints[i].y, depth[i]);
}

int Frame::tracked_points() const {
  int n = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i] && !outlier[i]) ++n;
  return n;
}

}  // namespace slamtune::vo
