#include "vo/pnp_ransac.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace slamtune::vo {
namespace {

int count_inliers(const std::vector<Correspondence>& c, const StereoCamera& camera,
                  const Eigen::Isometry3d& Tcw, double threshold, std::vector<bool>* mask) {
  int n = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3d pc = Tcw * c[i].world;
    bool inlier = false;
    if (pc.z() > 0.0) {
      const double limit = threshold * c[i].scale;
      inlier = (camera.project(pc) - c[i].pixel).squaredNorm() <= limit * limit;
    }
    if (mask) (*mask)[i] = inlier;
    n += inlier ? 1 : 0;
  }
  return n;
}

std::optional<Eigen::Isometry3d> solve(const std::vector<Correspondence>& c,
                                       const std::vector<std::size_t>& indices,
                                       const StereoCamera& camera, int method,
                                       const Eigen::Isometry3d* guess) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const auto i : indices) {
    object.emplace_back(c[i].world.x(), c[i].world.y(), c[i].world.z());
    image.emplace_back(c[i].pixel.x(), c[i].pixel.y());
  }
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  if (guess) {
    cv::Mat r;
    cv::eigen2cv(Eigen::Matrix3d(guess->linear()), r);
    cv::Rodrigues(r, rvec);
    cv::eigen2cv(Eigen::Vector3d(guess->translation()), tvec);
  }
  bool ok = false;
  try {
    ok = cv::solvePnP(object, image, k, cv::noArray(), rvec, tvec, guess != nullptr, method);
  } catch (const cv::Exception&) {
    return std::nullopt;  // degenerate sample
  }
  if (!ok || rvec.empty()) return std::nullopt;
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  cv::cv2eigen(r, rotation);
  cv::cv2eigen(tvec, translation);
  if (!rotation.allFinite() || !translation.allFinite()) return std::nullopt;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

}  // namespace

std::optional<PnpResult> pnp_ransac(const std::vector<Correspondence>& c,
                                    const StereoCamera& camera, const PnpOptions& options,
                                    Rng& rng) {
  if (c.size() < 4 || static_cast<int>(c.size()) < options.min_inliers) return std::nullopt;
  int best = -1;
  Eigen::Isometry3d best_pose = Eigen::Isometry3d::Identity();
  int needed = options.max_iterations;
  std::vector<std::size_t> sample(4);
  for (int iteration = 0; iteration < std::min(needed, options.max_iterations); ++iteration) {
    // Four distinct indices drawn by rejection from the seeded engine.
    for (std::size_t k = 0; k < 4; ++k) {
      std::size_t candidate = 0;
      do {
        candidate = static_cast<std::size_t>(rng() % c.size());
      } while (std::find(sample.begin(), sample.begin() + static_cast<std::ptrdiff_t>(k),
                         candidate) != sample.begin() + static_cast<std::ptrdiff_t>(k));
      sample[k] = candidate;
    }
    const auto pose = solve(c, sample, camera, cv::SOLVEPNP_AP3P, nullptr);
    if (!pose) continue;
    const int inliers = count_inliers(c, camera, *pose, options.threshold, nullptr);
    if (inliers > best) {
      best = inliers;
      best_pose = *pose;
      // Adaptive stop: iterations for `confidence` of drawing one all-inlier sample.
      const double w = static_cast<double>(inliers) / static_cast<double>(c.size());
      const double p_good = std::pow(w, 4);
      if (p_good >= 1.0 - 1e-12) {
        needed = 0;
      } else if (p_good > 0) {
        needed =
            static_cast<int>(std::ceil(std::log(1 - options.confidence) / std::log(1 - p_good)));
      }
    }
  }
  if (best < options.min_inliers) return std::nullopt;
  PnpResult result;
  result.inliers.assign(c.size(), false);
  count_inliers(c, camera, best_pose, options.threshold, &result.inliers);
  // Refit on all inliers (iterative, from the best hypothesis), keep it if it does not lose any.
  std::vector<std::size_t> inlier_indices;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (result.inliers[i]) inlier_indices.push_back(i);
  if (const auto refined = solve(c, inlier_indices, camera, cv::SOLVEPNP_ITERATIVE, &best_pose)) {
    std::vector<bool> mask(c.size(), false);
    if (count_inliers(c, camera, *refined, options.threshold, &mask) >= best) {
      best_pose = *refined;
      result.inliers = mask;
    }
  }
  result.Tcw = best_pose;
  result.inlier_count =
      static_cast<int>(std::count(result.inliers.begin(), result.inliers.end(), true));
  return result;
}

}  // namespace slamtune::vo
