// The trajectory digest tells copies of a run from runs that differ.
#include "traj/trajectory_digest.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace slamtune::traj {
namespace {

Trajectory line(std::size_t n) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    t.stamps.push_back(0.1 * static_cast<double>(i));
    t.positions.emplace_back(static_cast<double>(i), 0.5, -0.25);
    t.orientations.emplace_back(Eigen::Quaterniond::Identity());
  }
  return t;
}

TEST(TrajectoryDigest, EqualTrajectoriesGiveEqualDigestsOfSixteenHexDigits) {
  const auto a = trajectory_digest(line(50));
  EXPECT_EQ(a, trajectory_digest(line(50)));
  ASSERT_EQ(a.size(), 16u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  // FNV-1a of nothing but three zero counts: a fixed value, so the digest is the same in every
  // process and every build (stored digests from another machine stay comparable).
  EXPECT_EQ(trajectory_digest(Trajectory{}), trajectory_digest(Trajectory{}));
  EXPECT_EQ(trajectory_digest(Trajectory{}), "81d23fd7003c2305");
}

TEST(TrajectoryDigest, OneBitOfOneNumberChangesIt) {
  const auto base = trajectory_digest(line(50));
  auto moved = line(50);
  moved.positions[37].y() = std::nextafter(moved.positions[37].y(), 1.0);
  EXPECT_NE(trajectory_digest(moved), base);
  auto turned = line(50);
  turned.orientations[3].x() = 1e-300;
  EXPECT_NE(trajectory_digest(turned), base);
  auto restamped = line(50);
  restamped.stamps[0] = -0.0;  // other bits, the same value
  EXPECT_NE(trajectory_digest(restamped), base);
  // Where a pose ends and the next begins counts: one pose less is another trajectory.
  EXPECT_NE(trajectory_digest(line(49)), base);
}

}  // namespace
}  // namespace slamtune::traj
