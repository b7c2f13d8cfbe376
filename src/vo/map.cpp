#include "vo/map.hpp"

#include <algorithm>
#include <cmath>

namespace slamtune::vo {

int MapPoint::predict_level(double distance, double scale_factor, int n_levels) const {
  const double ratio = max_distance / std::max(distance, 1e-9);
  const int level = static_cast<int>(std::ceil(std::log(ratio) / std::log(scale_factor)));
  return std::clamp(level, 0, n_levels - 1);
}

std::vector<std::uint64_t> KeyFrame::best_covisible(std::size_t n) const {
  std::vector<std::pair<int, std::uint64_t>> sorted;
  sorted.reserve(covisibility.size());
  for (const auto& [other, weight] : covisibility) sorted.emplace_back(weight, other);
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second > b.second);
  });
  std::vector<std::uint64_t> ids;
  for (std::size_t i = 0; i < sorted.size() && i < n; ++i) ids.push_back(sorted[i].second);
  return ids;
}

std::shared_ptr<KeyFrame> Map::add_keyframe(const Frame& frame) {
  auto kf = std::make_shared<KeyFrame>();
  kf->id = next_keyframe_id_++;
  kf->frame_id = frame.id;
  kf->Tcw = frame.Tcw;
  kf->keypoints = frame.keypoints;
  kf->descriptors = frame.descriptors;
  kf->right_u = frame.right_u;
  kf->depth = frame.depth;
  kf->scales = frame.scales;
  kf->points.assign(frame.size(), nullptr);
  keyframes_[kf->id] = kf;
  return kf;
}

std::shared_ptr<MapPoint> Map::add_point(const Eigen::Vector3d& position, KeyFrame& keyframe,
                                         std::size_t index) {
  auto point = std::make_shared<MapPoint>();
  point->id = next_point_id_++;
  point->position = position;
  point->first_keyframe = keyframe.id;
  point->descriptor = keyframe.descriptors[index];
  points_[point->id] = point;
  add_observation(*point, keyframe, index);
  return point;
}

void Map::add_observation(MapPoint& point, KeyFrame& keyframe, std::size_t index) {
  point.observations[keyframe.id] = {&keyframe, index};
  keyframe.points[index] = points_.at(point.id);
}

void Map::erase_observation(MapPoint& point, KeyFrame& keyframe) {
  const auto it = point.observations.find(keyframe.id);
  if (it == point.observations.end()) return;
  keyframe.points[it->second.second] = nullptr;
  point.observations.erase(it);
  if (point.observations.empty()) erase_point(point);
}

void Map::erase_point(MapPoint& point) {
  point.bad = true;
  for (auto& [id, obs] : point.observations) obs.first->points[obs.second] = nullptr;
  point.observations.clear();
  const std::uint64_t id = point.id;
  points_.erase(id);  // may destroy `point` when nobody else holds it: touch it no more
}

void Map::erase_keyframe(KeyFrame& keyframe) {
  keyframe.bad = true;
  for (auto& point : keyframe.points) {
    if (!point) continue;
    auto keep = point;  // erase_observation clears the slot we read from
    erase_observation(*keep, keyframe);
  }
  for (const auto& [id, weight] : keyframe.covisibility)
    if (auto* other = this->keyframe(id)) other->covisibility.erase(keyframe.id);
  const std::uint64_t id = keyframe.id;
  keyframes_.erase(id);  // may destroy `keyframe`
}

void Map::update_point(MapPoint& point, double scale_factor, int n_levels) const {
  if (point.observations.empty()) return;
  // Representative descriptor: the observed one with the least median distance to the others.
  std::vector<const Descriptor*> descriptors;
  for (const auto& [id, obs] : point.observations)
    descriptors.push_back(&obs.first->descriptors[obs.second]);
  if (descriptors.size() > 2) {
    int best_median = 1 << 30;
    std::vector<int> d(descriptors.size());
    for (std::size_t i = 0; i < descriptors.size(); ++i) {
      for (std::size_t j = 0; j < descriptors.size(); ++j)
        d[j] = descriptor_distance(*descriptors[i], *descriptors[j]);
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
      if (d[d.size() / 2] < best_median) {
        best_median = d[d.size() / 2];
        point.descriptor = *descriptors[i];
      }
    }
  }
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const auto& [id, obs] : point.observations)
    normal += (point.position - obs.first->camera_center()).normalized();
  point.normal = normal.normalized();
  // Distance range from the most recent observation, as in ORB-SLAM2's reference keyframe.
  const auto& [kf, index] = point.observations.rbegin()->second;
  const double distance = (point.position - kf->camera_center()).norm();
  const double level_scale = (*kf->scales)[static_cast<std::size_t>(kf->keypoints[index].octave)];
  point.max_distance = distance * level_scale;
  point.min_distance = point.max_distance / std::pow(scale_factor, n_levels - 1);
}

void Map::update_connections(KeyFrame& keyframe) {
  std::map<std::uint64_t, int> counts;
  for (const auto& point : keyframe.points) {
    if (!point || point->bad) continue;
    for (const auto& [id, obs] : point->observations)
      if (id != keyframe.id) ++counts[id];
  }
  for (const auto& [id, weight] : keyframe.covisibility)
    if (!counts.contains(id))
      if (auto* other = this->keyframe(id)) other->covisibility.erase(keyframe.id);
  keyframe.covisibility.clear();
  for (const auto& [id, count] : counts) {
    if (count < 1) continue;
    keyframe.covisibility[id] = count;
    if (auto* other = this->keyframe(id)) other->covisibility[keyframe.id] = count;
  }
}

KeyFrame* Map::keyframe(std::uint64_t id) const {
  const auto it = keyframes_.find(id);
  return it == keyframes_.end() ? nullptr : it->second.get();
}

void Map::clear() {
  for (auto& [id, point] : points_) {
    point->bad = true;
    point->observations.clear();
  }
  for (auto& [id, kf] : keyframes_) {
    kf->bad = true;
    kf->points.clear();
  }
  points_.clear();
  keyframes_.clear();
}

}  // namespace slamtune::vo
