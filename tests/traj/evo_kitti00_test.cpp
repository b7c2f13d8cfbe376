// Every figure of ../shared/testdata/evo-kitti00/README.md (computed with evo 1.36.5),
// reproduced to a relative 1e-9 (APE/RPE) or 1e-3 (KITTI devkit drift).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_files.hpp"
#include "traj/ape.hpp"
#include "traj/kitti_drift.hpp"
#include "traj/rpe.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::traj {
namespace {

// Relative agreement to `tolerance`.
void expect_relative(double actual, double expected, double tolerance) {
  EXPECT_NEAR(actual, expected, std::abs(expected) * tolerance)
      << "relative difference " << (actual - expected) / expected;
}

// For figures the README prints with only `decimals` decimals: relative 1e-9, or half a unit
// of the last printed digit when that is coarser (a rounded figure cannot say more).
void expect_printed(double actual, double expected, int decimals) {
  const double half_unit = 0.5 * std::pow(10.0, -decimals);
  EXPECT_NEAR(actual, expected, std::max(std::abs(expected) * 1e-9, half_unit))
      << "relative difference " << (actual - expected) / expected;
}

class EvoKitti00 : public ::testing::Test {
 protected:
  void SetUp() override {
    SLAMTUNE_REQUIRE_KITTI00();
    const auto dir = testing::kitti00_dir();
    // The matrices as written are kept, as the CLI does: evo computes rotations from them.
    ReadOptions keep;
    keep.format = TrajectoryFormat::kitti;
    keep.keep_file_rotations = true;
    gt_ = read_trajectory(dir / "KITTI_00_gt.txt", keep);
    orb_ = read_trajectory(dir / "KITTI_00_ORB.txt", keep);
    sptam_ = read_trajectory(dir / "KITTI_00_SPTAM.txt", keep);
  }
  Trajectory gt_, orb_, sptam_;
};

TEST_F(EvoKitti00, ApeOrbUnaligned) {
  const ApeResult r = evaluate_ape(gt_, orb_, {.alignment = AlignmentType::none});
  EXPECT_EQ(r.n, 4541u);
  expect_relative(r.stats.rmse, 7.790288882656827, 1e-9);
  expect_relative(r.stats.mean, 7.01175040166684, 1e-9);
  expect_relative(r.stats.median, 6.801631674560281, 1e-9);
  expect_relative(r.stats.std, 3.3946954473076767, 1e-9);
  expect_relative(r.stats.min, 4.000000055511189e-09, 1e-9);
  expect_relative(r.stats.max, 13.45850880738189, 1e-9);
  expect_relative(r.stats.sse, 275586.9365744946, 1e-9);
}

// `slamtune ape` reads translation-only evaluations positions-only: the same evo figures.
TEST_F(EvoKitti00, ApeOrbSim3FromPositionsOnlyReads) {
  ReadOptions positions;
  positions.format = TrajectoryFormat::kitti;
  positions.positions_only = true;
  const auto dir = testing::kitti00_dir();
  const Trajectory gt = read_trajectory(dir / "KITTI_00_gt.txt", positions);
  const Trajectory orb = read_trajectory(dir / "KITTI_00_ORB.txt", positions);
  const ApeResult r = evaluate_ape(gt, orb, {.alignment = AlignmentType::sim3});
  expect_relative(r.alignment.scale, 1.004698076452663, 1e-9);
  expect_relative(r.stats.rmse, 0.9377090736114021, 1e-9);
  EXPECT_THROW(evaluate_ape(gt, orb, {.relation = PoseRelation::angle_deg}), std::invalid_argument);
}

TEST_F(EvoKitti00, ApeOrbSe3) {
  const ApeResult r = evaluate_ape(gt_, orb_, {.alignment = AlignmentType::se3});
  EXPECT_EQ(r.n, 4541u);
  EXPECT_EQ(r.alignment.scale, 1.0);
  expect_relative(r.stats.rmse, 1.3034497145650565, 1e-9);
  expect_relative(r.stats.mean, 1.1569971285390057, 1e-9);
  expect_relative(r.stats.median, 1.065624769555858, 1e-9);
  expect_relative(r.stats.std, 0.6002822693968419, 1e-9);
  expect_relative(r.stats.min, 0.06931322021481341, 1e-9);
  expect_relative(r.stats.max, 3.587949120678979, 1e-9);
  expect_relative(r.stats.sse, 7715.073440293161, 1e-9);
}

TEST_F(EvoKitti00, ApeOrbSim3) {
  const ApeResult r = evaluate_ape(gt_, orb_, {.alignment = AlignmentType::sim3});
  expect_relative(r.alignment.scale, 1.004698076452663, 1e-9);
  expect_relative(r.stats.rmse, 0.9377090736114021, 1e-9);
  expect_relative(r.stats.mean, 0.8726926319693074, 1e-9);
  expect_relative(r.stats.median, 0.8446910134862976, 1e-9);
  expect_relative(r.stats.std, 0.34308290082666193, 1e-9);
  expect_relative(r.stats.min, 0.17951466688000844, 1e-9);
  expect_relative(r.stats.max, 2.6934998636134546, 1e-9);
  expect_relative(r.stats.sse, 3992.8936108752523, 1e-9);
}

TEST_F(EvoKitti00, ApeSptamSe3) {
  const ApeResult r = evaluate_ape(gt_, sptam_, {.alignment = AlignmentType::se3});
  expect_relative(r.stats.rmse, 3.738487907582613, 1e-9);
  expect_relative(r.stats.mean, 3.4909766330848684, 1e-9);
  expect_relative(r.stats.median, 3.6425846417432637, 1e-9);
  expect_relative(r.stats.std, 1.3376748418045645, 1e-9);
  expect_relative(r.stats.min, 0.694787347406252, 1e-9);
  expect_relative(r.stats.max, 7.7689774065713175, 1e-9);
  expect_relative(r.stats.sse, 63466.34122337722, 1e-9);
}

// Figures the README gives with 9-10 significant digits: compared to those digits.
TEST_F(EvoKitti00, ApeShortFigures) {
  const ApeResult sptam_sim3 = evaluate_ape(gt_, sptam_, {.alignment = AlignmentType::sim3});
  expect_printed(sptam_sim3.alignment.scale, 1.004526552, 9);
  expect_printed(sptam_sim3.stats.rmse, 3.635293564, 9);
  const ApeResult sptam_none = evaluate_ape(gt_, sptam_, {.alignment = AlignmentType::none});
  expect_printed(sptam_none.stats.rmse, 9.224541737, 9);
  const ApeResult orb_scale = evaluate_ape(gt_, orb_, {.alignment = AlignmentType::scale});
  expect_printed(orb_scale.stats.rmse, 7.380185517, 9);
  const ApeResult orb_angle = evaluate_ape(
      gt_, orb_, {.alignment = AlignmentType::se3, .relation = PoseRelation::angle_deg});
  expect_printed(orb_angle.stats.rmse, 0.756300514, 9);
}

}  // namespace
}  // namespace slamtune::traj

