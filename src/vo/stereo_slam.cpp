#include "vo/stereo_slam.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <set>

#include "vo/local_bundle_adjustment.hpp"
#include "vo/pnp_ransac.hpp"
#include "vo/pose_optimizer.hpp"
#include "vo/projection_matcher.hpp"
#include "vo/stereo_matcher.hpp"

namespace slamtune::vo {
namespace {

// Stage times are CPU time of this thread (see run_stats.hpp).
class StageTimer {
 public:
  explicit StageTimer(double& sink) : sink_(sink), start_(thread_cpu_seconds()) {}
  ~StageTimer() { sink_ += thread_cpu_seconds() - start_; }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  double& sink_;
  double start_;
};

OrbOptions orb_options(const Settings& s, double feature_ratio) {
  OrbOptions o;
  o.n_features = std::max(1, static_cast<int>(std::lround(s.n_features * feature_ratio)));
  o.scale_factor = s.scale_factor;
  o.n_levels = s.n_levels;
  o.ini_th_fast = s.ini_th_fast;
  o.min_th_fast = s.min_th_fast;
  o.cell_size = s.cell_size;
  o.edge_threshold = s.edge_threshold;
  o.blur_sigma = s.blur_sigma;
  return o;
}

MatcherOptions matcher_options(const Settings& s) {
  return {s.th_high,      s.th_low,   s.check_orientation, s.histo_length,
          s.scale_factor, s.n_levels, s.max_view_angle_cos};
}

PoseOptimizerOptions pose_options(const Settings& s, int threads) {
  return {s.pose_rounds, s.pose_iterations, s.chi2_mono, s.chi2_stereo, s.robust_kernel, threads};
}

PnpOptions pnp_options(const Settings& s) {
  return {s.ransac_iterations, s.ransac_threshold, s.ransac_confidence, s.pnp_min_inliers};
}

// Drops matches to points that were culled since they were made.
void drop_bad_points(Frame& frame) {
  for (auto& p : frame.points)
    if (p && p->bad) p = nullptr;
}

}  // namespace

StereoSlam::StereoSlam(const Settings& settings, const StereoCamera& camera, std::uint64_t seed,
                       int threads)
    : s_(settings),
      camera_(camera),
      threads_(std::max(threads, 1)),
      rng_(seed),
      left_extractor_(orb_options(settings, 1.0)),
      right_extractor_(orb_options(settings, settings.right_features)),
      scales_(std::make_shared<const std::vector<double>>(left_extractor_.scales())) {}

Frame StereoSlam::make_frame(const cv::Mat& left, const cv::Mat& right, double time) {
  Frame frame;
  frame.id = next_frame_id_++;
  frame.time = time;
  frame.scales = scales_;
  ExtractedFeatures lf, rf;
  {
    StageTimer timer(stats_.time(Stage::extract));
    lf = left_extractor_.extract(left);
    rf = right_extractor_.extract(right);
  }
  {
    StageTimer timer(stats_.time(Stage::stereo));
    const StereoOptions so{s_.min_depth,  s_.min_disparity, s_.row_tolerance,     s_.stereo_th_orb,
                           s_.sad_window, s_.sad_search,    s_.sad_outlier_factor};
    auto stereo = match_stereo(lf.keypoints, lf.descriptors, lf.pyramid, rf.keypoints,
                               rf.descriptors, rf.pyramid, *scales_, camera_, so);
    frame.keypoints = std::move(lf.keypoints);
    frame.descriptors = std::move(lf.descriptors);
    frame.right_u = std::move(stereo.right_u);
    frame.depth = std::move(stereo.depth);
    frame.points.assign(frame.size(), nullptr);
    frame.outlier.assign(frame.size(), false);
    frame.grid.build(frame.keypoints, camera_.width, camera_.height);
    sum_stereo_ += stereo.matched;
  }
  sum_features_ += static_cast<double>(frame.size());
  return frame;
}

bool StereoSlam::initialise(Frame& frame) {
  int stereo = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) stereo += frame.has_stereo(i) ? 1 : 0;
  if (static_cast<int>(frame.size()) < s_.init_min_keypoints || stereo < s_.init_min_stereo)
    return false;
  map_.clear();
  local_keyframes_.clear();
  local_points_.clear();
  recent_points_.clear();
  auto kf = map_.add_keyframe(frame);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (!frame.has_stereo(i)) continue;
    auto point = map_.add_point(frame.unproject_world(i, camera_), *kf, i);
    map_.update_point(*point, s_.scale_factor, s_.n_levels);
    frame.points[i] = point;
  }
  reference_kf_ = kf;
  last_kf_frame_ = frame.id;
  local_keyframes_ = {kf};
  for (const auto& p : kf->points)
    if (p) local_points_.push_back(p);
  return true;
}

