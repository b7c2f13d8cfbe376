// The written sequence: complete KITTI layout that reads back, byte-identical when repeated.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "synth/sequence_generator.hpp"
#include "temp_folder.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::synth {
namespace {

using testing::TempFolder;

std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

SynthOptions small_options(int frames) {
  SynthOptions o;
  o.preset = "small";
  o.frames = frames;
  o.trajectory = TrajectoryKind::curves;
  o.seed = 7;
  return o;
}

TEST(Sequence, WritesTheCompleteKittiLayoutThatReadsBack) {
  TempFolder dir("layout");
  const SequenceSummary summary = generate_sequence(small_options(6), dir.path());
  EXPECT_EQ(summary.frames, 6);
  for (int i = 0; i < 6; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d.png", i);
    for (const char* cam : {"image_0", "image_1"}) {
      const cv::Mat image = cv::imread((dir.path() / cam / name).string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(image.empty()) << cam << "/" << name;
      EXPECT_EQ(image.type(), CV_8UC1);
      EXPECT_EQ(image.cols, 640);
      EXPECT_EQ(image.rows, 192);
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "image_0" / "000006.png"));
  const auto times = lines_of(dir.path() / "times.txt");
  ASSERT_EQ(times.size(), 6u);
  EXPECT_EQ(times[0], "0.000000e+00");
  EXPECT_EQ(times[1], "1.000000e-01");
  const auto calib = lines_of(dir.path() / "calib.txt");
  ASSERT_EQ(calib.size(), 4u);
  std::vector<std::vector<double>> p;
  for (std::size_t k = 0; k < 4; ++k) {
    std::istringstream in(calib[k]);
    std::string label;
    in >> label;
    EXPECT_EQ(label, "P" + std::to_string(k) + ":");
    std::vector<double> values;
    for (double v; in >> v;) values.push_back(v);
    ASSERT_EQ(values.size(), 12u);
    p.push_back(values);
  }
  EXPECT_NEAR(p[0][0], summary.rig.fx, 1e-9);
  EXPECT_NEAR(p[0][2], summary.rig.cx, 1e-9);
  EXPECT_NEAR(p[0][6], summary.rig.cy, 1e-9);
  EXPECT_NEAR(-p[1][3] / p[1][0], 0.537, 1e-12);  // KITTI: baseline = -P1[0][3] / fx
  const traj::Trajectory poses =
      traj::read_trajectory(dir.path() / "poses.txt", traj::TrajectoryFormat::kitti);
  ASSERT_EQ(poses.size(), 6u);
  EXPECT_TRUE(poses.pose(0).isApprox(Eigen::Isometry3d::Identity(), 1e-15));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "synth.yaml"));
  const std::string yaml = file_bytes(dir.path() / "synth.yaml");
  EXPECT_NE(yaml.find("seed: 7"), std::string::npos);
  EXPECT_NE(yaml.find("trajectory: curves"), std::string::npos);
}

TEST(Sequence, ImagesHaveCornersOnEveryPyramidLevel) {
  TempFolder dir("corners");
  generate_sequence(small_options(2), dir.path());
  cv::Mat image =
      cv::imread((dir.path() / "image_0" / "000001.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  // ORB's FAST threshold 20 on the full image and on a 1/2 and 1/4 scaled level.
  for (int level = 0; level < 3; ++level) {
    std::vector<cv::KeyPoint> corners;
    cv::FAST(image, corners, 20, true);
    EXPECT_GT(corners.size(), level == 0 ? 400u : 60u) << "pyramid level " << level;
    cv::Mat half;
    cv::resize(image, half, cv::Size(image.cols / 2, image.rows / 2), 0, 0, cv::INTER_AREA);
    image = half;
  }
}

TEST(Sequence, SameOptionsGiveByteIdenticalFilesWhateverTheThreads) {
  TempFolder a("det-a");
  TempFolder b("det-b");
  SynthOptions options = small_options(3);
  options.noise_sigma = 2.0;
  options.exposure_drift = 0.2;
  generate_sequence(options, a.path());
  options.threads = 2;
  generate_sequence(options, b.path());
  for (const char* file : {"image_0/000000.png", "image_0/000002.png", "image_1/000002.png",
                           "poses.txt", "times.txt", "calib.txt"}) {
    const std::string first = file_bytes(a.path() / file);
    ASSERT_FALSE(first.empty()) << file;
    EXPECT_EQ(std::hash<std::string>{}(first),
              std::hash<std::string>{}(file_bytes(b.path() / file)))
        << file;
  }
  // A different seed gives a different street.
  TempFolder c("det-c");
  options.seed = 8;
  generate_sequence(options, c.path());
  EXPECT_NE(file_bytes(a.path() / "image_0/000000.png"),
            file_bytes(c.path() / "image_0/000000.png"));
}

}  // namespace
}  // namespace slamtune::synth
