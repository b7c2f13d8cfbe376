// Compiled as C++17 (see ros_bag_io.hpp): the only file that includes ROS headers.
#include "bag/ros_bag_io.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <utility>

namespace slamtune::bag {
namespace {

std::int64_t nanoseconds(const ros::Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1000000000LL + static_cast<std::int64_t>(t.nsec);
}

ros::Time ros_time(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(ns));
  return t;
}

template <typename Point, typename Quaternion>
BagPose pose_of(std::int64_t stamp, const Point& p, const Quaternion& q) {
  BagPose pose;
  pose.stamp_ns = stamp;
  pose.position[0] = p.x;
  pose.position[1] = p.y;
  pose.position[2] = p.z;
  pose.orientation[0] = q.w;
  pose.orientation[1] = q.x;
  pose.orientation[2] = q.y;
  pose.orientation[3] = q.z;
  return pose;
}

template <typename Point, typename Quaternion>
void set_pose(const BagPose& pose, Point& p, Quaternion& q) {
  p.x = pose.position[0];
  p.y = pose.position[1];
  p.z = pose.position[2];
  q.w = pose.orientation[0];
  q.x = pose.orientation[1];
  q.y = pose.orientation[2];
  q.z = pose.orientation[3];
}

void open_for_reading(rosbag::Bag& bag, const std::string& file) {
  try {
    bag.open(file, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw BagReadError(e.what());
  }
}

}  // namespace

std::map<std::string, std::string> bag_topic_types(const std::string& file) {
  rosbag::Bag bag;
  open_for_reading(bag, file);
  std::map<std::string, std::string> types;
  try {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;
  } catch (const rosbag::BagException& e) {
    throw BagReadError(e.what());
  }
  return types;
}

std::uint64_t visit_bag(const std::string& file, const std::vector<std::string>& topics,
                        const std::function<void(const std::string&, BagImage&)>& on_image,
                        const std::function<void(const std::string&, const BagPose&)>& on_pose) {
  rosbag::Bag bag;
  open_for_reading(bag, file);
  std::uint64_t bytes = 0;
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : view) {
      bytes += m.size();
      const std::string& type = m.getDataType();
      if (type == kImageType) {
        const auto msg = m.instantiate<sensor_msgs::Image>();
        BagImage image;
        image.stamp_ns = nanoseconds(msg->header.stamp);
        image.encoding = msg->encoding;
        image.width = msg->width;
        image.height = msg->height;
        image.step = msg->step;
        image.data = std::move(msg->data);
        on_image(m.getTopic(), image);
      } else if (type == kCompressedImageType) {
        const auto msg = m.instantiate<sensor_msgs::CompressedImage>();
        BagImage image;
        image.compressed = true;
        image.stamp_ns = nanoseconds(msg->header.stamp);
        image.format = msg->format;
        image.data = std::move(msg->data);
        on_image(m.getTopic(), image);
      } else if (type == kPoseStampedType) {
        const auto msg = m.instantiate<geometry_msgs::PoseStamped>();
        on_pose(m.getTopic(),
                pose_of(nanoseconds(msg->header.stamp), msg->pose.position, msg->pose.orientation));
      } else if (type == kTransformStampedType) {
        const auto msg = m.instantiate<geometry_msgs::TransformStamped>();
        on_pose(m.getTopic(), pose_of(nanoseconds(msg->header.stamp), msg->transform.translation,
                                      msg->transform.rotation));
      } else if (type == kOdometryType) {
        const auto msg = m.instantiate<nav_msgs::Odometry>();
        on_pose(m.getTopic(), pose_of(nanoseconds(msg->header.stamp), msg->pose.pose.position,
                                      msg->pose.pose.orientation));
      }
    }
  } catch (const rosbag::BagException& e) {
    throw BagReadError(e.what());
  } catch (const ros::Exception& e) {
    throw BagReadError(e.what());
  }
  return bytes;
}

struct BagWriter::State {
  rosbag::Bag bag;
};

BagWriter::BagWriter(const std::string& file) : state_(std::make_unique<State>()) {
  state_->bag.open(file, rosbag::bagmode::Write);
}

BagWriter::~BagWriter() = default;

void BagWriter::write_image(const std::string& topic, const BagImage& image) {
  const ros::Time stamp = ros_time(image.stamp_ns);
  if (image.compressed) {
    sensor_msgs::CompressedImage msg;
    msg.header.stamp = stamp;
    msg.format = image.format;
    msg.data = image.data;
    state_->bag.write(topic, stamp, msg);
  } else {
    sensor_msgs::Image msg;
    msg.header.stamp = stamp;
    msg.encoding = image.encoding;
    msg.width = image.width;
    msg.height = image.height;
    msg.step = image.step;
    msg.data = image.data;
    state_->bag.write(topic, stamp, msg);
  }
}

void BagWriter::write_pose(const std::string& topic, const std::string& type, const BagPose& pose) {
  const ros::Time stamp = ros_time(pose.stamp_ns);
  if (type == kPoseStampedType) {
    geometry_msgs::PoseStamped msg;
    msg.header.stamp = stamp;
    set_pose(pose, msg.pose.position, msg.pose.orientation);
    state_->bag.write(topic, stamp, msg);
  } else if (type == kTransformStampedType) {
    geometry_msgs::TransformStamped msg;
    msg.header.stamp = stamp;
    set_pose(pose, msg.transform.translation, msg.transform.rotation);
    state_->bag.write(topic, stamp, msg);
  } else {
    nav_msgs::Odometry msg;
    msg.header.stamp = stamp;
    set_pose(pose, msg.pose.pose.position, msg.pose.pose.orientation);
    state_->bag.write(topic, stamp, msg);
  }
}

void BagWriter::close() {
  state_->bag.close();
}

}  // namespace slamtune::bag
