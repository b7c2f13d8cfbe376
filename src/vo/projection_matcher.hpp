#pragma once
// Descriptor matching guided by geometry: map points projected into a frame are matched to the
// keypoints near their projection (ORB-SLAM2's SearchByProjection), and, for relocalisation,
// exhaustive matching of a frame's keypoints against a set of map points.

#include <memory>
#include <vector>

#include "vo/frame.hpp"
#include "vo/map.hpp"
#include "vo/stereo_camera.hpp"

namespace slamtune::vo {

struct MatcherOptions {
  int th_high = 100;
  int th_low = 50;
  bool check_orientation = true;
  int histo_length = 30;
  double scale_factor = 1.2;
  int n_levels = 8;
  double viewing_cos_limit = 0.5;
};

// Points of `last` (with its pose) projected into `current` at current.Tcw; window in px at
// level 0, times the keypoint's level scale. Returns new matches.
int match_last_frame(Frame& current, const Frame& last, const StereoCamera& camera, double window,
                     double ratio, const MatcherOptions& options);

// Local-map points not yet matched in `current`, projected at current.Tcw. Counts `visible` for
// points inside the frustum. Returns new matches.
int match_local_map(Frame& current, const std::vector<std::shared_ptr<MapPoint>>& points,
                    const StereoCamera& camera, double window, double ratio,
                    const MatcherOptions& options);

// Exhaustive descriptor matching of all keypoints of `frame` to `points` (TH_LOW and ratio test,
// one keypoint per point). Returns (keypoint index, point) pairs.
std::vector<std::pair<std::size_t, std::shared_ptr<MapPoint>>> match_exhaustive(
    const Frame& frame, const std::vector<std::shared_ptr<MapPoint>>& points, double ratio,
    const MatcherOptions& options);

}  // namespace slamtune::vo
