// stvo end to end: a short synthetic sequence with exact ground truth (ATE bound, determinism,
// seeds), and the real KITTI raw drive in ../shared when it is present.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "dataset/stereo_sequence.hpp"
#include "traj/ape.hpp"
#include "traj/trajectory_io.hpp"
#include "vo/run_sequence.hpp"
#ifdef SLAMTUNE_HAVE_SYNTH
#include "synth/sequence_generator.hpp"
#endif

namespace fs = std::filesystem;
using namespace slamtune;

namespace {

#ifdef SLAMTUNE_HAVE_SYNTH
// 80 frames of the small preset (640x192, curves), rendered once for the build folder. ctest
// runs every test in its own process, two at a time, so several processes may find the folder
// missing at once: each renders into a folder of its own and renames it into place (atomic);
// a process that loses the race drops its copy. Nobody ever sees a half-written sequence.
const fs::path& small_sequence() {
  static const fs::path dir = [] {
    const fs::path out = fs::path(SLAMTUNE_BINARY_DIR) / "test-data" / "stvo-small-curves-80";
    if (!fs::exists(out / "poses.txt")) {
      synth::SynthOptions o;
      o.preset = "small";
      o.frames = 80;
      o.trajectory = synth::TrajectoryKind::curves;
      o.seed = 3;
      const fs::path mine = out.string() + ".rendering-" + std::to_string(::getpid());
      fs::remove_all(mine);
      synth::generate_sequence(o, mine);
      std::error_code taken;
      fs::rename(mine, out, taken);  // fails when another process got there first...
      if (taken && !fs::exists(out / "poses.txt")) {
        fs::remove_all(out);  // ...or when an interrupted older run left a partial folder
        taken.clear();
        fs::rename(mine, out, taken);
      }
      if (taken) fs::remove_all(mine);
    }
    return out;
  }();
  return dir;
}
#endif

double ate_se3(const traj::Trajectory& truth, const traj::Trajectory& estimate) {
  traj::ApeOptions o;
  o.alignment = traj::AlignmentType::se3;
  o.association.force_index = true;
  return traj::evaluate_ape(truth, estimate, o).stats.rmse;
}

}  // namespace

#ifdef SLAMTUNE_HAVE_SYNTH
TEST(EndToEnd, SmallSyntheticSequenceWithinAteBound) {
  const auto seq = dataset::open_stereo_sequence(small_sequence());
  ASSERT_TRUE(seq.ground_truth.has_value());
  const auto truth = traj::read_trajectory(*seq.ground_truth, traj::TrajectoryFormat::kitti);
  const auto run = vo::run_sequence(seq, vo::Settings{}, 1, 1);
  ASSERT_FALSE(run.lost_beyond_recovery);
  ASSERT_EQ(run.trajectory.size(), seq.frame_count());
  // Frame 0 is the identity.
  EXPECT_LT(run.trajectory.positions[0].norm(), 1e-12);
  EXPECT_NEAR(run.trajectory.orientations[0].w(), 1.0, 1e-12);
  EXPECT_LE(run.stats.failed_frames.size(), 2u);
  const double length = truth.path_length();
  const double ate = ate_se3(truth, run.trajectory);
  EXPECT_GT(length, 40.0);
  EXPECT_LT(ate, 0.01 * length) << "ATE " << ate << " m over " << length << " m";
  EXPECT_GT(run.stats.keyframes_created, 3u);
  EXPECT_GT(run.stats.points_in_map, 100u);
}

TEST(EndToEnd, SameSeedIdenticalDifferentSeedsDiffer) {
  const auto seq =
      dataset::open_stereo_sequence(small_sequence(), dataset::parse_frame_range("0:40"));
  const auto a = vo::run_sequence(seq, vo::Settings{}, 11, 1);
  const auto b = vo::run_sequence(seq, vo::Settings{}, 11, 1);
  ASSERT_EQ(a.trajectory.size(), 40u);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory.positions[i], b.trajectory.positions[i]) << i;
    EXPECT_EQ(a.trajectory.orientations[i].coeffs(), b.trajectory.orientations[i].coeffs()) << i;
  }
  // RANSAC screens every frame's matches, so another seed takes a (slightly) different path.
  bool differs = false;
  for (const std::uint64_t seed : {12u, 13u, 14u}) {
    const auto c = vo::run_sequence(seq, vo::Settings{}, seed, 1);
    for (std::size_t i = 0; i < c.trajectory.size() && !differs; ++i)
      differs = c.trajectory.positions[i] != a.trajectory.positions[i];
  }
  EXPECT_TRUE(differs);
}

