#pragma once
// Repeats that are copies. A target that gives the same trajectory for every seed (LIBVISO2 and
// many classical VO systems) makes 12 seeds one observation, not 12: counting them as 12 turns
// "better on this sequence" into p = 1e-7 from nothing, and a t-test over them divides by a
// spread of zero. So when a config's first two repeats on a sequence give bit-identical
// trajectories (equal digests, traj/trajectory_digest.hpp), the study treats the config as
// deterministic there: further repeats are not run, and its one value is the observation.
//
// Two repeats are enough to tell: with a seed that changes anything, two runs agree to the last
// bit only by a coincidence of about 2^-64 per pose.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "storage/storage.hpp"

namespace slamtune::method {

// The metric under which a run stores its trajectory's digest (target/run_scoring).
inline constexpr const char* kTrajectoryDigestMetric = "trajectory_digest";

// The digest a finished run stored; "" when it has none (a failed run, a target that wrote no
// trajectory, or a run stored by a slamtune before digests).
std::string stored_digest(const storage::RunResultRecord& result);

// Whether two repeats are copies of one observation: both have a digest and the digests agree.
bool repeats_are_copies(const std::string& first_digest, const std::string& second_digest);

// One finished run of a config, as the decisions that count repeats need it.
struct FinishedRun {
  std::optional<double> ate;  // nullopt: the run failed
  std::string digest;         // "" when unknown
  // What it cost, for a race on speed (issue 34): CPU seconds per frame; nullopt when unknown.
  std::optional<double> cost = std::nullopt;
};
// A config's finished runs: (sequence, repeat) -> run.
using FinishedRuns = std::map<std::pair<std::string, std::int64_t>, FinishedRun>;

// Whether `runs` holds repeats 0 and 1 of `sequence` and they are copies.
bool deterministic_on(const FinishedRuns& runs, const std::string& sequence);

// Seeds a config still needs on a sequence to give `repeats` observations' worth of runs: 2 while
// its first two repeats are not both known (they decide whether more are copies), then
// `repeats`, or 2 when those two were copies. With repeats < 2 nothing can be told: `repeats`.
std::size_t repeats_needed(const FinishedRuns& runs, const std::string& sequence,
                           std::size_t repeats);

}  // namespace slamtune::method
