#pragma once
// How the car (and the left camera on its roof) moves along the street: a smooth speed profile
// around 10 m/s, and the small pitch, roll, yaw and height motions of a real car (body pitch
// with acceleration, roll in turns, road roughness). Gives the exact camera pose at any time,
// which is what makes the ground truth exact (and what motion blur samples between frames).

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "synth/street_path.hpp"
#include "synth/synth_options.hpp"

namespace slamtune::synth {

inline constexpr double kFrameRate = 10.0;     // Hz, as KITTI
inline constexpr double kNominalSpeed = 10.0;  // m/s
inline constexpr double kCameraHeight = 1.65;  // metres above the road, as KITTI's camera 0

class VehicleTrajectory {
 public:
  VehicleTrajectory(TrajectoryKind kind, int frames, std::uint64_t seed);

  int frames() const { return frames_; }
  double frame_time(int frame) const { return frame / kFrameRate; }
  double duration() const { return frame_time(frames_ - 1); }
  // Arc length driven at time t (metres).
  double distance_at(double t) const;
  double speed_at(double t) const;
  // Left camera to world (world = street frame: y down, the road is the plane y = kCameraHeight).
  Eigen::Isometry3d camera_to_world(double t) const;
  // Left camera pose of `frame` in the frame of the left camera at frame 0 (poses.txt).
  Eigen::Isometry3d relative_pose(int frame) const;

  const StreetPath& path() const { return path_; }

 private:
  struct Wave {
    double amplitude = 0.0;
    double frequency = 0.0;  // per second or per metre, by use
    double phase = 0.0;
    double value(double x) const;
  };
  static double sum(const std::vector<Wave>& waves, double x);

  int frames_ = 0;
  StreetPath path_;
  double base_speed_ = kNominalSpeed;
  std::vector<Wave> speed_terms_;  // distance offsets in metres over time (periodic over the run)
  std::vector<Wave> pitch_road_;   // radians over distance
  std::vector<Wave> roll_road_;
  std::vector<Wave> height_road_;  // metres over distance
  std::vector<Wave> yaw_wobble_;   // radians over time
  Eigen::Isometry3d first_inverse_ = Eigen::Isometry3d::Identity();
};

}  // namespace slamtune::synth
