#pragma once
// `slamtune dataset from-bag`: a ROS 1 bag's stereo images (and ground truth) as an ASL folder,
// so every sequence reader of slamtune takes a robot's own recording.
//   images: sensor_msgs/Image (mono8, bgr8, rgb8: written as 8-bit grey PNG) or
//           sensor_msgs/CompressedImage (PNG or JPEG bytes, written as they are);
//   ground truth: geometry_msgs/PoseStamped, geometry_msgs/TransformStamped or nav_msgs/Odometry,
//           written as mav0/state_groundtruth_estimate0/data.csv (EuRoC CSV);
//   calibration: a Kalibr camchain.yaml, or the two cameras' ASL sensor.yaml files.
// Messages are read one at a time in the bag's order and written straight out: memory does not
// grow with the bag (only the stamps and file names are kept, to sort data.csv).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace slamtune::bag {

struct BagToAslOptions {
  std::filesystem::path bag;
  std::string left_topic;
  std::string right_topic;
  std::optional<std::string> ground_truth_topic;
  // One camchain.yaml (Kalibr: cam0, cam1), or two sensor.yaml files (left, right).
  std::vector<std::filesystem::path> calibration;
  std::filesystem::path out;
};

struct BagToAslSummary {
  std::size_t left_images = 0;
  std::size_t right_images = 0;
  std::size_t ground_truth_poses = 0;
  std::uint64_t bytes_read = 0;  // of message data
  double seconds = 0.0;
};

// Throws InputError naming the bag (and the topic) when it cannot be read, a topic is absent or
// of another message type, an image's encoding cannot be read, a camera has two images of one
// stamp; naming the calibration file and line when it is unusable.
BagToAslSummary bag_to_asl(const BagToAslOptions& options);

}  // namespace slamtune::bag