void StereoSlam::add_temporary_points(Frame& last) {
  // Close stereo keypoints of the last frame that have no map point get a point of their own for
  // this frame's motion-model matching only (ORB-SLAM2's "visual odometry" points).
  std::vector<std::pair<float, std::size_t>> by_depth;
  for (std::size_t i = 0; i < last.size(); ++i)
    if (last.has_stereo(i)) by_depth.emplace_back(last.depth[i], i);
  std::sort(by_depth.begin(), by_depth.end());
  const double close = s_.th_depth * camera_.baseline;
  int added = 0;
  for (const auto& [depth, i] : by_depth) {
    const bool has_point = last.points[i] && !last.points[i]->bad && !last.outlier[i];
    if (!has_point) {
      auto point = std::make_shared<MapPoint>();
      point->temporary = true;
      point->position = last.unproject_world(i, camera_);
      point->descriptor = last.descriptors[i];
      last.points[i] = point;
      last.outlier[i] = false;
    }
    ++added;
    if (depth > close && added > s_.kf_min_new_points) break;
  }
}

void StereoSlam::screen_with_ransac(Frame& frame) {
  std::vector<Correspondence> correspondences;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < frame.size(); ++i)
    if (frame.points[i]) {
      correspondences.push_back({frame.points[i]->position,
                                 {frame.keypoints[i].x, frame.keypoints[i].y},
                                 frame.scale(i)});
      index.push_back(i);
    }
  const auto result = pnp_ransac(correspondences, camera_, pnp_options(s_), rng_);
  if (!result) return;  // nothing trustworthy to screen with: leave it to the robust kernel
  for (std::size_t k = 0; k < index.size(); ++k)
    if (!result->inliers[k]) frame.points[index[k]] = nullptr;
}

bool StereoSlam::track_motion_model(Frame& frame) {
  add_temporary_points(last_frame_);
  const Eigen::Isometry3d predicted =
      s_.use_motion_model && has_velocity_ ? velocity_ * last_frame_.Tcw : last_frame_.Tcw;
  frame.Tcw = predicted;
  const auto mo = matcher_options(s_);
  int matches =
      match_last_frame(frame, last_frame_, camera_, s_.motion_window, s_.ratio_motion, mo);
  if (matches < s_.min_motion_matches) {
    std::fill(frame.points.begin(), frame.points.end(), nullptr);
    matches = match_last_frame(frame, last_frame_, camera_,
                               s_.motion_window * s_.motion_retry_factor, s_.ratio_motion, mo);
  }
  if (matches < s_.min_motion_matches) return false;
  if (s_.ransac_every_frame) screen_with_ransac(frame);
  const int inliers = optimize_pose(frame, camera_, pose_options(s_, threads_));
  int map_inliers = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (!frame.points[i]) continue;
    if (frame.outlier[i]) {
      frame.points[i] = nullptr;
      frame.outlier[i] = false;
    } else if (!frame.points[i]->temporary) {
      ++map_inliers;
    }
  }
  (void)map_inliers;
  return inliers >= 10;
}

