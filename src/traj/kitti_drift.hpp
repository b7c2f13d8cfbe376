#pragma once
// KITTI odometry devkit drift (evaluate_odometry.cpp): for segments starting every `step`
// frames with lengths 100, 200, ..., 800 m measured along the ground truth, the relative
// error E = (P_first^-1 P_last)^-1 (Q_first^-1 Q_last); translation error |t(E)| / length and
// rotation error angle(E) / length, averaged over all segments and per length. Poses are
// matched by index (equal counts). Computed in double precision; the devkit's float32 moves the
// KITTI-00 figures in the 4th-5th digit.

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "traj/trajectory.hpp"

namespace slamtune::traj {

struct DriftOptions {
  std::vector<double> lengths{100, 200, 300, 400, 500, 600, 700, 800};  // metres
  std::size_t step = 10;                                                // frames between starts
};

struct DriftSegment {
  std::size_t first_frame = 0;
  std::size_t last_frame = 0;
  double length = 0.0;
  double t_err = 0.0;  // metres per metre
  double r_err = 0.0;  // radians per metre
};

struct DriftPerLength {
  double length = 0.0;
  std::size_t segments = 0;
  double t_err_percent = 0.0;
  double r_err_deg_per_100m = 0.0;
};

struct DriftResult {
  double t_err_percent = 0.0;       // mean over all segments, %
  double r_err_deg_per_100m = 0.0;  // mean over all segments, degrees per 100 m
  std::size_t segments = 0;
  std::vector<DriftPerLength> per_length;  // lengths with at least one segment
  std::vector<DriftSegment> segment_errors;
};

// InputError when the pose counts differ or the ground truth is shorter than every length.
DriftResult evaluate_kitti_drift(const Trajectory& ref, const Trajectory& est,
                                 const DriftOptions& options = {});

// {"t_err_percent", "r_err_deg_per_100m", "segments",
//  "per_length": [{"length", "segments", "t_err_percent", "r_err_deg_per_100m"}]}
nlohmann::ordered_json to_json(const DriftResult& result);

}  // namespace slamtune::traj
