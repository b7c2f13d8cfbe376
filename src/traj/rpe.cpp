#include "traj/rpe.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/input_error.hpp"
#include "traj/rotation_projection.hpp"

namespace slamtune::traj {

DeltaUnit parse_delta_unit(std::string_view text, const std::string& option) {
  std::string name(text);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (name == "frames" || name == "f") return DeltaUnit::frames;
  if (name == "meters" || name == "metres" || name == "m") return DeltaUnit::meters;
  throw InputError(option, 0, fmt::format("unknown delta unit '{}'; use frames or meters", text));
}

std::string_view to_string(DeltaUnit unit) {
  return unit == DeltaUnit::meters ? "meters" : "frames";
}

namespace {

IndexPairs consecutive(const std::vector<std::size_t>& ids) {
  IndexPairs pairs;
  for (std::size_t k = 1; k < ids.size(); ++k) pairs.emplace_back(ids[k - 1], ids[k]);
  return pairs;
}

IndexPairs pairs_by_frames(std::size_t n, std::size_t delta, bool all_pairs) {
  IndexPairs pairs;
  if (all_pairs) {
    for (std::size_t i = 0; i + delta < n; ++i) pairs.emplace_back(i, i + delta);
    return pairs;
  }
  std::vector<std::size_t> ids;
  for (std::size_t i = 0; i < n; i += delta) ids.push_back(i);
  return consecutive(ids);
}

IndexPairs pairs_by_path(const std::vector<Eigen::Vector3d>& positions, double delta,
                         double tolerance, bool all_pairs) {
  const std::size_t n = positions.size();
  if (!all_pairs) {
    std::vector<std::size_t> ids;
    double travelled = 0.0;
    for (std::size_t i = 1; i < n; ++i) {
      travelled += (positions[i] - positions[i - 1]).norm();
      if (travelled >= delta) {
        ids.push_back(i);
        travelled = 0.0;
      }
    }
    return consecutive(ids);
  }
  std::vector<double> distances(n, 0.0);
  for (std::size_t i = 1; i < n; ++i)
    distances[i] = distances[i - 1] + (positions[i] - positions[i - 1]).norm();
  IndexPairs pairs;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    // Closest distances[j] - distances[i] to delta over j > i; the differences grow with j, so
    // a binary search finds it; on a tie (or a run of equal distances) the first j wins, as
    // numpy's argmin.
    auto from_here = [&](std::size_t j) { return distances[j] - distances[i]; };
    std::size_t lo = i + 1, hi = n;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (from_here(mid) < delta)
        lo = mid + 1;
      else
        hi = mid;
    }
    std::size_t best = n;
    double best_error = 0.0;
    if (lo > i + 1) {
      best = lo - 1;
      best_error = std::abs(from_here(lo - 1) - delta);
    }
    if (lo < n) {
      const double error = std::abs(from_here(lo) - delta);
      if (best == n || error < best_error) {
        best = lo;
        best_error = error;
      }
    }
    // First of equal distances (no motion between them).
    while (best > i + 1 && from_here(best - 1) == from_here(best)) --best;
    if (best_error <= tolerance) pairs.emplace_back(i, best);
  }
  return pairs;
}

}  // namespace

IndexPairs select_pairs(const std::vector<Eigen::Vector3d>& positions, double delta, DeltaUnit unit,
                        bool all_pairs, double rel_tolerance) {
  if (!(delta > 0.0) || !std::isfinite(delta)) {
    throw InputError("--delta", 0, fmt::format("delta {} must be a positive number", delta));
  }
  if (unit == DeltaUnit::frames) {
    if (delta != std::floor(delta)) {
      throw InputError("--delta", 0,
                       fmt::format("delta {} frames is not a whole number of frames", delta));
    }
    return pairs_by_frames(positions.size(), static_cast<std::size_t>(delta), all_pairs);
  }
  return pairs_by_path(positions, delta, delta * rel_tolerance, all_pairs);
}

