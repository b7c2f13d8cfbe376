#pragma once
// The figure of `ape --plot` and `rpe --plot`, behind a link-time seam: the lean `slamtune`
// must not reference cairo, or the loader would map cairo, X11 and fontconfig at every start.
// Defined twice: top_view_figure.cpp draws it (linked into slamtune-full);
// top_view_figure_elsewhere.cpp is linked into the lean program, which hands every --plot call
// to slamtune-full before parsing, so it is reached only if that hand-over is broken.

#include <Eigen/Core>
#include <filesystem>
#include <span>
#include <vector>

#include "traj/trajectory_plot.hpp"

namespace slamtune::cli {

void write_top_view_figure(const std::filesystem::path& file,
                           const std::vector<Eigen::Vector3d>& reference,
                           const std::vector<Eigen::Vector3d>& estimate,
                           std::span<const double> errors, const traj::TopViewOptions& options);

}  // namespace slamtune::cli
