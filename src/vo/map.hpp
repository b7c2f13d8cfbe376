#pragma once
// The map: keyframes (frames kept for mapping) and map points (3D landmarks seen by keyframes),
// with the covisibility graph between keyframes. Everything is keyed by ids so iteration order,
// and with it every result, is the same on every run. Keeping keyframes (rather than dropping
// them at once) leaves room for loop closure, which will add a keyframe database beside this.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "vo/features.hpp"
#include "vo/frame.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct KeyFrame;

struct MapPoint {
  std::uint64_t id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Descriptor descriptor{};
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // mean viewing direction
  double min_distance = 0.0, max_distance = 0.0;      // scale-invariance range
  std::map<std::uint64_t, std::pair<KeyFrame*, std::size_t>> observations;  // kf id -> (kf, index)
  std::uint64_t first_keyframe = 0;
  int visible = 1;  // frames whose frustum contained it
  int found = 1;    // frames that matched it
  bool bad = false;
  bool temporary = false;  // stereo point of the last frame only, never in the map
  std::uint64_t last_seen_frame = UINT64_MAX;  // frame that already matched it (avoid duplicates)

  int observation_count() const { return static_cast<int>(observations.size()); }
  double found_ratio() const { return static_cast<double>(found) / std::max(visible, 1); }
  // Level at which the point should appear at `distance` from a camera.
  int predict_level(double distance, double scale_factor, int n_levels) const;
};

struct KeyFrame {
  std::uint64_t id = 0;
  std::uint64_t frame_id = 0;
  Eigen::Isometry3d Tcw = Eigen::Isometry3d::Identity();
  std::vector<KeyPoint> keypoints;
  std::vector<Descriptor> descriptors;
  std::vector<float> right_u, depth;
  std::vector<std::shared_ptr<MapPoint>> points;
  std::shared_ptr<const std::vector<double>> scales;
  std::map<std::uint64_t, int> covisibility;  // other kf id -> shared points
  bool bad = false;

  Eigen::Vector3d camera_center() const { return Tcw.inverse().translation(); }
  // Keyframe ids sorted by shared points (most first), at most `n`.
  std::vector<std::uint64_t> best_covisible(std::size_t n) const;
};

class Map {
 public:
  std::shared_ptr<KeyFrame> add_keyframe(const Frame& frame);
  std::shared_ptr<MapPoint> add_point(const Eigen::Vector3d& position, KeyFrame& keyframe,
                                      std::size_t index);
  void add_observation(MapPoint& point, KeyFrame& keyframe, std::size_t index);
  void erase_observation(MapPoint& point, KeyFrame& keyframe);
  // Marks the point bad and removes it from every keyframe and from the map.
  void erase_point(MapPoint& point);
  // Removes the keyframe, its observations, and points left without observations.
  void erase_keyframe(KeyFrame& keyframe);
  // Recomputes descriptor, normal and distance range from the observations.
  void update_point(MapPoint& point, double scale_factor, int n_levels) const;
  // Recomputes the covisibility of `keyframe` (and its neighbours' weights to it).
  void update_connections(KeyFrame& keyframe);

  KeyFrame* keyframe(std::uint64_t id) const;
  const std::map<std::uint64_t, std::shared_ptr<KeyFrame>>& keyframes() const { return keyframes_; }
  const std::map<std::uint64_t, std::shared_ptr<MapPoint>>& points() const { return points_; }
  std::size_t keyframes_created() const { return next_keyframe_id_; }
  std::size_t points_created() const { return next_point_id_; }
  void clear();

 private:
  std::map<std::uint64_t, std::shared_ptr<KeyFrame>> keyframes_;
  std::map<std::uint64_t, std::shared_ptr<MapPoint>> points_;
  std::uint64_t next_keyframe_id_ = 0;
  std::uint64_t next_point_id_ = 0;
};

}  // namespace slamtune::vo