RpeResult evaluate_rpe(const Trajectory& ref, const Trajectory& est, const RpeOptions& options) {
  RpeResult result;
  result.association = associate(ref, est, options.association);
  const Association& assoc = result.association;
  result.alignment = compute_alignment(ref, est, assoc, options.alignment, options.n_to_align);
  const Alignment& align = result.alignment;

  // The associated, aligned estimate (positions and orientations), pair k = association k.
  const std::size_t n = assoc.count;
  std::vector<Eigen::Vector3d> est_positions(n);
  std::vector<Eigen::Quaterniond> est_orientations(n);
  const Eigen::Quaterniond align_rotation(align.rotation);
  for (std::size_t k = 0; k < n; ++k) {
    est_positions[k] = align.apply(est.positions[assoc.est_index(k)]);
    est_orientations[k] = align_rotation * est.orientations[assoc.est_index(k)];
  }
  if (options.pairs_from_reference) {
    std::vector<Eigen::Vector3d> ref_positions(n);
    for (std::size_t k = 0; k < n; ++k) ref_positions[k] = ref.positions[assoc.ref_index(k)];
    result.pairs = select_pairs(ref_positions, options.delta, options.unit, options.all_pairs,
                                options.rel_tolerance);
  } else {
    result.pairs = select_pairs(est_positions, options.delta, options.unit, options.all_pairs,
                                options.rel_tolerance);
  }
  if (result.pairs.empty()) {
    throw InputError("--delta", 0,
                     fmt::format("delta {} {} gives no pose pairs on this trajectory; use a "
                                 "smaller delta",
                                 options.delta, to_string(options.unit)));
  }

  std::vector<double> errors(result.pairs.size());
  const bool matrices =
      options.use_file_rotations && (ref.has_file_rotations() || est.has_file_rotations());
  for (std::size_t p = 0; p < result.pairs.size(); ++p) {
    const auto [i, j] = result.pairs[p];
    const std::size_t ri = assoc.ref_index(i), rj = assoc.ref_index(j);
    if (matrices) {
      // evo's arithmetic on the matrices as written: inverse [R^T, -R^T t], products as numpy.
      const Eigen::Matrix3d q_it = ref.rotation_matrix(ri).transpose();
      const Eigen::Matrix3d p_it =
          (align.rotation * est.rotation_matrix(assoc.est_index(i))).transpose();
      const Eigen::Matrix3d q_rel = q_it * ref.rotation_matrix(rj);
      const Eigen::Matrix3d p_rel = p_it * align.rotation * est.rotation_matrix(assoc.est_index(j));
      const Eigen::Vector3d q_rel_t = q_it * ref.positions[rj] - q_it * ref.positions[ri];
      const Eigen::Vector3d p_rel_t = p_it * est_positions[j] - p_it * est_positions[i];
      const Eigen::Matrix3d q_rel_inv = q_rel.transpose();
      if (options.relation == PoseRelation::translation) {
        errors[p] = (q_rel_inv * p_rel_t - q_rel_inv * q_rel_t).norm();
      } else {
        errors[p] = rotation_angle_markley(q_rel_inv * p_rel) * 180.0 / std::numbers::pi;
      }
      continue;
    }
    const Eigen::Quaterniond& q_i = ref.orientations[ri];
    const Eigen::Quaterniond& p_i = est_orientations[i];
    if (options.relation == PoseRelation::translation) {
      // |translation of E| = |t(P_i^-1 P_j) - t(Q_i^-1 Q_j)|: the outer rotation keeps norms.
      const Eigen::Vector3d ref_step = q_i.conjugate() * (ref.positions[rj] - ref.positions[ri]);
      const Eigen::Vector3d est_step = p_i.conjugate() * (est_positions[j] - est_positions[i]);
      errors[p] = (est_step - ref_step).norm();
    } else {
      const Eigen::Quaterniond ref_rel = q_i.conjugate() * ref.orientations[rj];
      const Eigen::Quaterniond est_rel = p_i.conjugate() * est_orientations[j];
      errors[p] = relative_angle(ref_rel, est_rel) * 180.0 / std::numbers::pi;
    }
  }
  result.n = errors.size();
  result.stats = compute_error_statistics(errors);
  if (options.keep_errors) result.errors = std::move(errors);
  return result;
}

nlohmann::ordered_json to_json(const RpeResult& result, const RpeOptions& options) {
  return nlohmann::ordered_json{{"n", result.n},
                                {"stats", to_json(result.stats)},
                                {"alignment", to_json(result.alignment)},
                                {"delta", options.delta},
                                {"unit", std::string(to_string(options.unit))},
                                {"all_pairs", options.all_pairs}};
}

}  // namespace slamtune::traj
