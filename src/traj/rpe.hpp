#pragma once
// Relative pose error (RPE), as evo computes it: for pose pairs (i, j) the error pose
// E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) (Q reference, P estimate), reported as the norm of its
// translation (metres) or its rotation angle (degrees).
//
// Pairs are chosen on the estimate (after alignment), evo's defaults:
//   frames, consecutive:  (0, d), (d, 2d), ...
//   frames, all pairs:    (i, i + d) for every i
//   metres, consecutive:  walk along the path, emit an index each time the distance travelled
//                         since the last emitted index reaches d; pair consecutive indices
//                         (the first index is where d is first reached, not 0)
//   metres, all pairs:    for every i the j > i whose path distance from i is closest to d,
//                         kept when within d * rel_tolerance (default 10 %)

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "traj/ape.hpp"

namespace slamtune::traj {

enum class DeltaUnit { frames, meters };

DeltaUnit parse_delta_unit(std::string_view text, const std::string& option = "--unit");
std::string_view to_string(DeltaUnit unit);

struct RpeOptions {
  double delta = 1.0;
  DeltaUnit unit = DeltaUnit::frames;
  bool all_pairs = false;
  double rel_tolerance = 0.1;         // all-pairs metres mode only
  bool pairs_from_reference = false;  // choose pairs on the reference path instead
  PoseRelation relation = PoseRelation::translation;
  AlignmentType alignment = AlignmentType::none;
  std::size_t n_to_align = 0;
  AssociationOptions association{};
  bool keep_errors = true;
  // As ApeOptions::use_file_rotations: evo's matrix arithmetic on kept KITTI matrices.
  bool use_file_rotations = true;
};

using IndexPairs = std::vector<std::pair<std::size_t, std::size_t>>;

// Pair selection on a sequence of positions (the associated, aligned estimate), as above.
IndexPairs select_pairs(const std::vector<Eigen::Vector3d>& positions, double delta, DeltaUnit unit,
                        bool all_pairs, double rel_tolerance);

struct RpeResult {
  std::size_t n = 0;  // pose pairs compared
  ErrorStatistics stats;
  Alignment alignment;
  Association association;
  IndexPairs pairs;            // indices into the association (pair k = association entry k)
  std::vector<double> errors;  // per pair (when keep_errors)
};

RpeResult evaluate_rpe(const Trajectory& ref, const Trajectory& est,
                       const RpeOptions& options = {});

// Same shape as the APE object: {"n", "stats", "alignment"} plus {"delta", "unit", "all_pairs"}.
nlohmann::ordered_json to_json(const RpeResult& result, const RpeOptions& options);

}  // namespace slamtune::traj
