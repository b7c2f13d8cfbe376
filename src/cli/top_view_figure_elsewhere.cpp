#include <stdexcept>

#include "cli/top_view_figure.hpp"

namespace slamtune::cli {

void write_top_view_figure(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>&,
                           const std::vector<Eigen::Vector3d>&, std::span<const double>,
                           const traj::TopViewOptions&) {
  throw std::logic_error("cannot draw " + file.string() +
                         ": figures are drawn by slamtune-full, and this call was not handed to "
                         "it (report this as a bug)");
}

}  // namespace slamtune::cli
