#include "traj/alignment.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cctype>

#include "core/input_error.hpp"

namespace slamtune::traj {

AlignmentType parse_alignment(std::string_view text, const std::string& option) {
  std::string name(text);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (name == "none") return AlignmentType::none;
  if (name == "se3") return AlignmentType::se3;
  if (name == "sim3") return AlignmentType::sim3;
  if (name == "scale") return AlignmentType::scale;
  if (name == "origin") return AlignmentType::origin;
  throw InputError(
      option, 0, fmt::format("unknown alignment '{}'; use none, se3, sim3, scale or origin", text));
}

std::string_view to_string(AlignmentType type) {
  switch (type) {
    case AlignmentType::none:
      return "none";
    case AlignmentType::se3:
      return "se3";
    case AlignmentType::sim3:
      return "sim3";
    case AlignmentType::scale:
      return "scale";
    case AlignmentType::origin:
      return "origin";
  }
  return "none";
}

Eigen::Matrix4d Alignment::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation;
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Eigen::Quaterniond Alignment::apply(const Eigen::Quaterniond& q) const {
  return (Eigen::Quaterniond(rotation) * q).normalized();
}

namespace {

// Umeyama (1991) over n point pairs read through `source(i)` / `target(i)`, so associated
// poses are used in place: gathering 1,000,000 pairs into copies cost 48 MB of allocation and
// first-touch page faults.
template <typename Source, typename Target>
UmeyamaResult umeyama_pairs(std::size_t n, Source source, Target target, bool with_scale) {
  if (n < 3) {
    throw InputError("alignment", 0,
                     fmt::format("{} associated pose{}: Umeyama alignment needs at least 3 "
                                 "positions that are not on one line; use --align none or more "
                                 "poses",
                                 n, n == 1 ? "" : "s"));
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_y = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_x += source(i);
    mean_y += target(i);
  }
  mean_x *= inv_n;
  mean_y *= inv_n;
  double sigma_x = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d dx = source(i) - mean_x;
    const Eigen::Vector3d dy = target(i) - mean_y;
    sigma_x += dx.squaredNorm();
    cov.noalias() += dy * dx.transpose();
  }
  sigma_x *= inv_n;
  cov *= inv_n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();  // descending
  // Rank below 2 leaves a rotation about the line (or everything) undetermined. Relative to the
  // largest singular value, so the test does not depend on the units of the coordinates.
  const double threshold = std::max(d(0), 0.0) * 1e-12;
  if (!(d(0) > 0.0) || !(d(1) > threshold)) {
    throw InputError("alignment", 0,
                     "degenerate position covariance (rank < 2): the trajectory is static or "
                     "moves along a straight line, so no rotation can be estimated; use --align "
                     "none or origin, or evaluate a trajectory that turns");
  }
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2, 2) = -1.0;

  UmeyamaResult result;
  result.rotation = svd.matrixU() * s * svd.matrixV().transpose();
  result.scale = with_scale ? (d.asDiagonal() * s).trace() / sigma_x : 1.0;
  result.translation = mean_y - result.scale * (result.rotation * mean_x);
  return result;
}

}  // namespace

UmeyamaResult umeyama(std::span<const Eigen::Vector3d> source,
                      std::span<const Eigen::Vector3d> target, bool with_scale) {
  if (source.size() != target.size()) {
    throw InputError("alignment", 0, "source and target point counts differ");
  }
  return umeyama_pairs(
      source.size(), [&](std::size_t i) -> const Eigen::Vector3d& { return source[i]; },
      [&](std::size_t i) -> const Eigen::Vector3d& { return target[i]; }, with_scale);
}

Alignment compute_alignment(const Trajectory& ref, const Trajectory& est,
                            const Association& association, AlignmentType type,
                            std::size_t n_to_align) {
  Alignment alignment;
  alignment.type = type;
  if (type == AlignmentType::none) return alignment;
  if (association.count == 0) throw InputError("alignment", 0, "no associated poses to align");
  if (type == AlignmentType::origin) {
    // T = Q_0 P_0^-1, the inverse taken as [R^T, -R^T t] like evo (exact for a rotation; for a
    // kept file matrix the same arithmetic as evo).
    const std::size_t r0 = association.ref_index(0), e0 = association.est_index(0);
    const Eigen::Matrix3d ref_rotation = ref.rotation_matrix(r0);
    const Eigen::Matrix3d est_rotation_t = est.rotation_matrix(e0).transpose();
    alignment.rotation = ref_rotation * est_rotation_t;
    alignment.translation =
        ref_rotation * (-(est_rotation_t * est.positions[e0])) + ref.positions[r0];
    return alignment;
  }
  const std::size_t n =
      n_to_align == 0 ? association.count : std::min(n_to_align, association.count);
  UmeyamaResult result;
  if (association.by_index) {
    result = umeyama(std::span(est.positions.data(), n), std::span(ref.positions.data(), n),
                     type != AlignmentType::se3);
  } else {
    result = umeyama_pairs(
        n,
        [&](std::size_t k) -> const Eigen::Vector3d& { return est.positions[association.est[k]]; },
        [&](std::size_t k) -> const Eigen::Vector3d& { return ref.positions[association.ref[k]]; },
        type != AlignmentType::se3);
  }
  if (type == AlignmentType::scale) {
    alignment.scale = result.scale;  // evo -s alone: scale about the origin, nothing else
    return alignment;
  }
  alignment.scale = result.scale;
  alignment.rotation = result.rotation;
  alignment.translation = result.translation;
  return alignment;
}

void apply_alignment(Trajectory& trajectory, const Alignment& alignment) {
  if (alignment.type == AlignmentType::none) return;
  const Eigen::Quaterniond q(alignment.rotation);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    trajectory.positions[i] = alignment.apply(trajectory.positions[i]);
    trajectory.orientations[i] = (q * trajectory.orientations[i]).normalized();
  }
  for (auto& m : trajectory.file_rotations) m = alignment.rotation * m;
}

}  // namespace slamtune::traj
