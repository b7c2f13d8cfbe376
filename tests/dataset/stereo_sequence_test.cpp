#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "core/input_error.hpp"
#include "dataset/frame_range.hpp"
#include "dataset/stereo_images.hpp"
#include "dataset/stereo_sequence.hpp"

namespace fs = std::filesystem;
using namespace slamtune;
using namespace slamtune::dataset;

namespace {

// A tiny KITTI-odometry sequence of `frames` 32x16 pairs in a fresh folder.
class OdometryFolder {
 public:
  explicit OdometryFolder(int frames, int right_frames = -1) {
    root_ =
        fs::temp_directory_path() / ("slamtune_dataset_" + std::to_string(std::random_device{}()) +
                                     "_" + std::to_string(counter_++));
    dir_ = root_ / "sequences" / "07";
    fs::create_directories(dir_ / "image_0");
    fs::create_directories(dir_ / "image_1");
    const cv::Mat image(16, 32, CV_8UC1, cv::Scalar(100));
    for (int i = 0; i < frames; ++i) cv::imwrite(name(dir_ / "image_0", i), image);
    for (int i = 0; i < (right_frames < 0 ? frames : right_frames); ++i)
      cv::imwrite(name(dir_ / "image_1", i), image);
    std::ofstream times(dir_ / "times.txt");
    for (int i = 0; i < frames; ++i) times << 0.1 * i << "\n";
    write_calib(
        "P0: 500 0 16 0 0 500 8 0 0 0 1 0\nP1: 500 0 16 -250 0 500 8 0 0 0 1 0\n"
        "P2: 500 0 16 0 0 500 8 0 0 0 1 0\nP3: 500 0 16 0 0 500 8 0 0 0 1 0\n");
  }
  ~OdometryFolder() { fs::remove_all(root_); }
  void write_calib(const std::string& text) const { std::ofstream(dir_ / "calib.txt") << text; }
  static std::string name(const fs::path& folder, int i) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%06d.png", i);
    return (folder / buffer).string();
  }
  const fs::path& dir() const { return dir_; }
  const fs::path& root() const { return root_; }

 private:
  static inline int counter_ = 0;
  fs::path root_, dir_;
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FrameRange, ParsesHalfOpenRanges) {
  auto spec = parse_frame_range("10:20");
  EXPECT_EQ(spec.begin, 10u);
  EXPECT_EQ(*spec.end, 20u);
  EXPECT_FALSE(parse_frame_range("5:").end.has_value());
  EXPECT_EQ(parse_frame_range(":7").begin, 0u);
  const auto range = resolve_frame_range(parse_frame_range(":"), 42, "seq");
  EXPECT_EQ(range.size(), 42u);
  EXPECT_EQ(to_string(resolve_frame_range(parse_frame_range("3:9"), 10, "seq")), "3:9");
}

TEST(FrameRange, RejectsMalformedAndOutOfBounds) {
  EXPECT_THROW(parse_frame_range("5"), InputError);
  EXPECT_THROW(parse_frame_range("a:3"), InputError);
  EXPECT_THROW(parse_frame_range("4:4"), InputError);
  EXPECT_THROW(parse_frame_range("-1:3"), InputError);
  EXPECT_THROW(parse_frame_range("1:2:3"), InputError);
  EXPECT_THROW(resolve_frame_range(parse_frame_range("0:11"), 10, "seq"), InputError);
  EXPECT_THROW(resolve_frame_range(parse_frame_range("10:"), 10, "seq"), InputError);
}

TEST(StereoSequence, OpensKittiOdometryLayout) {
  OdometryFolder folder(5);
  const auto seq = open_stereo_sequence(folder.dir(), parse_frame_range("1:4"));
  EXPECT_EQ(seq.layout, SequenceLayout::kitti_odometry);
  EXPECT_EQ(seq.total_frames, 5u);
  EXPECT_EQ(seq.frame_count(), 3u);
  EXPECT_EQ(seq.file_index(0), 1u);
  EXPECT_EQ(seq.left_images[0].filename(), "000001.png");
  EXPECT_NEAR(seq.times[2], 0.3, 1e-12);
  EXPECT_DOUBLE_EQ(seq.calibration.fx, 500.0);
  EXPECT_DOUBLE_EQ(seq.calibration.baseline, 0.5);
  EXPECT_EQ(seq.calibration.width, 32);
  EXPECT_EQ(seq.calibration.height, 16);
  EXPECT_FALSE(seq.ground_truth.has_value());
  const auto images = load_stereo_images(seq, 2);
  EXPECT_EQ(images.left.cols, 32);
  EXPECT_EQ(images.right.type(), CV_8UC1);
}

