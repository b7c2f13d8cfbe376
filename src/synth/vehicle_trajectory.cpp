#include "synth/vehicle_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/random.hpp"

namespace slamtune::synth {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double run_duration(int frames) {
  return std::max(frames - 1, 0) / kFrameRate;
}

}  // namespace

double VehicleTrajectory::Wave::value(double x) const {
  return amplitude * std::sin(kTwoPi * frequency * x + phase);
}

double VehicleTrajectory::sum(const std::vector<Wave>& waves, double x) {
  double total = 0.0;
  for (const Wave& w : waves) total += w.value(x);
  return total;
}

VehicleTrajectory::VehicleTrajectory(TrajectoryKind kind, int frames, std::uint64_t seed)
    : frames_(std::max(frames, 1)),
      path_(kind, std::max(kNominalSpeed * run_duration(frames), 1.0), seed) {
  Rng rng(derive_seed(seed, 0x7665686963ULL));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double duration = run_duration(frames_);
  // Speed: distance(t) = v0 t + sum a_i (sin(2 pi k_i t / T + phi_i) - sin(phi_i)) with whole
  // numbers k_i, so the driven length is exactly v0 T (a loop ends where it starts) while the
  // speed varies smoothly by about +-1.2 m/s.
  if (duration > 0.0) {
    const double short_run = std::min(1.0, duration / 10.0);
    const double cycles[2] = {std::max(1.0, std::round(duration / 25.0)),
                              std::max(2.0, std::round(duration / 9.0))};
    const double speed_amplitude[2] = {0.8 * short_run, 0.4 * short_run};
    for (int i = 0; i < 2; ++i) {
      Wave w;
      w.frequency = cycles[i] / duration;
      w.amplitude = speed_amplitude[i] / (kTwoPi * w.frequency);
      w.phase = kTwoPi * unit(rng);
      speed_terms_.push_back(w);
    }
  }
  const auto waves = [&](std::vector<Wave>& out, double amplitude, double f0, double f1, int n) {
    for (int i = 0; i < n; ++i)
      out.push_back(
          {amplitude * (0.6 + 0.4 * unit(rng)), f0 + (f1 - f0) * unit(rng), kTwoPi * unit(rng)});
  };
  constexpr double kDeg = std::numbers::pi / 180.0;
  waves(pitch_road_, 0.12 * kDeg, 0.05, 0.4, 3);  // road undulation and bumps, per metre
  waves(roll_road_, 0.10 * kDeg, 0.04, 0.3, 3);
  waves(height_road_, 0.008, 0.05, 0.5, 3);
  waves(yaw_wobble_, 0.08 * kDeg, 0.1, 0.6, 2);  // steering corrections, per second
  first_inverse_ = camera_to_world(0.0).inverse();
}

double VehicleTrajectory::distance_at(double t) const {
  double s = base_speed_ * t;
  for (const Wave& w : speed_terms_) s += w.value(t) - w.amplitude * std::sin(w.phase);
  return s;
}

double VehicleTrajectory::speed_at(double t) const {
  double v = base_speed_;
  for (const Wave& w : speed_terms_)
    v += w.amplitude * kTwoPi * w.frequency * std::cos(kTwoPi * w.frequency * t + w.phase);
  return v;
}

Eigen::Isometry3d VehicleTrajectory::camera_to_world(double t) const {
  const double s = distance_at(t);
  const PathPoint p = path_.at(s);
  const double v = speed_at(t);
  const double dt = 0.05;
  const double accel = (speed_at(t + dt) - speed_at(t - dt)) / (2.0 * dt);
  const double lateral_accel = v * v * p.curvature;
  // Body motion: the nose rises when accelerating, the body leans out of a turn.
  const double pitch = 0.004 * accel + sum(pitch_road_, s);
  const double roll = -0.003 * lateral_accel + sum(roll_road_, s);
  const double yaw = p.heading + sum(yaw_wobble_, t);
  const double height = sum(height_road_, s);
  const Eigen::Matrix3d rotation = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3d(p.x, -height, p.z);
  return pose;
}

Eigen::Isometry3d VehicleTrajectory::relative_pose(int frame) const {
  if (frame == 0) return Eigen::Isometry3d::Identity();
  return first_inverse_ * camera_to_world(frame_time(frame));
}

}  // namespace slamtune::synth
