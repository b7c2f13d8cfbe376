// Invariants of the metrics that hold for any trajectory, checked on generated ones.
#include <gtest/gtest.h>

#include "test_files.hpp"
#include "traj/ape.hpp"
#include "traj/rpe.hpp"
#include "traj/trajectory_generator.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::traj {
namespace {

TrajectoryPair small_pair(std::uint64_t seed = 7) {
  GeneratorOptions options;
  options.poses = 600;
  options.seed = seed;
  return generate_trajectory_pair(options);
}

Eigen::Isometry3d some_rigid_motion() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, 0.5, -0.8).normalized()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(120.0, -45.0, 7.5);
  return t;
}

TEST(Invariants, ReferenceAgainstItselfIsZero) {
  const Trajectory ref = small_pair().reference;
  for (const AlignmentType type : {AlignmentType::none, AlignmentType::se3, AlignmentType::sim3,
                                   AlignmentType::scale, AlignmentType::origin}) {
    ApeOptions options;
    options.alignment = type;
    const ApeResult ape = evaluate_ape(ref, ref, options);
    EXPECT_EQ(ape.n, ref.size());
    EXPECT_LT(ape.stats.rmse, 1e-9) << to_string(type);
    EXPECT_NEAR(ape.alignment.scale, 1.0, 1e-12);
    options.relation = PoseRelation::angle_deg;
    EXPECT_LT(evaluate_ape(ref, ref, options).stats.max, 1e-6) << to_string(type);
  }
  EXPECT_LT(evaluate_rpe(ref, ref, {}).stats.max, 1e-12);
  EXPECT_LT(evaluate_rpe(ref, ref, {.delta = 50.0, .unit = DeltaUnit::meters}).stats.max, 1e-12);
}

TEST(Invariants, ScaledAndMovedCopyGivesInverseScaleAndZeroError) {
  const Trajectory ref = small_pair().reference;
  for (const double k : {0.25, 3.0}) {
    Trajectory est = ref;
    scale_positions_in_place(est, k);
    transform_in_place(est, some_rigid_motion());
    const ApeResult ape = evaluate_ape(ref, est, {.alignment = AlignmentType::sim3});
    EXPECT_NEAR(ape.alignment.scale, 1.0 / k, 1e-12);
    EXPECT_LT(ape.stats.rmse, 1e-9);
    // SE(3) alone cannot undo the scale.
    EXPECT_GT(evaluate_ape(ref, est, {.alignment = AlignmentType::se3}).stats.rmse, 1.0);
  }
}

TEST(Invariants, RigidMotionAlignedAwayBySe3AndOrigin) {
  const Trajectory ref = small_pair().reference;
  Trajectory est = ref;
  transform_in_place(est, some_rigid_motion());
  EXPECT_GT(evaluate_ape(ref, est, {}).stats.rmse, 10.0);
  EXPECT_LT(evaluate_ape(ref, est, {.alignment = AlignmentType::se3}).stats.rmse, 1e-9);
  EXPECT_LT(evaluate_ape(ref, est, {.alignment = AlignmentType::origin}).stats.rmse, 1e-9);
  ApeOptions angle{.alignment = AlignmentType::se3, .relation = PoseRelation::angle_deg};
  EXPECT_LT(evaluate_ape(ref, est, angle).stats.max, 1e-6);
}

TEST(Invariants, RpeUnchangedByRigidMotionOfTheEstimate) {
  const TrajectoryPair pair = small_pair();
  Trajectory moved = pair.estimate;
  transform_in_place(moved, some_rigid_motion());
  for (const RpeOptions& options :
       {RpeOptions{}, RpeOptions{.delta = 10.0, .all_pairs = true},
        RpeOptions{.delta = 25.0, .unit = DeltaUnit::meters},
        RpeOptions{.delta = 25.0, .unit = DeltaUnit::meters, .all_pairs = true},
        RpeOptions{.delta = 5.0, .relation = PoseRelation::angle_deg}}) {
    const RpeResult a = evaluate_rpe(pair.reference, pair.estimate, options);
    const RpeResult b = evaluate_rpe(pair.reference, moved, options);
    ASSERT_EQ(a.n, b.n);
    EXPECT_GT(a.stats.rmse, 0.0);
    EXPECT_NEAR(a.stats.rmse, b.stats.rmse, 1e-9 * a.stats.rmse + 1e-12);
    EXPECT_NEAR(a.stats.max, b.stats.max, 1e-9 * a.stats.max + 1e-12);
  }
}

