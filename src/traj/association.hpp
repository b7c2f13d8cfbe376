#pragma once
// Which reference pose each estimated pose is compared with.
//
// - By index (KITTI files, or whenever a side has no stamps): pose i with pose i; the counts
//   must be equal.
// - By time, evo's way (`associate_trajectories`): the shorter trajectory (the estimate when
//   both are equally long) queries the other for the nearest stamp after adding `offset` to the
//   estimate's stamps; a pair is kept when the difference is <= max_diff (default 0.01 s). Not
//   one-to-one: two queries may share a partner. Poses with equal stamps are all kept (evo keeps
//   them): each duplicated query is matched again, and a duplicated stamp that is searched
//   answers with its first pose (numpy's argmin).
// - By time, TUM's way (`associate.py`): every (ref, est) combination closer than max_diff
//   (strictly, default 0.02 s) is a candidate; candidates are taken greedily by increasing
//   difference, each pose used at most once; pairs come out in reference order. associate.py
//   keys poses by stamp, so of equal stamps only the last pose takes part.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "traj/trajectory.hpp"

namespace slamtune::traj {

enum class AssociationMethod { evo, tum };

struct AssociationOptions {
  AssociationMethod method = AssociationMethod::evo;
  double max_diff = -1.0;  // seconds; < 0 means the method's default (evo 0.01, TUM 0.02)
  double offset = 0.0;     // seconds, added to the estimate's stamps
  // Associate by index even when both sides carry stamps.
  bool force_index = false;
};

AssociationMethod parse_association_method(std::string_view text,
                                           const std::string& option = "--assoc");
double default_max_diff(AssociationMethod method);

// Index pairs, in the order evo reports them. `by_index` means pair k is (k, k) and the
// vectors are left empty (saves 16 bytes per pose on million-pose trajectories).
struct Association {
  bool by_index = false;
  std::size_t count = 0;
  std::vector<std::size_t> ref;
  std::vector<std::size_t> est;

  std::size_t ref_index(std::size_t k) const { return by_index ? k : ref[k]; }
  std::size_t est_index(std::size_t k) const { return by_index ? k : est[k]; }
};

// Pairs the poses of `ref` and `est` as described above. Both stamped -> by time (unless
// force_index); otherwise by index. InputError when index counts differ or no stamps match.
Association associate(const Trajectory& ref, const Trajectory& est,
                      const AssociationOptions& options = {});

// The associated sub-trajectories (copies), for callers that want plain equal-length pairs.
Trajectory associated_reference(const Trajectory& ref, const Association& association);
Trajectory associated_estimate(const Trajectory& est, const Association& association);

}  // namespace slamtune::traj
