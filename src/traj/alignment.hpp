#pragma once
// Aligning an estimate to its reference before measuring it, as evo does:
//   none    the estimate as it is;
//   se3     Umeyama rotation + translation (evo -a);
//   sim3    Umeyama rotation + translation + scale (evo -a -s): p' = s R p + t;
//   scale   the Umeyama scale alone, applied to positions about the origin (evo -s);
//   origin  the rigid motion that puts the first estimated pose on the first reference pose
//           (evo --align_origin): T = Q_0 P_0^-1.
// Umeyama works on the associated positions only (the first n_to_align pairs when given).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "traj/association.hpp"
#include "traj/trajectory.hpp"

namespace slamtune::traj {

enum class AlignmentType { none, se3, sim3, scale, origin };

AlignmentType parse_alignment(std::string_view text, const std::string& option = "--align");
std::string_view to_string(AlignmentType type);

// A similarity x -> scale * rotation * x + translation.
struct Alignment {
  AlignmentType type = AlignmentType::none;
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  // [[s R, t], [0 0 0 1]]
  Eigen::Matrix4d matrix() const;
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const {
    return scale * (rotation * p) + translation;
  }
  // The orientation part of an aligned pose (scale does not rotate).
  Eigen::Quaterniond apply(const Eigen::Quaterniond& q) const;
};

struct UmeyamaResult {
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  double scale = 1.0;
};

// Least-squares similarity (or rigid motion when !with_scale) taking `source` onto `target`
// (Umeyama 1991, with the Kabsch reflection fix). InputError "alignment" when the cross
// covariance has rank < 2: a static or straight-line trajectory, or fewer than 3 points, pins
// no rotation.
UmeyamaResult umeyama(std::span<const Eigen::Vector3d> source,
                      std::span<const Eigen::Vector3d> target, bool with_scale);

// The alignment of `est` onto `ref` over the associated pairs; `n_to_align` = 0 means all pairs,
// otherwise the first n (at most all).
Alignment compute_alignment(const Trajectory& ref, const Trajectory& est,
                            const Association& association, AlignmentType type,
                            std::size_t n_to_align = 0);

// Applies the alignment to every pose of `trajectory` (positions and orientations).
void apply_alignment(Trajectory& trajectory, const Alignment& alignment);

}  // namespace slamtune::traj
