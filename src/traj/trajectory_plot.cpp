#include "traj/trajectory_plot.hpp"

#include <algorithm>

#include "core/input_error.hpp"
#include "plot/figure.hpp"

namespace slamtune::traj {

void plot_top_view(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>& reference,
                   const std::vector<Eigen::Vector3d>& estimate, std::span<const double> errors,
                   const TopViewOptions& options) {
  if (estimate.size() != errors.size()) {
    throw InputError("plot", 0, "one error per estimated position is needed");
  }
  // Up axis: the smallest extent of the reference.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& p : reference) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Index up = 2;
  (hi - lo).minCoeff(&up);
  const int a = up == 0 ? 1 : 0;
  const int b = up == 2 ? 1 : 2;
  static const char* const kNames[] = {"x [m]", "y [m]", "z [m]"};

  auto thin = [&](std::size_t n) {
    return std::max<std::size_t>(1, n / std::max<std::size_t>(1, options.max_points));
  };
  std::vector<double> rx, ry, ex, ey, ev;
  const std::size_t ref_step = thin(reference.size());
  for (std::size_t i = 0; i < reference.size(); i += ref_step) {
    rx.push_back(reference[i](a));
    ry.push_back(reference[i](b));
  }
  const std::size_t est_step = thin(estimate.size());
  for (std::size_t i = 0; i < estimate.size(); i += est_step) {
    ex.push_back(estimate[i](a));
    ey.push_back(estimate[i](b));
    ev.push_back(errors[i]);
  }

  plot::Figure figure(900, 760);
  plot::Axes& axes = figure.axes();
  axes.set_title(options.title);
  axes.set_xlabel(kNames[a]);
  axes.set_ylabel(kNames[b]);
  axes.set_equal_aspect(true);
  axes.line(rx, ry, {.color = plot::kGray, .width = 1.2, .dashed = true}, "reference");
  axes.colored_line(ex, ey, ev, {.label = options.error_label, .width = 2.0});
  axes.legend();
  figure.save(file);
}

}  // namespace slamtune::traj
