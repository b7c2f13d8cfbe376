#pragma once
// stvo's pipeline, one stereo pair at a time, single-threaded and deterministic for a seed:
// extraction and stereo matching, tracking (constant-velocity prediction, projection matching
// against the last frame and the local map, PnP-RANSAC screening and fallback, pose-only
// optimisation), keyframe decisions, and local mapping at each keyframe (new stereo points,
// point culling, local bundle adjustment, keyframe culling, a bounded map). A frame that cannot
// be tracked gets the predicted pose and the map restarts from it; too many such frames in a row
// are "lost beyond recovery".

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/random.hpp"
#include "vo/frame.hpp"
#include "vo/map.hpp"
#include "vo/orb_extractor.hpp"
#include "vo/run_stats.hpp"
#include "vo/settings.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct FrameResult {
  Eigen::Isometry3d Twc = Eigen::Isometry3d::Identity();  // camera -> world (world = first frame)
  bool tracked = false;
  bool lost_beyond_recovery = false;
};

class StereoSlam {
 public:
  StereoSlam(const Settings& settings, const StereoCamera& camera, std::uint64_t seed,
             int threads = 1);

  FrameResult process(const cv::Mat& left, const cv::Mat& right, double time);

  const RunStats& stats() const { return stats_; }
  RunStats& stats() { return stats_; }
  const Map& map() const { return map_; }

 private:
  enum class State { not_initialised, ok, lost };

  Frame make_frame(const cv::Mat& left, const cv::Mat& right, double time);
  bool initialise(Frame& frame);
  bool track_motion_model(Frame& frame);
  bool relocalise(Frame& frame);
  int track_local_map(Frame& frame);
  void update_local_map(const Frame& frame);
  void screen_with_ransac(Frame& frame);
  void add_temporary_points(Frame& last);
  bool need_keyframe(const Frame& frame, int inliers) const;
  void create_keyframe(Frame& frame);
  void cull_points(const KeyFrame& newest);
  void cull_keyframes(KeyFrame& newest);
  void bound_map();
  void note_counts();

  Settings s_;
  StereoCamera camera_;
  int threads_;
  Rng rng_;
  OrbExtractor left_extractor_, right_extractor_;
  std::shared_ptr<const std::vector<double>> scales_;
  Map map_;
  State state_ = State::not_initialised;
  Frame last_frame_;
  bool has_last_ = false;
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();
  bool has_velocity_ = false;
  std::shared_ptr<KeyFrame> reference_kf_;
  std::uint64_t last_kf_frame_ = 0;
  std::uint64_t last_relocalisation_frame_ = 0;
  bool relocalised_recently_ = false;
  std::size_t lost_in_a_row_ = 0;
  std::uint64_t next_frame_id_ = 0;
  std::vector<std::shared_ptr<KeyFrame>> local_keyframes_;
  std::vector<std::shared_ptr<MapPoint>> local_points_;
  std::vector<std::shared_ptr<MapPoint>> recent_points_;
  RunStats stats_;
  double sum_features_ = 0, sum_stereo_ = 0, sum_tracked_ = 0;
};

}  // namespace slamtune::vo
