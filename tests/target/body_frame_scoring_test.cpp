// Scoring against an ASL sequence's ground truth: a 200 Hz body-frame trajectory associated with
// 20 Hz frames by time (evo's rule), and estimates of the rectified left camera moved into the
// body frame by T_BS before the APE, so that the camera's lever arm is no error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/input_error.hpp"
#include "target/pose_frames.hpp"
#include "target/run_scoring.hpp"
#include "traj/trajectory.hpp"

namespace fs = std::filesystem;
namespace slamtune::target {
namespace {

constexpr std::int64_t kFirst = 1403636579763555584;

// The body moving along a curve while turning and pitching, so that a lever arm shows.
Eigen::Isometry3d body_at(double t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(0.6 * t, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(0.1 * std::sin(2.0 * t), Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  pose.translation() =
      Eigen::Vector3d(4.0 * std::sin(0.6 * t), 4.0 * (1.0 - std::cos(0.6 * t)), 0.2 * std::sin(t));
  return pose;
}

// A camera 0.3 m ahead and 0.2 m above the body, looking forward (z = body x).
Eigen::Isometry3d body_from_camera() {
  Eigen::Matrix3d axes;
  axes.col(0) = Eigen::Vector3d(0, -1, 0);
  axes.col(1) = Eigen::Vector3d(0, 0, -1);
  axes.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = axes;
  t.translation() = Eigen::Vector3d(0.3, 0.05, 0.2);
  return t;
}

class EurocTruth {
 public:
  // Ground truth at 200 Hz over [0.1 s, 5 s]: the first frames (20 Hz from 0 s) have none.
  EurocTruth() {
    file_ = fs::temp_directory_path() /
            ("slamtune_body_truth_" + std::to_string(std::random_device{}()) + ".csv");
    std::ofstream out(file_);
    out.precision(17);
    out << "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y "
           "[],q_RS_z []\n";
    for (int k = 20; k <= 1000; ++k) {
      const auto pose = body_at(k * 0.005);
      const Eigen::Quaterniond q(pose.linear());
      const auto& p = pose.translation();
      out << kFirst + k * 5'000'000LL << ',' << p.x() << ',' << p.y() << ',' << p.z() << ','
          << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z() << '\n';
    }
  }
  ~EurocTruth() { fs::remove(file_); }
  const fs::path& file() const { return file_; }

 private:
  fs::path file_;
};

SequenceRef asl_sequence(const fs::path& truth, std::size_t frames) {
  SequenceRef s;
  s.name = "MH_synthetic";
  s.total_frames = frames;
  s.first_frame = 0;
  s.end_frame = frames;
  for (std::size_t i = 0; i < frames; ++i)
    s.times.push_back(static_cast<double>(kFirst + static_cast<std::int64_t>(i) * 50'000'000) *
                      1e-9);
  s.ground_truth = truth;
  s.ground_truth_stamped = true;
  s.body_from_camera = body_from_camera();
  return s;
}

// What a camera SLAM estimates: its own poses relative to its first one.
traj::Trajectory camera_estimate(std::size_t frames) {
  const Eigen::Isometry3d first = body_at(0.0) * body_from_camera();
  traj::Trajectory t;
  for (std::size_t i = 0; i < frames; ++i)
    t.push_back(first.inverse() * body_at(0.05 * static_cast<double>(i)) * body_from_camera());
  return t;
}

RunResult ok_run(traj::Trajectory trajectory) {
  RunResult r;
  r.outcome = Outcome::ok;
  r.frames_expected = trajectory.size();
  r.frames_tracked = trajectory.size();
  for (std::size_t k = 0; k < trajectory.size(); ++k) r.frame_of.push_back(k);
  r.trajectory = std::move(trajectory);
  return r;
}

}  // namespace

TEST(BodyFrameScoring, ACameraEstimateMovedByTbsScoresAsTheBodysOwnTrajectory) {
  const EurocTruth truth;
  constexpr std::size_t kFrames = 90;
  const auto sequence = asl_sequence(truth.file(), kFrames);
  GroundTruthCache truths;

  // The ground truth's own body-frame trajectory at the frames, as an estimate.
  traj::Trajectory body;
  for (std::size_t i = 0; i < kFrames; ++i)
    body.push_back(body_at(0.0).inverse() * body_at(0.05 * static_cast<double>(i)));
  auto own = ok_run(body);
  score_run(own, sequence, truths);

  auto moved_estimate = camera_estimate(kFrames);
  traj::camera_to_body_frame_in_place(moved_estimate, *sequence.body_from_camera);
  auto moved = ok_run(moved_estimate);
  score_run(moved, sequence, truths);

  auto unmoved = ok_run(camera_estimate(kFrames));
  score_run(unmoved, sequence, truths);

  ASSERT_TRUE(own.metrics.contains("ate_rmse"));
  EXPECT_LT(own.metrics["ate_rmse"].get<double>(), 1e-9);
  EXPECT_NEAR(moved.metrics["ate_rmse"].get<double>(), own.metrics["ate_rmse"].get<double>(), 1e-9);
  // Frames 0 and 1 (0 s, 0.05 s) have no ground truth within 0.01 s: left out, as evo does.
  EXPECT_EQ(moved.metrics["ate_n"].get<std::size_t>(), kFrames - 2);
  // Left in the camera frame, SE(3) alignment cannot remove the turning lever arm.
  EXPECT_GT(unmoved.metrics["ate_rmse"].get<double>(), 0.02);
}

TEST(BodyFrameScoring, TheStampOffsetAndMaximumDifferenceAreHonoured) {
  const EurocTruth truth;
  constexpr std::size_t kFrames = 60;
  auto sequence = asl_sequence(truth.file(), kFrames);
  // Frame times 2.5 ms late against the truth: within evo's 0.01 s they still pair (nearest).
  for (double& t : sequence.times) t += 0.0025;
  auto estimate = camera_estimate(kFrames);
  traj::camera_to_body_frame_in_place(estimate, *sequence.body_from_camera);
  const auto frame_of = ok_run(estimate).frame_of;
  GroundTruthCache truths;
  const auto truth_poses = truths.get(truth.file(), traj::TrajectoryFormat::euroc);
  auto pairs = pair_with_ground_truth(*truth_poses, sequence, estimate, frame_of);
  EXPECT_EQ(pairs.reference.size(), kFrames - 2);
  // A maximum difference of 2 ms leaves no pair: the sequence cannot be scored.
  sequence.ground_truth_association.max_diff = 0.002;
  EXPECT_THROW(pair_with_ground_truth(*truth_poses, sequence, estimate, frame_of), InputError);
  // The offset (-2.5 ms, added to the estimate's stamps) puts them back on the truth's stamps.
  sequence.ground_truth_association.offset = -0.0025;
  pairs = pair_with_ground_truth(*truth_poses, sequence, estimate, frame_of);
  EXPECT_EQ(pairs.reference.size(), kFrames - 2);
  // The first pair is frame 2 (0.1 s) with the truth's first pose (0.1 s).
  EXPECT_NEAR(pairs.reference.positions[0].x(), body_at(0.1).translation().x(), 1e-9);
}

}  // namespace slamtune::target
