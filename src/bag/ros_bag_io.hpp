#pragma once
// The ROS 1 messages slamtune reads from (and its tests write to) a bag, as plain structs, so
// that no other file includes a ROS header: Debian's generated message headers use
// std::allocator<void>::rebind, which C++20 removed, and ros_bag_io.cpp alone is compiled as
// C++17 (src/bag/CMakeLists.txt). This header must therefore stay C++17.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace slamtune::bag {

inline constexpr const char* kImageType = "sensor_msgs/Image";
inline constexpr const char* kCompressedImageType = "sensor_msgs/CompressedImage";
inline constexpr const char* kPoseStampedType = "geometry_msgs/PoseStamped";
inline constexpr const char* kTransformStampedType = "geometry_msgs/TransformStamped";
inline constexpr const char* kOdometryType = "nav_msgs/Odometry";

// An unreadable or corrupt bag (rosbag's exceptions, with their text).
class BagReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BagImage {
  std::int64_t stamp_ns = 0;  // header.stamp
  bool compressed = false;
  // sensor_msgs/Image
  std::string encoding;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t step = 0;
  // sensor_msgs/CompressedImage
  std::string format;
  std::vector<std::uint8_t> data;
};

struct BagPose {
  std::int64_t stamp_ns = 0;
  double position[3] = {0, 0, 0};
  double orientation[4] = {1, 0, 0, 0};  // w x y z
};

// Topic -> message type of every connection in the bag.
std::map<std::string, std::string> bag_topic_types(const std::string& file);

// Every message of `topics` in the bag's order, one at a time: images (Image or CompressedImage)
// to `on_image`, poses (PoseStamped, TransformStamped, Odometry) to `on_pose`. Returns the bytes
// of message data read.
std::uint64_t visit_bag(
    const std::string& file, const std::vector<std::string>& topics,
    const std::function<void(const std::string& topic, BagImage&)>& on_image,
    const std::function<void(const std::string& topic, const BagPose&)>& on_pose);

// Writes a bag with rosbag_storage (for tests and benchmarks).
class BagWriter {
 public:
  explicit BagWriter(const std::string& file);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;
  void write_image(const std::string& topic, const BagImage& image);
  // `type`: kPoseStampedType, kTransformStampedType or kOdometryType.
  void write_pose(const std::string& topic, const std::string& type, const BagPose& pose);
  void close();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace slamtune::bag
