#include "vo/projection_matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace slamtune::vo {
namespace {

// Keeps the matches whose rotation change falls in the three most populated histogram bins:
// a rigid camera motion rotates all keypoints alike.
class RotationCheck {
 public:
  explicit RotationCheck(int bins) : bins_(static_cast<std::size_t>(bins)) {}
  void add(float angle_from, float angle_to, std::size_t index) {
    double rot = static_cast<double>(angle_to - angle_from);
    while (rot < 0) rot += 2 * M_PI;
    while (rot >= 2 * M_PI) rot -= 2 * M_PI;
    auto bin = static_cast<std::size_t>(rot / (2 * M_PI) * static_cast<double>(bins_.size()));
    if (bin >= bins_.size()) bin = 0;
    bins_[bin].push_back(index);
  }
  // Indices outside the three dominant bins (a bin counts only if it has >= 10 % of the largest).
  std::vector<std::size_t> rejected() const {
    std::array<std::size_t, 3> best{};
    std::array<std::size_t, 3> size{};
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      const std::size_t n = bins_[b].size();
      for (std::size_t k = 0; k < 3; ++k)
        if (n > size[k]) {
          for (std::size_t m = 2; m > k; --m) {
            size[m] = size[m - 1];
            best[m] = best[m - 1];
          }
          size[k] = n;
          best[k] = b;
          break;
        }
    }
    std::vector<std::size_t> out;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      bool keep = false;
      for (std::size_t k = 0; k < 3; ++k)
        if (b == best[k] && size[k] > 0 && (k == 0 || size[k] * 10 >= size[0])) keep = true;
      if (!keep) out.insert(out.end(), bins_[b].begin(), bins_[b].end());
    }
    return out;
  }

 private:
  std::vector<std::vector<std::size_t>> bins_;
};

}  // namespace

int match_last_frame(Frame& current, const Frame& last, const StereoCamera& camera, double window,
                     double ratio, const MatcherOptions& options) {
  int matches = 0;
  RotationCheck rotation(options.histo_length);
  std::vector<int> best_distance(current.size(), std::numeric_limits<int>::max());
  for (std::size_t i = 0; i < current.size(); ++i)
    if (current.points[i]) best_distance[i] = -1;  // already matched
  for (std::size_t j = 0; j < last.size(); ++j) {
    const auto& point = last.points[j];
    if (!point || point->bad || last.outlier[j]) continue;
    const Eigen::Vector3d pc = current.Tcw * point->position;
    if (pc.z() <= 0.0) continue;
    const Eigen::Vector2d uv = camera.project(pc);
    if (!camera.inside(uv.x(), uv.y())) continue;
    const int octave = last.keypoints[j].octave;
    const double radius = window * (*current.scales)[static_cast<std::size_t>(octave)];
    const auto candidates =
        current.grid.in_area(current.keypoints, uv.x(), uv.y(), radius, octave - 1, octave + 1);
    int best = std::numeric_limits<int>::max(), second = best;
    std::size_t best_i = 0;
    for (const std::size_t i : candidates) {
      if (current.points[i] && best_distance[i] < 0) continue;
      if (current.right_u[i] > 0) {  // stereo keypoint: its right column must agree too
        const double ur = camera.project_right(pc);
        if (std::abs(ur - current.right_u[i]) > radius) continue;
      }
      const int d = descriptor_distance(point->descriptor, current.descriptors[i]);
      if (d < best) {
        second = best;
        best = d;
        best_i = i;
      } else if (d < second) {
        second = d;
      }
    }
    if (best > options.th_high) continue;
    if (second <= options.th_high && static_cast<double>(best) > ratio * second) continue;
    if (best >= best_distance[best_i]) continue;  // an earlier point matched it better
    if (!current.points[best_i]) ++matches;
    current.points[best_i] = point;
    current.outlier[best_i] = false;
    best_distance[best_i] = best;
    if (options.check_orientation)
      rotation.add(last.keypoints[j].angle, current.keypoints[best_i].angle, best_i);
  }
  if (options.check_orientation)
    for (const std::size_t i : rotation.rejected()) {
      if (current.points[i] && best_distance[i] >= 0) {
        current.points[i] = nullptr;
        --matches;
      }
    }
  return matches;
}