TEST(EndToEnd, FrameRangeGivesOnePosePerFrameFromIdentity) {
  const auto seq =
      dataset::open_stereo_sequence(small_sequence(), dataset::parse_frame_range("30:50"));
  const auto run = vo::run_sequence(seq, vo::Settings{}, 1, 1);
  ASSERT_EQ(run.trajectory.size(), 20u);
  EXPECT_LT(run.trajectory.positions[0].norm(), 1e-12);
  EXPECT_DOUBLE_EQ(run.trajectory.stamps[0], seq.times[0]);
  // It moved: about 1 m per frame.
  EXPECT_GT(run.trajectory.path_length(), 10.0);
}

// The stvo program's exit code 3: no frame can be tracked (here: a map needs more keypoints than
// the extractor ever gives), so after Tracking.maxLostFrames + 1 failed frames in a row the run
// stops; the poses up to there are still written, and the stats say why.
TEST(EndToEnd, StvoExitsWithThreeWhenLostAndWritesThePartialTrajectory) {
  const fs::path dir = fs::path(SLAMTUNE_BINARY_DIR) / "test-data" / "stvo-lost";
  fs::create_directories(dir);
  const fs::path output = dir / "poses.txt", stats = dir / "stats.json";
  fs::remove(output);
  fs::remove(stats);
  const std::string command = std::string(SLAMTUNE_BINARY_DIR) + "/bin/stvo --sequence " +
                              small_sequence().string() + " --frames 0:30 --output " +
                              output.string() + " --stats " + stats.string() +
                              " --set Initialization.minKeyPoints=5000" +
                              " --set Tracking.maxLostFrames=4 --quiet 2>/dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << command;
  EXPECT_EQ(WEXITSTATUS(status), 3) << command;
  std::ifstream in(output);
  ASSERT_TRUE(in) << output;
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) lines += line.empty() ? 0 : 1;
  EXPECT_EQ(lines, 5u);  // frames 0..4: the fifth failure in a row exceeds maxLostFrames = 4
  std::ifstream stats_in(stats);
  ASSERT_TRUE(stats_in) << stats;
  const auto j = nlohmann::json::parse(stats_in);
  EXPECT_TRUE(j.at("lost_beyond_recovery").get<bool>());
  EXPECT_EQ(j.at("poses_written").get<std::size_t>(), 5u);
  EXPECT_EQ(j.at("tracked_frames").get<std::size_t>(), 0u);
}
#endif

TEST(EndToEnd, RealKittiDriveTracksEveryFrame) {
  const fs::path drive = fs::path(SLAMTUNE_SHARED_DIR) / "data" / "kitti-raw-2011_09_26_drive_0001";
  if (!fs::is_directory(drive)) GTEST_SKIP() << "no " << drive;
  const auto seq = dataset::open_stereo_sequence(drive);
  const auto run = vo::run_sequence(seq, vo::Settings{}, 1, 1);
  EXPECT_FALSE(run.lost_beyond_recovery);
  ASSERT_EQ(run.trajectory.size(), 108u);
  EXPECT_TRUE(run.stats.failed_frames.empty()) << run.stats.failed_frames.size() << " failed";
  // The car drives about 10 m/s for 10.7 s, nearly straight ahead (+z of the camera).
  const Eigen::Vector3d end = run.trajectory.positions.back();
  EXPECT_GT(end.z(), 80.0);
  EXPECT_LT(end.z(), 130.0);
  EXPECT_LT(std::abs(end.y()), 3.0);
}