bool StereoSlam::relocalise(Frame& frame) {
  std::vector<std::shared_ptr<MapPoint>> candidates;
  for (const auto& p : local_points_)
    if (!p->bad) candidates.push_back(p);
  if (candidates.empty())
    for (const auto& [id, p] : map_.points()) candidates.push_back(p);
  std::fill(frame.points.begin(), frame.points.end(), nullptr);
  const auto matches =
      match_exhaustive(frame, candidates, s_.ratio_relocalisation, matcher_options(s_));
  std::vector<Correspondence> correspondences;
  for (const auto& [i, point] : matches)
    correspondences.push_back(
        {point->position, {frame.keypoints[i].x, frame.keypoints[i].y}, frame.scale(i)});
  const auto result = pnp_ransac(correspondences, camera_, pnp_options(s_), rng_);
  if (!result) return false;
  frame.Tcw = result->Tcw;
  for (std::size_t k = 0; k < matches.size(); ++k)
    if (result->inliers[k]) frame.points[matches[k].first] = matches[k].second;
  const int inliers = optimize_pose(frame, camera_, pose_options(s_, threads_));
  if (inliers < s_.pnp_min_inliers) return false;
  for (std::size_t i = 0; i < frame.size(); ++i)
    if (frame.points[i] && frame.outlier[i]) frame.points[i] = nullptr;
  ++stats_.relocalisations;
  last_relocalisation_frame_ = frame.id;
  relocalised_recently_ = true;
  return true;
}

void StereoSlam::update_local_map(const Frame& frame) {
  // Keyframes that see the frame's points, most shared first, then their best neighbours.
  std::map<std::uint64_t, int> counts;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto& p = frame.points[i];
    if (!p || p->bad || p->temporary || frame.outlier[i]) continue;
    for (const auto& [id, obs] : p->observations) ++counts[id];
  }
  std::vector<std::pair<int, std::uint64_t>> order;
  for (const auto& [id, n] : counts) order.emplace_back(n, id);
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second > b.second);
  });
  const auto limit = static_cast<std::size_t>(s_.local_map_keyframes);
  std::vector<std::uint64_t> ids;
  std::set<std::uint64_t> chosen;
  for (const auto& [n, id] : order) {
    if (ids.size() >= limit) break;
    if (chosen.insert(id).second) ids.push_back(id);
  }
  for (std::size_t k = 0; k < ids.size() && ids.size() < limit; ++k) {
    const auto* kf = map_.keyframe(ids[k]);
    if (!kf) continue;
    for (const auto id : kf->best_covisible(10)) {
      if (ids.size() >= limit) break;
      if (chosen.insert(id).second) ids.push_back(id);
    }
  }
  local_keyframes_.clear();
  for (const auto id : ids)
    if (map_.keyframes().count(id)) local_keyframes_.push_back(map_.keyframes().at(id));
  if (!order.empty() && map_.keyframes().count(order.front().second))
    reference_kf_ = map_.keyframes().at(order.front().second);

  local_points_.clear();
  std::set<std::uint64_t> seen;
  for (const auto& kf : local_keyframes_)
    for (const auto& p : kf->points)
      if (p && !p->bad && seen.insert(p->id).second) local_points_.push_back(p);
}

int StereoSlam::track_local_map(Frame& frame) {
  update_local_map(frame);
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto& p = frame.points[i];
    if (!p) continue;
    if (p->bad) {
      frame.points[i] = nullptr;
      continue;
    }
    ++p->visible;
    p->last_seen_frame = frame.id;
  }
  match_local_map(frame, local_points_, camera_, s_.local_map_window, s_.ratio_local_map,
                  matcher_options(s_));
  optimize_pose(frame, camera_, pose_options(s_, threads_));
  int inliers = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    auto& p = frame.points[i];
    if (!p) continue;
    if (frame.outlier[i]) {
      p = nullptr;  // an outlier is no match; the keypoint may give a new point
      frame.outlier[i] = false;
      continue;
    }
    if (p->temporary) continue;
    ++p->found;
    ++inliers;
  }
  return inliers;
}

bool StereoSlam::need_keyframe(const Frame& frame, int inliers) const {
  const auto since = frame.id - last_kf_frame_;
  if (since >= static_cast<std::uint64_t>(s_.kf_max_frames)) return true;
  if (since < static_cast<std::uint64_t>(s_.kf_min_frames)) return false;
  const std::size_t kfs = map_.keyframes().size();
  int reference_matches = 0;
  if (reference_kf_ && !reference_kf_->bad) {
    const int min_obs = kfs <= 2 ? 2 : 3;
    for (const auto& p : reference_kf_->points)
      if (p && !p->bad && p->observation_count() >= min_obs) ++reference_matches;
  }
  int close_tracked = 0, close_untracked = 0;
  const double close = s_.th_depth * camera_.baseline;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (!frame.has_stereo(i) || frame.depth[i] >= close) continue;
    if (frame.points[i] && !frame.points[i]->temporary)
      ++close_tracked;
    else
      ++close_untracked;
  }
  const bool need_close =
      close_tracked < s_.kf_close_tracked && close_untracked > s_.kf_close_untracked;
  const double ratio = kfs < 2 ? 0.4 : s_.kf_tracked_ratio;
  return (inliers < ratio * reference_matches || need_close) && inliers > 15;
}