namespace slamtune::traj {
namespace {

TEST_F(EvoKitti00, RpeOneFrame) {
  const RpeResult orb = evaluate_rpe(gt_, orb_, {});
  EXPECT_EQ(orb.n, 4540u);
  expect_printed(orb.stats.rmse, 0.028120377, 9);
  const RpeResult sptam = evaluate_rpe(gt_, sptam_, {});
  EXPECT_EQ(sptam.n, 4540u);
  expect_printed(sptam.stats.rmse, 0.034919368, 9);
}

TEST_F(EvoKitti00, RpeTenMetres) {
  const RpeResult orb = evaluate_rpe(gt_, orb_, {.delta = 10.0, .unit = DeltaUnit::meters});
  EXPECT_EQ(orb.n, 353u);
  expect_relative(orb.stats.rmse, 0.22626134329310163, 1e-9);
  const RpeResult sptam = evaluate_rpe(gt_, sptam_, {.delta = 10.0, .unit = DeltaUnit::meters});
  EXPECT_EQ(sptam.n, 355u);
  expect_relative(sptam.stats.rmse, 0.27607109043606004, 1e-9);
}

}  // namespace
}  // namespace slamtune::traj

namespace slamtune::traj {
namespace {

// Without the file's matrices (re-orthonormalised rotations only) the rotation-dependent
// figures move by ~1e-7 relative: the size of the KITTI files' rounding, not an error.
TEST_F(EvoKitti00, ReorthonormalisedRotationsStayClose) {
  RpeOptions options;
  options.use_file_rotations = false;
  const RpeResult orb = evaluate_rpe(gt_, orb_, options);
  expect_relative(orb.stats.rmse, 0.028120377017, 1e-6);
  EXPECT_GT(std::abs(orb.stats.rmse / 0.028120377017 - 1.0), 1e-9);
}

}  // namespace
}  // namespace slamtune::traj

namespace slamtune::traj {
namespace {

TEST_F(EvoKitti00, KittiDevkitDrift) {
  const DriftResult orb = evaluate_kitti_drift(gt_, orb_);
  EXPECT_EQ(orb.segments, 3283u);
  // README: 0.6997 % and 0.0025336 deg/m (float32, as the devkit), 0.699729 % and 0.0025333
  // deg/m in float64; both within 1e-3.
  expect_relative(orb.t_err_percent, 0.6997, 1e-3);
  expect_relative(orb.t_err_percent, 0.699729, 1e-3);
  expect_relative(orb.r_err_deg_per_100m, 0.25336, 1e-3);
  expect_relative(orb.r_err_deg_per_100m, 0.25333, 1e-3);
  const std::vector<std::pair<std::size_t, double>> per_length{
      {445, 1.0091}, {431, 0.8744}, {424, 0.7809}, {416, 0.7189},
      {408, 0.6553}, {399, 0.5720}, {385, 0.4926}, {375, 0.4159}};
  ASSERT_EQ(orb.per_length.size(), per_length.size());
  for (std::size_t i = 0; i < per_length.size(); ++i) {
    EXPECT_EQ(orb.per_length[i].length, 100.0 * static_cast<double>(i + 1));
    EXPECT_EQ(orb.per_length[i].segments, per_length[i].first);
    expect_relative(orb.per_length[i].t_err_percent, per_length[i].second, 1e-3);
  }
  const DriftResult sptam = evaluate_kitti_drift(gt_, sptam_);
  expect_relative(sptam.t_err_percent, 1.4870, 1e-3);
  expect_relative(sptam.r_err_deg_per_100m, 0.55773, 1e-3);
}

}  // namespace
}  // namespace slamtune::traj