TEST(StereoSequence, FindsGroundTruthBesideOrInPosesFolder) {
  OdometryFolder folder(2);
  fs::create_directories(folder.root() / "poses");
  std::ofstream(folder.root() / "poses" / "07.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n";
  auto seq = open_stereo_sequence(folder.dir());
  ASSERT_TRUE(seq.ground_truth.has_value());
  EXPECT_EQ(seq.ground_truth->filename(), "07.txt");
  std::ofstream(folder.dir() / "poses.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n";
  seq = open_stereo_sequence(folder.dir());
  EXPECT_EQ(seq.ground_truth->filename(), "poses.txt");
}

TEST(StereoSequence, CountMismatchNamesTheFolder) {
  OdometryFolder folder(4, 3);
  const auto message = error_of([&] { open_stereo_sequence(folder.dir()); });
  EXPECT_NE(message.find("image_1"), std::string::npos) << message;
  EXPECT_NE(message.find("4 left, 3 right"), std::string::npos) << message;
}

TEST(StereoSequence, GapNamesTheMissingFile) {
  OdometryFolder folder(4);
  fs::remove(OdometryFolder::name(folder.dir() / "image_0", 2));
  const auto message = error_of([&] { open_stereo_sequence(folder.dir()); });
  EXPECT_NE(message.find("000002.png"), std::string::npos) << message;
}

TEST(StereoSequence, UnreadableImageNamesTheFile) {
  OdometryFolder folder(3);
  std::ofstream(OdometryFolder::name(folder.dir() / "image_1", 1)) << "not an image";
  const auto seq = open_stereo_sequence(folder.dir());
  const auto message = error_of([&] { load_stereo_images(seq, 1); });
  EXPECT_NE(message.find("image_1/000001.png"), std::string::npos) << message;
  EXPECT_NE(message.find("unreadable"), std::string::npos) << message;
}

TEST(StereoSequence, BadCalibrationNamesFileAndLine) {
  OdometryFolder folder(2);
  folder.write_calib("P0: 500 0 16 0 0 500 8 0 0 0 1 0\nP1: 500 0 16 -250 0 500 8\n");
  auto message = error_of([&] { open_stereo_sequence(folder.dir()); });
  EXPECT_NE(message.find("calib.txt:2"), std::string::npos) << message;
  folder.write_calib("P0: 500 0 16 0 0 500 8 0 0 0 1 0\nP1: 500 0 16 250 0 500 8 0 0 0 1 0\n");
  message = error_of([&] { open_stereo_sequence(folder.dir()); });
  EXPECT_NE(message.find("baseline"), std::string::npos) << message;
  folder.write_calib("P1: 500 0 16 -250 0 500 8 0 0 0 1 0\n");
  message = error_of([&] { open_stereo_sequence(folder.dir()); });
  EXPECT_NE(message.find("'P0:'"), std::string::npos) << message;
}

TEST(StereoSequence, TimestampCountMustMatch) {
  OdometryFolder folder(3);
  std::ofstream(folder.dir() / "times.txt") << "0\n0.1\n";
  const auto message = error_of([&] { open_stereo_sequence(folder.dir()); });
  EXPECT_NE(message.find("times.txt"), std::string::npos) << message;
}

TEST(StereoSequence, MissingFolderAndUnknownLayout) {
  EXPECT_THROW(open_stereo_sequence("/nonexistent/slamtune/seq"), InputError);
  OdometryFolder folder(1);
  EXPECT_THROW(open_stereo_sequence(folder.root()), InputError);
}

TEST(StereoSequence, OpensRealKittiRawDrive) {
  const fs::path drive = fs::path(SLAMTUNE_SHARED_DIR) / "data" / "kitti-raw-2011_09_26_drive_0001";
  if (!fs::is_directory(drive)) GTEST_SKIP() << "no " << drive;
  const auto seq = open_stereo_sequence(drive);
  EXPECT_EQ(seq.layout, SequenceLayout::kitti_raw);
  EXPECT_EQ(seq.frame_count(), 108u);
  EXPECT_NEAR(seq.calibration.fx, 721.5377, 1e-9);
  EXPECT_NEAR(seq.calibration.baseline, 387.5744 / 721.5377, 1e-6);
  EXPECT_EQ(seq.calibration.width, 1242);
  EXPECT_EQ(seq.calibration.height, 375);
  EXPECT_DOUBLE_EQ(seq.times[0], 0.0);
  EXPECT_NEAR(seq.times[1], 26.070920448 - 25.967790592, 1e-9);
  EXPECT_NEAR(seq.times.back(), 10.0, 1.5);
  const auto images = load_stereo_images(seq, 107);
  EXPECT_EQ(images.left.rows, 375);
}
