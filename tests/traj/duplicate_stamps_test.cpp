// Estimates with repeated timestamps (real SLAM output: 4 of 807 lines of an EuRoC run), read
// from files and evaluated as evo does: every pose is kept, each duplicate queries the nearest
// reference stamp again, and a duplicated stamp that is searched answers with its first pose
// (numpy's argmin). The expected pairs and RMSE below follow from that rule by hand.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "test_files.hpp"
#include "traj/ape.hpp"
#include "traj/rpe.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::traj {
namespace {

using ::testing::ElementsAre;
using testing::scratch_dir;
using testing::write_file;

const char* const kReference =
    "0 0 0 0 0 0 0 1\n"
    "1 1 0 0 0 0 0 1\n"
    "2 2 0 0 0 0 0 1\n"
    "3 3 0 0 0 0 0 1\n"
    "4 4 0 0 0 0 0 1\n"
    "5 5 0 0 0 0 0 1\n";

// Six poses, as many as the reference: evo then lets the estimate query. Stamp 2 and stamp
// 3.004 appear twice; 4.5 is 0.5 s from its nearest reference pose, beyond max_diff 0.01.
const char* const kEstimate =
    "1 1 0.1 0 0 0 0 1\n"
    "2 2 0.2 0 0 0 0 1\n"
    "2 2 -0.3 0 0 0 0 1\n"
    "3.004 3 0 0.4 0 0 0 1\n"
    "3.004 3 0 0 0 0 0 1\n"
    "4.5 4.5 0 0 0 0 0 1\n";

Trajectory read_quietly(const std::filesystem::path& file, bool drop) {
  ReadOptions options;
  options.drop_duplicate_stamps = drop;
  options.warn = [](const std::string&) {};
  return read_trajectory(file, options);
}

TEST(DuplicateStamps, EveryDuplicateQueriesTheReferenceAgainAsInEvo) {
  const auto dir = scratch_dir();
  const Trajectory ref = read_quietly(write_file(dir / "ref.tum", kReference), false);
  const Trajectory est = read_quietly(write_file(dir / "est.tum", kEstimate), false);
  ASSERT_EQ(est.size(), 6u);
  const ApeResult ape = evaluate_ape(ref, est);
  EXPECT_EQ(ape.n, 5u);
  EXPECT_THAT(ape.association.est, ElementsAre(0u, 1u, 2u, 3u, 4u));
  EXPECT_THAT(ape.association.ref, ElementsAre(1u, 2u, 2u, 3u, 3u));
  // Errors 0.1, 0.2, 0.3, 0.4, 0: rmse sqrt(0.30 / 5).
  EXPECT_NEAR(ape.stats.rmse, std::sqrt(0.06), 1e-12);
  EXPECT_NEAR(ape.stats.max, 0.4, 1e-12);
  EXPECT_NEAR(ape.stats.min, 0.0, 1e-12);
}

TEST(DuplicateStamps, DroppingKeepsTheFirstPoseOfEachStamp) {
  const auto dir = scratch_dir();
  const Trajectory ref = read_quietly(write_file(dir / "ref.tum", kReference), true);
  const Trajectory est = read_quietly(write_file(dir / "est.tum", kEstimate), true);
  ASSERT_EQ(est.size(), 4u);
  const ApeResult ape = evaluate_ape(ref, est);
  EXPECT_EQ(ape.n, 3u);
  EXPECT_THAT(ape.association.ref, ElementsAre(1u, 2u, 3u));
  // Errors 0.1, 0.2, 0.4: rmse sqrt(0.21 / 3).
  EXPECT_NEAR(ape.stats.rmse, std::sqrt(0.07), 1e-12);
}

// The reference is the longer side here and is searched: its stamp 1 appears twice, and the
// query 1.002 is matched with the first of the two (argmin's first minimum), not the second.
TEST(DuplicateStamps, ASearchedDuplicateAnswersWithItsFirstPose) {
  const auto dir = scratch_dir();
  const Trajectory ref = read_quietly(write_file(dir / "ref.tum",
                                                 "0 0 0 0 0 0 0 1\n"
                                                 "1 1 0 0 0 0 0 1\n"
                                                 "1 1 5 0 0 0 0 1\n"
                                                 "2 2 0 0 0 0 0 1\n"
                                                 "3 3 0 0 0 0 0 1\n"),
                                      false);
  const Trajectory est = read_quietly(write_file(dir / "est.tum",
                                                 "1.002 1 0 0 0 0 0 1\n"
                                                 "2.998 3 0 0 0 0 0 1\n"),
                                      false);
  const ApeResult ape = evaluate_ape(ref, est);
  EXPECT_THAT(ape.association.ref, ElementsAre(1u, 4u));
  EXPECT_NEAR(ape.stats.rmse, 0.0, 1e-12);  // the second pose of stamp 1 is 5 m away
}

// RPE runs over the associated pairs, duplicates included: between consecutive pairs (delta 1
// frame) the estimate moves as the reference does except around the duplicates.
TEST(DuplicateStamps, RpeUsesEveryAssociatedPair) {
  const auto dir = scratch_dir();
  const Trajectory ref = read_quietly(write_file(dir / "ref.tum", kReference), false);
  const Trajectory est = read_quietly(write_file(dir / "est.tum", kEstimate), false);
  const RpeResult kept = evaluate_rpe(ref, est);
  EXPECT_EQ(kept.n, 4u);  // 5 pairs -> 4 relative motions
  const Trajectory est_dropped = read_quietly(dir / "est.tum", true);
  const RpeResult dropped = evaluate_rpe(ref, est_dropped);
  EXPECT_EQ(dropped.n, 2u);
  // Relative translation errors with identity rotations are differences of position errors:
  // kept (0.1,0.1,0), (-0.5,0,0)... as y/z components: |(0,0.1,0)|, |(0,-0.5,0)|,
  // |(0,0.3,0.4)|, |(0,0,-0.4)| -> 0.1, 0.5, 0.5, 0.4.
  EXPECT_NEAR(kept.stats.rmse, std::sqrt((0.01 + 0.25 + 0.25 + 0.16) / 4.0), 1e-12);
  // dropped: pairs (1,2,3): |(0,0.1,0)|, |(0,-0.2,0.4)| -> 0.1, sqrt(0.2).
  EXPECT_NEAR(dropped.stats.rmse, std::sqrt((0.01 + 0.2) / 2.0), 1e-12);
}

}  // namespace
}  // namespace slamtune::traj