void StereoSlam::create_keyframe(Frame& frame) {
  std::shared_ptr<KeyFrame> kf;
  {
    StageTimer mapping_timer(stats_.time(Stage::mapping));
    kf = map_.add_keyframe(frame);
    for (std::size_t i = 0; i < frame.size(); ++i) {
      auto& p = frame.points[i];
      if (!p || p->temporary || p->bad) continue;
      if (p->observations.contains(kf->id)) continue;
      map_.add_observation(*p, *kf, i);
      map_.update_point(*p, s_.scale_factor, s_.n_levels);
    }
    // New points from stereo: every close one, and the nearest ones up to minNewPoints.
    std::vector<std::pair<float, std::size_t>> by_depth;
    for (std::size_t i = 0; i < frame.size(); ++i)
      if (frame.has_stereo(i)) by_depth.emplace_back(frame.depth[i], i);
    std::sort(by_depth.begin(), by_depth.end());
    const double close = s_.th_depth * camera_.baseline;
    int counted = 0;
    for (const auto& [depth, i] : by_depth) {
      auto& p = frame.points[i];
      if (!p || p->temporary || p->bad) {
        auto point = map_.add_point(frame.unproject_world(i, camera_), *kf, i);
        map_.update_point(*point, s_.scale_factor, s_.n_levels);
        p = point;
        recent_points_.push_back(point);
      }
      ++counted;
      if (depth > close && counted > s_.kf_min_new_points) break;
    }
    map_.update_connections(*kf);
    reference_kf_ = kf;
    last_kf_frame_ = frame.id;

    cull_points(*kf);
  }
  if (s_.local_ba) {
    StageTimer timer(stats_.time(Stage::local_ba));
    LocalBAOptions o;
    o.window = s_.ba_window;
    o.iterations = s_.ba_iterations;
    o.refine_iterations = s_.ba_refine_iterations;
    o.function_tolerance = s_.ba_function_tolerance;
    o.chi2_mono = s_.chi2_mono;
    o.chi2_stereo = s_.chi2_stereo;
    o.robust_kernel = s_.ba_kernel;
    o.scale_factor = s_.scale_factor;
    o.n_levels = s_.n_levels;
    o.threads = threads_;
    local_bundle_adjustment(map_, *kf, camera_, o);
    frame.Tcw = kf->Tcw;  // the frame is the keyframe: continue from the adjusted pose
  }
  {
    StageTimer timer(stats_.time(Stage::mapping));
    cull_keyframes(*kf);
    bound_map();
  }
  drop_bad_points(frame);
}

void StereoSlam::cull_points(const KeyFrame& newest) {
  std::vector<std::shared_ptr<MapPoint>> keep;
  for (auto& p : recent_points_) {
    if (p->bad) continue;
    const auto age = newest.id - p->first_keyframe;
    if (p->found_ratio() < s_.mp_min_found_ratio) {
      map_.erase_point(*p);
    } else if (age >= static_cast<std::uint64_t>(s_.mp_cull_age) &&
               p->observation_count() < s_.mp_min_observations) {
      map_.erase_point(*p);
    } else if (age < static_cast<std::uint64_t>(s_.mp_cull_age) + 1) {
      keep.push_back(p);  // still on probation
    }
  }
  recent_points_ = std::move(keep);
}

void StereoSlam::cull_keyframes(KeyFrame& newest) {
  const double close = s_.th_depth * camera_.baseline;
  for (const auto id : newest.best_covisible(SIZE_MAX)) {
    if (id == 0 || id == newest.id) continue;
    auto it = map_.keyframes().find(id);
    if (it == map_.keyframes().end()) continue;
    const auto kf = it->second;  // hold it while erasing
    int points = 0, redundant = 0;
    for (std::size_t i = 0; i < kf->points.size(); ++i) {
      const auto& p = kf->points[i];
      if (!p || p->bad) continue;
      if (kf->depth[i] > close || kf->depth[i] < 0) continue;
      ++points;
      if (p->observation_count() > s_.kf_redundant_observers) ++redundant;
    }
    if (points > 0 && redundant > s_.kf_redundant_ratio * points) map_.erase_keyframe(*kf);
  }
}

