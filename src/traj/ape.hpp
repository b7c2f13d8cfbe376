#pragma once
// Absolute pose error (APE / ATE): associate, align, then per pose the translation error
// |aligned est - ref| (metres) or the rotation angle of est^-1 * ref (degrees). The one call
// other layers use to score a run against ground truth:
//
//   auto result = slamtune::traj::evaluate_ape(ref, est, {.alignment = AlignmentType::sim3});
//   double ate = result.stats.rmse;

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "traj/alignment.hpp"
#include "traj/association.hpp"
#include "traj/error_statistics.hpp"
#include "traj/trajectory.hpp"

namespace slamtune::traj {

enum class PoseRelation { translation, angle_deg };

// "trans" (or "translation", "trans_part") and "angle_deg".
PoseRelation parse_pose_relation(std::string_view text, const std::string& option = "--relation");
std::string_view to_string(PoseRelation relation);

struct ApeOptions {
  AlignmentType alignment = AlignmentType::none;
  std::size_t n_to_align = 0;  // 0: all associated poses
  PoseRelation relation = PoseRelation::translation;
  AssociationOptions association{};
  bool keep_errors = true;  // per-pose error array in the result (for plots)
  // When a trajectory carries its file's rotation matrices (KITTI read with
  // keep_file_rotations), compute rotation errors from them with evo's arithmetic (inverse by
  // transpose, scipy's matrix-to-angle) so figures agree with evo to ~1e-12; false uses the
  // re-orthonormalised quaternions (differs from evo by ~1e-8 relative on KITTI-00).
  bool use_file_rotations = true;
};

struct ApeResult {
  std::size_t n = 0;  // associated pose pairs
  ErrorStatistics stats;
  Alignment alignment;
  Association association;
  std::vector<double> errors;  // per pair, in association order (when keep_errors)
};

ApeResult evaluate_ape(const Trajectory& ref, const Trajectory& est,
                       const ApeOptions& options = {});

// {"n": ..., "stats": {...}, "alignment": {"type": ..., "scale": ..., "T": [[4x4 rows]]}}
nlohmann::ordered_json to_json(const ApeResult& result);
nlohmann::ordered_json to_json(const Alignment& alignment);

// Rotation angle (radians, in [0, pi]) of a^-1 * b.
double relative_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace slamtune::traj
