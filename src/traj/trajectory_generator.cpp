#include "traj/trajectory_generator.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "core/random.hpp"

namespace slamtune::traj {

TrajectoryPair generate_trajectory_pair(const GeneratorOptions& options) {
  TrajectoryPair pair;
  const std::size_t n = options.poses;
  pair.reference.reserve(n, true);
  pair.estimate.reserve(n, true);

  Rng rng(derive_seed(options.seed, 0));
  std::normal_distribution<double> normal(0.0, 1.0);

  // The loop: a radius that breathes with the angle, so curvature varies; one lap takes about
  // 2 km, so long trajectories go round many times with a slowly turning heading.
  const double lap_length = 2000.0;
  const double step = options.speed * options.frame_interval;
  const Eigen::AngleAxisd offset_rotation(0.3, Eigen::Vector3d(0.2, -0.1, 1.0).normalized());
  const Eigen::Vector3d offset_translation(5.0, -3.0, 1.5);
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();
  const double rotation_noise = options.rotation_noise_deg * std::numbers::pi / 180.0;

  auto position_at = [&](double s) {
    const double angle = 2.0 * std::numbers::pi * s / lap_length;
    const double radius = 300.0 + 60.0 * std::sin(3.0 * angle) + 0.01 * s / lap_length;
    return Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle),
                           4.0 * std::sin(2.0 * angle) + 1.5 * std::sin(7.0 * angle));
  };

  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) * step;
    const Eigen::Vector3d p = position_at(s);
    const Eigen::Vector3d ahead = position_at(s + 0.5 * step) - position_at(s - 0.5 * step);
    const double yaw = std::atan2(ahead.y(), ahead.x());
    const double pitch = -std::atan2(ahead.z(), ahead.head<2>().norm());
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
            .normalized();
    const double stamp = 1e9 + static_cast<double>(i) * options.frame_interval;
    pair.reference.push_back(stamp, p, q);

    drift += options.drift_per_step * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d noise =
        options.noise * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Vector3d est_p =
        options.scale * (offset_rotation * p + offset_translation) + drift + noise;
    const Eigen::Vector3d axis_noise =
        rotation_noise * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const Eigen::Quaterniond jitter(
        Eigen::AngleAxisd(axis_noise.norm(), axis_noise.norm() > 0 ? axis_noise.normalized()
                                                                   : Eigen::Vector3d::UnitZ()));
    pair.estimate.push_back(stamp, est_p,
                            (Eigen::Quaterniond(offset_rotation) * q * jitter).normalized());
  }
  return pair;
}

}  // namespace slamtune::traj
