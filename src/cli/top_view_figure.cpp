#include "cli/top_view_figure.hpp"

namespace slamtune::cli {

void write_top_view_figure(const std::filesystem::path& file,
                           const std::vector<Eigen::Vector3d>& reference,
                           const std::vector<Eigen::Vector3d>& estimate,
                           std::span<const double> errors, const traj::TopViewOptions& options) {
  traj::plot_top_view(file, reference, estimate, errors, options);
}

}  // namespace slamtune::cli
