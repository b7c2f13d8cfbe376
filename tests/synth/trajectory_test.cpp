// The car's motion: first pose identity, ~10 m/s, smooth, small attitude motions, loops close.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "synth/street_layout.hpp"
#include "synth/vehicle_trajectory.hpp"

namespace slamtune::synth {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double yaw_of(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d forward = pose.linear().col(2);
  return std::atan2(forward.x(), forward.z());
}

class EveryKind : public ::testing::TestWithParam<TrajectoryKind> {};

TEST_P(EveryKind, StartsAtIdentityAndDrivesAboutTenMetresPerSecondSmoothly) {
  const VehicleTrajectory trajectory(GetParam(), 400, 5);
  EXPECT_TRUE(trajectory.relative_pose(0).isApprox(Eigen::Isometry3d::Identity(), 0.0));
  double length = 0.0;
  double previous_step = -1.0;
  for (int i = 1; i < trajectory.frames(); ++i) {
    const Eigen::Isometry3d a = trajectory.relative_pose(i - 1);
    const Eigen::Isometry3d b = trajectory.relative_pose(i);
    const double step = (b.translation() - a.translation()).norm();
    ASSERT_GT(step, 0.75) << "frame " << i;  // 7.5 .. 12.5 m/s
    ASSERT_LT(step, 1.25) << "frame " << i;
    if (previous_step > 0.0) {
      ASSERT_LT(std::abs(step - previous_step), 0.05);  // < 5 m/s^2
    }
    previous_step = step;
    length += step;
    // Camera convention: y down, so the camera stays ~level (its y axis near the world's).
    const Eigen::Isometry3d world = trajectory.camera_to_world(trajectory.frame_time(i));
    ASSERT_GT(world.linear().col(1).y(), std::cos(3.0 * kDeg));
    ASSERT_NEAR(world.translation().y(), 0.0, 0.05);  // height jitter of a few centimetres
    // Heading changes smoothly (no steering jumps): < 5 degrees between frames.
    double dyaw = yaw_of(b) - yaw_of(a);
    dyaw = std::remainder(dyaw, 2.0 * std::numbers::pi);
    ASSERT_LT(std::abs(dyaw), 5.0 * kDeg);
  }
  EXPECT_NEAR(length / trajectory.duration(), 10.0, 0.5);
  // Forward motion is along +z of the first camera (x right, y down, z forward).
  EXPECT_GT(trajectory.relative_pose(5).translation().z(), 4.0);
}

INSTANTIATE_TEST_SUITE_P(Kinds, EveryKind,
                         ::testing::Values(TrajectoryKind::straight, TrajectoryKind::curves,
                                           TrajectoryKind::loop));

TEST(Trajectory, LoopReturnsToItsStart) {
  for (int frames : {120, 601}) {
    const VehicleTrajectory trajectory(TrajectoryKind::loop, frames, 11);
    const Eigen::Isometry3d last = trajectory.relative_pose(frames - 1);
    EXPECT_LT(last.translation().norm(), 0.1) << frames << " frames";
    EXPECT_LT(std::abs(std::remainder(yaw_of(last), 2.0 * std::numbers::pi)), 1.0 * kDeg);
    // ... after having really gone somewhere.
    const Eigen::Isometry3d half = trajectory.relative_pose(frames / 2);
    EXPECT_GT(half.translation().norm(), frames * 0.1);
  }
}

TEST(Trajectory, StraightIsStraightAndCurvesTurn) {
  const VehicleTrajectory straight(TrajectoryKind::straight, 300, 2);
  const VehicleTrajectory curves(TrajectoryKind::curves, 300, 2);
  const Eigen::Vector3d end_straight = straight.relative_pose(299).translation();
  EXPECT_LT(std::abs(end_straight.x()), 1.0);
  double max_turn = 0.0;
  for (int i = 0; i < 300; ++i)
    max_turn = std::max(max_turn, std::abs(yaw_of(curves.relative_pose(i))));
  EXPECT_GT(max_turn, 15.0 * kDeg);
}

TEST(Trajectory, SameSeedSamePosesOtherSeedOtherPoses) {
  const VehicleTrajectory a(TrajectoryKind::curves, 50, 3);
  const VehicleTrajectory b(TrajectoryKind::curves, 50, 3);
  const VehicleTrajectory c(TrajectoryKind::curves, 50, 4);
  EXPECT_TRUE(a.relative_pose(49).isApprox(b.relative_pose(49), 0.0));
  EXPECT_FALSE(a.relative_pose(49).isApprox(c.relative_pose(49), 1e-6));
}

TEST(StreetLayout, NoObjectIntrudesOnTheDrivenLane) {
  for (TrajectoryKind kind : {TrajectoryKind::curves, TrajectoryKind::loop}) {
    const VehicleTrajectory trajectory(kind, 400, 9);
    LayoutOptions layout;
    layout.texture_size = 32;  // tiny textures: only the layout matters here
    const StreetWorld world = build_street_world(trajectory.path(), layout);
    EXPECT_GT(world.primitives.size(), 100u);
    EXPECT_FALSE(world.opening_grids.empty());
    const PathDistance distance(trajectory.path(), 0.25);
    for (const Primitive& p : world.primitives) {
      // Every object keeps at least 2.5 m from the lane centre (cars park at ~4.4 m).
      ASSERT_GT(distance(p.centre.x(), p.centre.z()), 2.5);
    }
  }
}

}  // namespace
}  // namespace slamtune::synth
