#include "target/pose_frames.hpp"

#include <gtest/gtest.h>

#include "core/input_error.hpp"

namespace slamtune::target {
namespace {

// Ground truth whose pose i sits at x = i, so a paired pose shows which frame it came from.
traj::Trajectory line_of_poses(std::size_t n) {
  traj::Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    t.push_back(Eigen::Vector3d(static_cast<double>(i), 0, 0), Eigen::Quaterniond::Identity());
  }
  return t;
}

SequenceRef range_of(std::size_t first, std::size_t end, bool with_times) {
  SequenceRef s;
  s.name = "seq";
  s.total_frames = 20;
  s.first_frame = first;
  s.end_frame = end;
  if (with_times) {
    for (std::size_t i = first; i < end; ++i) s.times.push_back(0.1 * static_cast<double>(i));
  }
  return s;
}

traj::Trajectory stamped(const std::vector<double>& stamps) {
  traj::Trajectory t;
  for (double stamp : stamps) {
    t.push_back(stamp, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  }
  return t;
}

TEST(PoseFrames, StampedPosesOfASkippingTrackerMeetTheirOwnFrames) {
  // Frames 5..14 of the file; the tracker lost frames 7 and 8 (file indices 7, 8) and left them
  // out, as ORB-SLAM2 does in CameraTrajectory.txt.
  const auto range = range_of(5, 15, true);
  const auto estimate = stamped({0.5, 0.6, 0.9004, 1.0, 1.1});
  const auto paired = frames_of_poses(estimate, range);
  ASSERT_TRUE(std::holds_alternative<std::vector<std::size_t>>(paired));
  const auto& frame_of = std::get<std::vector<std::size_t>>(paired);
  EXPECT_EQ(frame_of, (std::vector<std::size_t>{0, 1, 4, 5, 6}));
  const auto truth = ground_truth_of_frames(line_of_poses(20), range, frame_of);
  ASSERT_EQ(truth.size(), 5u);
  EXPECT_DOUBLE_EQ(truth.positions[2].x(), 9.0);  // file index 5 + 4
  EXPECT_FALSE(truth.has_stamps());
}

TEST(PoseFrames, KittiPosesWithoutStampsAreTheFirstFramesInOrder) {
  const auto range = range_of(3, 10, false);
  const auto estimate = line_of_poses(4);
  const auto paired = frames_of_poses(estimate, range);
  ASSERT_TRUE(std::holds_alternative<std::vector<std::size_t>>(paired));
  const auto truth =
      ground_truth_of_frames(line_of_poses(20), range, std::get<std::vector<std::size_t>>(paired));
  ASSERT_EQ(truth.size(), 4u);
  EXPECT_DOUBLE_EQ(truth.positions.front().x(), 3.0);
  EXPECT_DOUBLE_EQ(truth.positions.back().x(), 6.0);
}

TEST(PoseFrames, UnpairableTrajectoriesSayWhy) {
  const auto range = range_of(0, 10, true);
  const auto far = frames_of_poses(stamped({0.0, 0.55}), range);  // 0.05 s from any frame
  ASSERT_TRUE(std::holds_alternative<std::string>(far));
  EXPECT_NE(std::get<std::string>(far).find("pose 2 has stamp"), std::string::npos);
  const auto twice = frames_of_poses(stamped({0.3, 0.301}), range);
  ASSERT_TRUE(std::holds_alternative<std::string>(twice));
  EXPECT_NE(std::get<std::string>(twice).find("same frame"), std::string::npos);
  const auto too_many = frames_of_poses(line_of_poses(11), range_of(0, 10, false));
  ASSERT_TRUE(std::holds_alternative<std::string>(too_many));
  EXPECT_NE(std::get<std::string>(too_many).find("11 poses but the run had only 10"),
            std::string::npos);
}

TEST(PoseFrames, AGroundTruthShorterThanTheRangeIsAnErrorOfTheSequence) {
  auto range = range_of(0, 10, false);
  range.ground_truth = "/data/seq/poses.txt";
  EXPECT_THROW(ground_truth_of_frames(line_of_poses(8), range, {0, 1}), InputError);
}

}  // namespace
}  // namespace slamtune::target
