#include "traj/kitti_drift.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/input_error.hpp"

namespace slamtune::traj {
namespace {

Eigen::Matrix4d pose_matrix(const Trajectory& t, std::size_t i) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = t.rotation_matrix(i);
  m.topRightCorner<3, 1>() = t.positions[i];
  return m;
}

// The devkit's lastFrameFromSegmentLength: the first frame whose distance exceeds the start's
// by more than `length`; n when there is none.
std::size_t last_frame(const std::vector<double>& distances, std::size_t first, double length) {
  const double target = distances[first] + length;
  const auto it = std::upper_bound(distances.begin() + static_cast<std::ptrdiff_t>(first),
                                   distances.end(), target);
  return static_cast<std::size_t>(it - distances.begin());
}

}  // namespace

DriftResult evaluate_kitti_drift(const Trajectory& ref, const Trajectory& est,
                                 const DriftOptions& options) {
  if (ref.size() != est.size()) {
    throw InputError("drift", 0,
                     fmt::format("the reference has {} poses and the estimate {}; the KITTI "
                                 "drift compares poses by index, so the counts must be equal",
                                 ref.size(), est.size()));
  }
  if (options.step == 0) throw InputError("drift", 0, "the segment step must be at least 1 frame");
  const std::size_t n = ref.size();
  const std::vector<double> distances = ref.cumulative_distances();

  DriftResult result;
  for (std::size_t first = 0; first < n; first += options.step) {
    for (const double length : options.lengths) {
      const std::size_t last = last_frame(distances, first, length);
      if (last >= n) continue;
      const Eigen::Matrix4d delta_ref = pose_matrix(ref, first).inverse() * pose_matrix(ref, last);
      const Eigen::Matrix4d delta_est = pose_matrix(est, first).inverse() * pose_matrix(est, last);
      const Eigen::Matrix4d error = delta_est.inverse() * delta_ref;
      const double d = 0.5 * (error(0, 0) + error(1, 1) + error(2, 2) - 1.0);
      const double r_err = std::acos(std::clamp(d, -1.0, 1.0));
      const double t_err = error.topRightCorner<3, 1>().norm();
      result.segment_errors.push_back({first, last, length, t_err / length, r_err / length});
    }
  }
  if (result.segment_errors.empty()) {
    throw InputError(
        "drift", 0,
        fmt::format("the reference path is {:.1f} m long, shorter than the shortest "
                    "segment ({} m); the KITTI drift needs a longer trajectory",
                    distances.empty() ? 0.0 : distances.back(),
                    *std::min_element(options.lengths.begin(), options.lengths.end())));
  }
  constexpr double kDegrees = 180.0 / std::numbers::pi;
  double t_sum = 0.0, r_sum = 0.0;
  for (const DriftSegment& s : result.segment_errors) {
    t_sum += s.t_err;
    r_sum += s.r_err;
  }
  result.segments = result.segment_errors.size();
  result.t_err_percent = 100.0 * t_sum / static_cast<double>(result.segments);
  result.r_err_deg_per_100m = 100.0 * kDegrees * r_sum / static_cast<double>(result.segments);
  for (const double length : options.lengths) {
    DriftPerLength summary;
    summary.length = length;
    double t = 0.0, r = 0.0;
    for (const DriftSegment& s : result.segment_errors) {
      if (s.length != length) continue;
      ++summary.segments;
      t += s.t_err;
      r += s.r_err;
    }
    if (summary.segments == 0) continue;
    summary.t_err_percent = 100.0 * t / static_cast<double>(summary.segments);
    summary.r_err_deg_per_100m = 100.0 * kDegrees * r / static_cast<double>(summary.segments);
    result.per_length.push_back(summary);
  }
  return result;
}

nlohmann::ordered_json to_json(const DriftResult& result) {
  nlohmann::ordered_json per_length = nlohmann::ordered_json::array();
  for (const DriftPerLength& p : result.per_length) {
    per_length.push_back({{"length", p.length},
                          {"segments", p.segments},
                          {"t_err_percent", p.t_err_percent},
                          {"r_err_deg_per_100m", p.r_err_deg_per_100m}});
  }
  return nlohmann::ordered_json{{"t_err_percent", result.t_err_percent},
                                {"r_err_deg_per_100m", result.r_err_deg_per_100m},
                                {"segments", result.segments},
                                {"per_length", per_length}};
}

}  // namespace slamtune::traj