TEST(Invariants, TumAndKittiFilesOfTheSamePosesAgree) {
  const auto dir = testing::scratch_dir();
  const TrajectoryPair pair = small_pair();
  write_tum(pair.reference, dir / "ref.tum");
  write_tum(pair.estimate, dir / "est.tum");
  write_kitti(pair.reference, dir / "ref.kitti");
  write_kitti(pair.estimate, dir / "est.kitti");
  const Trajectory ref_tum = read_trajectory(dir / "ref.tum");
  const Trajectory est_tum = read_trajectory(dir / "est.tum");
  ReadOptions keep;
  keep.keep_file_rotations = true;
  const Trajectory ref_kitti = read_trajectory(dir / "ref.kitti", keep);
  const Trajectory est_kitti = read_trajectory(dir / "est.kitti", keep);
  for (const AlignmentType type : {AlignmentType::none, AlignmentType::se3, AlignmentType::sim3}) {
    const ApeResult tum = evaluate_ape(ref_tum, est_tum, {.alignment = type});
    const ApeResult kitti = evaluate_ape(ref_kitti, est_kitti, {.alignment = type});
    EXPECT_EQ(tum.n, kitti.n);
    EXPECT_NEAR(tum.stats.rmse, kitti.stats.rmse, 1e-12 * tum.stats.rmse);
    EXPECT_NEAR(tum.stats.median, kitti.stats.median, 1e-12 * tum.stats.median);
  }
  const RpeResult rpe_tum =
      evaluate_rpe(ref_tum, est_tum, {.delta = 20.0, .unit = DeltaUnit::meters});
  const RpeResult rpe_kitti =
      evaluate_rpe(ref_kitti, est_kitti, {.delta = 20.0, .unit = DeltaUnit::meters});
  EXPECT_EQ(rpe_tum.n, rpe_kitti.n);
  EXPECT_NEAR(rpe_tum.stats.rmse, rpe_kitti.stats.rmse, 1e-10 * rpe_tum.stats.rmse);
  const ApeOptions angle{.alignment = AlignmentType::se3, .relation = PoseRelation::angle_deg};
  EXPECT_NEAR(evaluate_ape(ref_tum, est_tum, angle).stats.rmse,
              evaluate_ape(ref_kitti, est_kitti, angle).stats.rmse, 1e-9);
}

TEST(Invariants, NToAlignUsesOnlyTheFirstPoses) {
  const TrajectoryPair pair = small_pair();
  const ApeResult all =
      evaluate_ape(pair.reference, pair.estimate, {.alignment = AlignmentType::sim3});
  const ApeResult first = evaluate_ape(pair.reference, pair.estimate,
                                       {.alignment = AlignmentType::sim3, .n_to_align = 100});
  EXPECT_EQ(first.n, all.n);  // errors still over every pose
  EXPECT_NE(first.alignment.scale, all.alignment.scale);
  EXPECT_GE(first.stats.rmse, all.stats.rmse);  // Umeyama on all poses minimises the rmse
  // Aligning on exactly the first 100 equals aligning the first 100 on their own.
  const Trajectory ref100 = pair.reference.slice(0, 100), est100 = pair.estimate.slice(0, 100);
  const ApeResult own = evaluate_ape(ref100, est100, {.alignment = AlignmentType::sim3});
  EXPECT_NEAR(own.alignment.scale, first.alignment.scale, 1e-12);
}

TEST(Invariants, ScaleOnlyAlignmentKeepsRotationAndTranslation) {
  const TrajectoryPair pair = small_pair();
  const ApeResult r =
      evaluate_ape(pair.reference, pair.estimate, {.alignment = AlignmentType::scale});
  EXPECT_TRUE(r.alignment.rotation.isIdentity(0.0));
  EXPECT_TRUE(r.alignment.translation.isZero(0.0));
  const ApeResult sim3 =
      evaluate_ape(pair.reference, pair.estimate, {.alignment = AlignmentType::sim3});
  EXPECT_EQ(r.alignment.scale, sim3.alignment.scale);  // the Sim(3) scale, applied alone
}

}  // namespace
}  // namespace slamtune::traj
