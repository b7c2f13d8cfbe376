#include "traj/ape.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/input_error.hpp"
#include "traj/rotation_projection.hpp"

namespace slamtune::traj {

PoseRelation parse_pose_relation(std::string_view text, const std::string& option) {
  std::string name(text);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (name == "trans" || name == "translation" || name == "trans_part")
    return PoseRelation::translation;
  if (name == "angle_deg") return PoseRelation::angle_deg;
  throw InputError(option, 0,
                   fmt::format("unknown pose relation '{}'; use trans or angle_deg", text));
}

std::string_view to_string(PoseRelation relation) {
  return relation == PoseRelation::angle_deg ? "angle_deg" : "trans";
}

double relative_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.conjugate() * b;
  // atan2 form: accurate for tiny angles, where acos(w) loses half the digits.
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

ApeResult evaluate_ape(const Trajectory& ref, const Trajectory& est, const ApeOptions& options) {
  const bool needs_rotations =
      options.relation == PoseRelation::angle_deg || options.alignment == AlignmentType::origin;
  if (needs_rotations && (!ref.has_orientations() || !est.has_orientations())) {
    throw std::invalid_argument(
        "rotation errors and origin alignment need orientations; the trajectories were read "
        "positions-only");
  }
  ApeResult result;
  result.association = associate(ref, est, options.association);
  const Association& assoc = result.association;
  result.n = assoc.count;
  result.alignment = compute_alignment(ref, est, assoc, options.alignment, options.n_to_align);
  const Alignment& align = result.alignment;

  std::vector<double> errors(assoc.count);
  if (options.relation == PoseRelation::translation) {
    for (std::size_t k = 0; k < assoc.count; ++k) {
      const Eigen::Vector3d p = align.apply(est.positions[assoc.est_index(k)]);
      errors[k] = (p - ref.positions[assoc.ref_index(k)]).norm();
    }
  } else if (options.use_file_rotations && (ref.has_file_rotations() || est.has_file_rotations())) {
    // evo: E = (A M_est)^-1 M_ref with the inverse as a transpose, angle as scipy computes it.
    for (std::size_t k = 0; k < assoc.count; ++k) {
      const Eigen::Matrix3d est_rotation = align.rotation * est.rotation_matrix(assoc.est_index(k));
      const Eigen::Matrix3d e = est_rotation.transpose() * ref.rotation_matrix(assoc.ref_index(k));
      errors[k] = rotation_angle_markley(e) * 180.0 / std::numbers::pi;
    }
  } else {
    const Eigen::Quaterniond r(align.rotation);
    for (std::size_t k = 0; k < assoc.count; ++k) {
      const Eigen::Quaterniond q = r * est.orientations[assoc.est_index(k)];
      errors[k] =
          relative_angle(q, ref.orientations[assoc.ref_index(k)]) * 180.0 / std::numbers::pi;
    }
  }
  result.stats = compute_error_statistics(errors);
  if (options.keep_errors) result.errors = std::move(errors);
  return result;
}

nlohmann::ordered_json to_json(const Alignment& alignment) {
  const Eigen::Matrix4d m = alignment.matrix();
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return nlohmann::ordered_json{
      {"type", std::string(to_string(alignment.type))}, {"scale", alignment.scale}, {"T", rows}};
}

nlohmann::ordered_json to_json(const ApeResult& result) {
  return nlohmann::ordered_json{
      {"n", result.n}, {"stats", to_json(result.stats)}, {"alignment", to_json(result.alignment)}};
}

}  // namespace slamtune::traj