int match_local_map(Frame& current, const std::vector<std::shared_ptr<MapPoint>>& points,
                    const StereoCamera& camera, double window, double ratio,
                    const MatcherOptions& options) {
  int matches = 0;
  const Eigen::Vector3d center = current.camera_center();
  for (const auto& point : points) {
    if (point->bad || point->last_seen_frame == current.id) continue;
    const Eigen::Vector3d pc = current.Tcw * point->position;
    if (pc.z() <= 0.0) continue;
    const Eigen::Vector2d uv = camera.project(pc);
    if (!camera.inside(uv.x(), uv.y())) continue;
    const Eigen::Vector3d ray = point->position - center;
    const double distance = ray.norm();
    if (distance < 0.8 * point->min_distance || distance > 1.2 * point->max_distance) continue;
    if (ray.dot(point->normal) < options.viewing_cos_limit * distance) continue;
    ++point->visible;
    const int level = point->predict_level(distance, options.scale_factor, options.n_levels);
    const double radius = window * (*current.scales)[static_cast<std::size_t>(level)];
    const auto candidates =
        current.grid.in_area(current.keypoints, uv.x(), uv.y(), radius, level - 1, level);
    int best = std::numeric_limits<int>::max(), second = best;
    int best_level = -1, second_level = -1;
    std::size_t best_i = 0;
    for (const std::size_t i : candidates) {
      if (current.points[i] && current.points[i]->observation_count() > 0) continue;
      if (current.right_u[i] > 0) {
        const double ur = camera.project_right(pc);
        if (std::abs(ur - current.right_u[i]) > radius) continue;
      }
      const int d = descriptor_distance(point->descriptor, current.descriptors[i]);
      if (d < best) {
        second = best;
        second_level = best_level;
        best = d;
        best_level = current.keypoints[i].octave;
        best_i = i;
      } else if (d < second) {
        second = d;
        second_level = current.keypoints[i].octave;
      }
    }
    if (best > options.th_high) continue;
    if (best_level == second_level && static_cast<double>(best) > ratio * second) continue;
    current.points[best_i] = point;
    current.outlier[best_i] = false;
    ++matches;
  }
  return matches;
}

std::vector<std::pair<std::size_t, std::shared_ptr<MapPoint>>> match_exhaustive(
    const Frame& frame, const std::vector<std::shared_ptr<MapPoint>>& points, double ratio,
    const MatcherOptions& options) {
  // For every point its best keypoint; then keep one point per keypoint (the closest).
  std::vector<int> best_for_keypoint(frame.size(), std::numeric_limits<int>::max());
  std::vector<int> point_for_keypoint(frame.size(), -1);
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (points[p]->bad) continue;
    int best = std::numeric_limits<int>::max(), second = best;
    std::size_t best_i = 0;
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const int d = descriptor_distance(points[p]->descriptor, frame.descriptors[i]);
      if (d < best) {
        second = best;
        best = d;
        best_i = i;
      } else if (d < second) {
        second = d;
      }
    }
    if (best > options.th_low || static_cast<double>(best) > ratio * second) continue;
    if (best < best_for_keypoint[best_i]) {
      best_for_keypoint[best_i] = best;
      point_for_keypoint[best_i] = static_cast<int>(p);
    }
  }
  std::vector<std::pair<std::size_t, std::shared_ptr<MapPoint>>> out;
  for (std::size_t i = 0; i < frame.size(); ++i)
    if (point_for_keypoint[i] >= 0)
      out.emplace_back(i, points[static_cast<std::size_t>(point_for_keypoint[i])]);
  return out;
}

}  // namespace slamtune::vo
