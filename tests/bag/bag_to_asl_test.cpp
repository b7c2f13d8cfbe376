// `dataset from-bag` on bags that the test writes with the same library (rosbag_storage) from a
// synthetic EuRoC sequence: the images, stamps and ground truth come back exactly, and every bad
// bag is refused naming the bag, the topic and what to change.
#include "bag/bag_to_asl.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>
#include <random>

#include "bag/ros_bag_io.hpp"
#include "core/input_error.hpp"
#include "dataset/asl_sequence.hpp"
#include "dataset/asl_stamps.hpp"
#include "dataset/image_file.hpp"
#include "dataset/stereo_images.hpp"
#include "synth/euroc_sequence.hpp"
#include "synth/sequence_generator.hpp"
#include "traj/trajectory_io.hpp"

namespace fs = std::filesystem;
using namespace slamtune;

namespace {

class Scratch {
 public:
  Scratch() {
    dir_ = fs::temp_directory_path() / ("slamtune_bag_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  ~Scratch() { fs::remove_all(dir_); }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

// A 4-frame synthetic EuRoC sequence, rendered once per test process.
const fs::path& source_sequence() {
  static const Scratch scratch;
  static const fs::path dir = [] {
    synth::SynthOptions o;
    o.layout = synth::SynthLayout::euroc;
    o.preset = "small";
    o.frames = 4;
    o.trajectory = synth::TrajectoryKind::straight;
    o.edge_samples = 1;
    synth::generate_sequence(o, scratch.dir() / "source");
    return scratch.dir() / "source";
  }();
  return dir;
}

std::vector<std::uint8_t> file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The source sequence as a bag: left as sensor_msgs/Image (mono8, or bgr8 / mono16 made of the
// grey levels), right as CompressedImage (the PNG bytes), ground truth as `truth_type`.
void write_bag(const fs::path& file, const std::string& truth_type,
               const std::string& left_encoding = "mono8") {
  const auto root = source_sequence() / "mav0";
  bag::BagWriter bag(file.string());
  const auto left = dataset::read_asl_image_list(root / "cam0" / "data.csv");
  const auto right = dataset::read_asl_image_list(root / "cam1" / "data.csv");
  for (std::size_t i = 0; i < left.size(); ++i) {
    const auto grey = dataset::read_gray_image(root / "cam0" / "data" / left[i].filename);
    bag::BagImage image;
    image.stamp_ns = left[i].stamp_ns;
    image.width = static_cast<std::uint32_t>(grey.width);
    image.height = static_cast<std::uint32_t>(grey.height);
    image.encoding = left_encoding;
    const std::size_t channels = left_encoding == "mono8" ? 1 : left_encoding == "mono16" ? 2 : 3;
    image.step = static_cast<std::uint32_t>(static_cast<std::size_t>(grey.width) * channels);
    for (const std::uint8_t v : grey.pixels)
      for (std::size_t c = 0; c < channels; ++c) image.data.push_back(v);
    bag.write_image("/cam0/image_raw", image);
    bag::BagImage compressed;
    compressed.compressed = true;
    compressed.stamp_ns = right[i].stamp_ns;
    compressed.format = "mono8; png compressed";
    compressed.data = file_bytes(root / "cam1" / "data" / right[i].filename);
    bag.write_image("/cam1/image_raw/compressed", compressed);
  }
  const auto truth = traj::read_trajectory(root / "state_groundtruth_estimate0" / "data.csv");
  for (std::size_t k = 0; k < truth.size(); ++k) {
    bag::BagPose pose;
    pose.stamp_ns = synth::kEurocFirstStamp + static_cast<std::int64_t>(k) * 5'000'000;
    const auto& p = truth.positions[k];
    const auto& q = truth.orientations[k];
    pose.position[0] = p.x(), pose.position[1] = p.y(), pose.position[2] = p.z();
    pose.orientation[0] = q.w(), pose.orientation[1] = q.x(), pose.orientation[2] = q.y(),
    pose.orientation[3] = q.z();
    bag.write_pose("/truth", truth_type, pose);
  }
  bag.close();
}

bag::BagToAslOptions options_for(const fs::path& bag_file, const fs::path& out) {
  bag::BagToAslOptions o;
  o.bag = bag_file;
  o.left_topic = "/cam0/image_raw";
  o.right_topic = "/cam1/image_raw/compressed";
  o.ground_truth_topic = "/truth";
  const auto root = source_sequence() / "mav0";
  o.calibration = {root / "cam0" / "sensor.yaml", root / "cam1" / "sensor.yaml"};
  o.out = out;
  return o;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FromBag, ASyntheticSequenceComesBackExactly) {
  for (const std::string truth_type :
       {bag::kPoseStampedType, bag::kTransformStampedType, bag::kOdometryType}) {
    const Scratch scratch;
    const auto bag_file = scratch.dir() / "drive.bag";
    write_bag(bag_file, truth_type);
    const auto summary = bag::bag_to_asl(options_for(bag_file, scratch.dir() / "asl"));
    EXPECT_EQ(summary.left_images, 4u);
    EXPECT_EQ(summary.right_images, 4u);
    EXPECT_EQ(summary.ground_truth_poses, 31u);

    const auto original = dataset::open_stereo_sequence(source_sequence());
    const auto copy = dataset::open_stereo_sequence(scratch.dir() / "asl");
    ASSERT_EQ(copy.frame_count(), original.frame_count());
    EXPECT_EQ(copy.stamps_ns, original.stamps_ns);
    EXPECT_NEAR(copy.calibration.fx, original.calibration.fx, 1e-9);
    EXPECT_NEAR(copy.calibration.baseline, original.calibration.baseline, 1e-12);
    for (std::size_t i = 0; i < copy.frame_count(); ++i) {
      // Raw images: the left pixels are the same, the right PNG bytes too.
      const auto a = dataset::read_gray_image(original.left_images[i]);
      const auto b = dataset::read_gray_image(copy.left_images[i]);
      EXPECT_EQ(a.pixels, b.pixels) << i;
      EXPECT_EQ(file_bytes(original.right_images[i]), file_bytes(copy.right_images[i])) << i;
    }
    ASSERT_TRUE(copy.ground_truth);
    const auto t0 = traj::read_trajectory(*original.ground_truth);
    const auto t1 = traj::read_trajectory(*copy.ground_truth);
    ASSERT_EQ(t0.size(), t1.size());
    for (std::size_t k = 0; k < t0.size(); ++k) {
      EXPECT_EQ(t0.stamps[k], t1.stamps[k]);
      EXPECT_NEAR((t0.positions[k] - t1.positions[k]).norm(), 0.0, 1e-12);
      EXPECT_NEAR(t0.orientations[k].angularDistance(t1.orientations[k]), 0.0, 1e-9);
    }
  }
}

TEST(FromBag, ColourImagesBecomeTheirLuma) {
  const Scratch scratch;
  const auto bag_file = scratch.dir() / "colour.bag";
  write_bag(bag_file, bag::kPoseStampedType, "bgr8");  // grey written as three equal channels
  bag::bag_to_asl(options_for(bag_file, scratch.dir() / "asl"));
  const auto original = dataset::open_stereo_sequence(source_sequence());
  const auto copy = dataset::open_stereo_sequence(scratch.dir() / "asl");
  EXPECT_EQ(dataset::read_gray_image(original.left_images[1]).pixels,
            dataset::read_gray_image(copy.left_images[1]).pixels);
}

TEST(FromBag, RefusesAbsentTopicsTopicsOfAnotherTypeAndUnreadableEncodings) {
  const Scratch scratch;
  const auto bag_file = scratch.dir() / "drive.bag";
  write_bag(bag_file, bag::kPoseStampedType);
  auto o = options_for(bag_file, scratch.dir() / "asl");
  o.left_topic = "/cam2/image_raw";
  auto error = error_of([&] { bag::bag_to_asl(o); });
  EXPECT_NE(error.find(bag_file.string() + ": --left /cam2/image_raw: the bag has no such topic"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("/cam0/image_raw (sensor_msgs/Image)"), std::string::npos) << error;

  o = options_for(bag_file, scratch.dir() / "asl");
  o.ground_truth_topic = "/cam0/image_raw";
  error = error_of([&] { bag::bag_to_asl(o); });
  EXPECT_NE(error.find("--groundtruth /cam0/image_raw: the topic is of type sensor_msgs/Image, "
                       "expected geometry_msgs/PoseStamped or geometry_msgs/TransformStamped or "
                       "nav_msgs/Odometry"),
            std::string::npos)
      << error;

  o = options_for(bag_file, scratch.dir() / "asl");
  o.right_topic = "/truth";
  error = error_of([&] { bag::bag_to_asl(o); });
  EXPECT_NE(error.find("the topic is of type geometry_msgs/PoseStamped"), std::string::npos)
      << error;

  const auto mono16 = scratch.dir() / "mono16.bag";
  write_bag(mono16, bag::kPoseStampedType, "mono16");
  error = error_of([&] { bag::bag_to_asl(options_for(mono16, scratch.dir() / "asl16")); });
  EXPECT_NE(error.find("topic /cam0/image_raw"), std::string::npos) << error;
  EXPECT_NE(error.find("image encoding 'mono16' cannot be read"), std::string::npos) << error;

  std::ofstream(scratch.dir() / "not.bag") << "not a bag\n";
  error = error_of(
      [&] { bag::bag_to_asl(options_for(scratch.dir() / "not.bag", scratch.dir() / "x")); });
  EXPECT_NE(error.find("cannot read the ROS 1 bag"), std::string::npos) << error;

  o = options_for(bag_file, scratch.dir() / "asl");
  o.calibration.pop_back();
  std::ofstream(scratch.dir() / "camchain.yaml") << "cam0:\n  camera_model: pinhole\n";
  o.calibration = {scratch.dir() / "camchain.yaml"};
  error = error_of([&] { bag::bag_to_asl(o); });
  EXPECT_NE(error.find((scratch.dir() / "camchain.yaml").string() + ":1: no key 'cam1'"),
            std::string::npos)
      << error;
}