void StereoSlam::bound_map() {
  // Oldest keyframes go first; a point seen only by them goes with them. Keep the reference.
  while (map_.keyframes().size() > static_cast<std::size_t>(s_.map_max_keyframes)) {
    const auto oldest = map_.keyframes().begin()->second;
    if (oldest == reference_kf_) break;
    map_.erase_keyframe(*oldest);
  }
}

void StereoSlam::note_counts() {
  stats_.keyframes_in_map = map_.keyframes().size();
  stats_.points_in_map = map_.points().size();
  stats_.keyframes_created = map_.keyframes_created();
  stats_.points_created = map_.points_created();
  stats_.keyframes_peak = std::max(stats_.keyframes_peak, stats_.keyframes_in_map);
  stats_.points_peak = std::max(stats_.points_peak, stats_.points_in_map);
  const auto n = static_cast<double>(std::max<std::size_t>(stats_.frames, 1));
  stats_.mean_features = static_cast<std::size_t>(sum_features_ / n);
  stats_.mean_stereo = static_cast<std::size_t>(sum_stereo_ / n);
  stats_.mean_tracked = static_cast<std::size_t>(sum_tracked_ / n);
}

FrameResult StereoSlam::process(const cv::Mat& left, const cv::Mat& right, double time) {
  Frame frame = make_frame(left, right, time);
  ++stats_.frames;
  FrameResult result;
  const Eigen::Isometry3d predicted =
      !has_last_
          ? Eigen::Isometry3d::Identity()
          : (s_.use_motion_model && has_velocity_ ? velocity_ * last_frame_.Tcw : last_frame_.Tcw);
  bool tracked = false;
  int inliers = 0;
  {
    StageTimer timer(stats_.time(Stage::track));
    if (state_ == State::not_initialised) {
      frame.Tcw = predicted;
      tracked = initialise(frame);
      if (tracked) state_ = State::ok;
    } else {
      drop_bad_points(last_frame_);
      bool have_pose = state_ == State::ok && has_last_ && track_motion_model(frame);
      if (!have_pose) have_pose = relocalise(frame);
      if (have_pose) {
        inliers = track_local_map(frame);
        const bool after_relocalisation =
            relocalised_recently_ && frame.id <= last_relocalisation_frame_ + 1;
        tracked = inliers >= (after_relocalisation ? s_.min_inliers_relocalised : s_.min_inliers);
      }
      if (!tracked) {
        frame.Tcw = predicted;
        std::fill(frame.points.begin(), frame.points.end(), nullptr);
      }
    }
  }
  if (tracked) {
    lost_in_a_row_ = 0;
    if (state_ == State::ok && inliers > 0 && need_keyframe(frame, inliers)) create_keyframe(frame);
    sum_tracked_ += inliers;
    state_ = State::ok;
  } else {
    stats_.failed_frames.push_back(frame.id);
    ++lost_in_a_row_;
    state_ = State::lost;
    // Start a new map from this frame's stereo points at the predicted pose, so the trajectory
    // continues; if even that fails the next frames try again.
    if (initialise(frame)) {
      state_ = State::ok;
      stats_.reinitialised_frames.push_back(frame.id);
    }
    if (lost_in_a_row_ > static_cast<std::size_t>(s_.max_lost_frames)) {
      stats_.lost_beyond_recovery = true;
      result.lost_beyond_recovery = true;
    }
  }
  if (has_last_ && (tracked || state_ == State::ok))
    velocity_ = frame.Tcw * last_frame_.Tcw.inverse(), has_velocity_ = true;
  result.Twc = frame.Tcw.inverse();
  result.tracked = tracked;
  // Temporary points live for one frame only.
  for (auto& p : frame.points)
    if (p && p->temporary) p = nullptr;
  last_frame_ = std::move(frame);
  has_last_ = true;
  note_counts();
  return result;
}

}  // namespace slamtune::vo
