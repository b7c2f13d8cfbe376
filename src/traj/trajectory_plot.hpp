#pragma once
// Top view of a reference and an aligned estimate, the estimate coloured by its error (the
// `--plot` of `slamtune ape` and `rpe`). The view plane is the one the reference spans most: the
// axis with the smallest extent is taken as "up" (z for TUM/EuRoC, y for KITTI camera poses).

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "traj/trajectory.hpp"

namespace slamtune::traj {

struct TopViewOptions {
  std::string title;
  std::string error_label = "error [m]";
  // Long trajectories are thinned to about this many points (the figure stays small).
  std::size_t max_points = 20000;
};

// `estimate[k]` is the aligned estimated position paired with error `errors[k]`; `reference`
// is drawn in full as a dashed grey line. SVG or PNG by extension (InputError otherwise).
void plot_top_view(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>& reference,
                   const std::vector<Eigen::Vector3d>& estimate, std::span<const double> errors,
                   const TopViewOptions& options = {});

}  // namespace slamtune::traj
