#include "vo/local_bundle_adjustment.hpp"

#include <ceres/ceres.h>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "vo/reprojection_error.hpp"

namespace slamtune::vo {
namespace {

struct PoseBlock {
  PoseReference reference;    // the keyframe's pose before the adjustment
  std::array<double, 6> x{};  // increment on it (see reprojection_error.hpp)
  KeyFrame* kf = nullptr;
  bool fixed = false;
  Eigen::Isometry3d current = Eigen::Isometry3d::Identity();  // reference composed with x
};

Eigen::Isometry3d to_pose(const PoseBlock& b) {
  return compose_increment(b.reference, b.x.data());
}

struct Edge {
  PoseBlock* pose;
  MapPoint* point;
  std::array<double, 3>* position;
  Observation obs;
  bool outlier = false;
};

// The keyframes and points an adjustment moves: the newest keyframe and its best covisible
// ones (free), the points they see, and the other keyframes that see those points (fixed).
struct LocalWindow {
  std::map<std::uint64_t, PoseBlock> poses;
  std::map<std::uint64_t, std::pair<MapPoint*, std::array<double, 3>>> points;
};

LocalWindow local_window(Map& map, KeyFrame& newest, const LocalBAOptions& options) {
  LocalWindow window;
  auto& poses = window.poses;
  auto& points = window.points;
  const auto add_pose = [&](KeyFrame* kf, bool fixed) {
    PoseBlock b;
    b.reference.R0 = kf->Tcw.linear();
    b.reference.t0 = kf->Tcw.translation();
    b.kf = kf;
    b.fixed = fixed;
    poses.emplace(kf->id, b);
  };
  add_pose(&newest, false);
  for (const auto id :
       newest.best_covisible(static_cast<std::size_t>(std::max(options.window - 1, 0))))
    if (auto* kf = map.keyframe(id); kf && !kf->bad) add_pose(kf, false);

  for (const auto& [id, block] : poses)
    for (const auto& p : block.kf->points)
      if (p && !p->bad && !points.contains(p->id))
        points.emplace(
            p->id, std::make_pair(p.get(), std::array<double, 3>{p->position.x(), p->position.y(),
                                                                 p->position.z()}));
  for (const auto& [id, entry] : points)
    for (const auto& [kf_id, obs] : entry.first->observations)
      if (!poses.contains(kf_id)) add_pose(obs.first, true);
  bool any_fixed = false;
  for (const auto& [id, block] : poses) any_fixed = any_fixed || block.fixed;
  if (!any_fixed) poses.begin()->second.fixed = true;  // the oldest keyframe holds the gauge
  return window;
}

// One edge per observation of a window's point, in the order of points then keyframes.
std::vector<Edge> observation_edges(LocalWindow& window) {
  std::vector<Edge> edges;
  for (auto& [id, entry] : window.points)
    for (const auto& [kf_id, obs] : entry.first->observations) {
      auto& block = window.poses.at(kf_id);
      const auto& kp = obs.first->keypoints[obs.second];
      const float ur = obs.first->right_u[obs.second];
      const double scale = (*obs.first->scales)[static_cast<std::size_t>(kp.octave)];
      edges.push_back({&block, entry.first, &entry.second,
                       Observation{kp.x, kp.y, ur > 0 ? ur : -1.0, 1.0 / scale}});
    }
  return edges;
}

// The current pose of every block, composed once per evaluation of the errors rather than once
// per observation.
void update_current(LocalWindow& window) {
  for (auto& [id, b] : window.poses) b.current = to_pose(b);
}

// The RMS reprojection error over the edges (each squared error capped at 1e6).
double rms_error(LocalWindow& window, const std::vector<Edge>& edges, const StereoCamera& camera) {
  update_current(window);
  double sum = 0;
  for (const auto& e : edges) {
    const Eigen::Vector3d x((*e.position)[0], (*e.position)[1], (*e.position)[2]);
    sum += std::min(squared_error(camera, e.obs, e.pose->current, x), 1e6);
  }
  return std::sqrt(sum / static_cast<double>(edges.size()));
}

// An edge is an outlier when its point is behind the camera or its error passes the chi2 bound.
void classify_outliers(LocalWindow& window, std::vector<Edge>& edges, const StereoCamera& camera,
                       const LocalBAOptions& options) {
  update_current(window);
  for (auto& e : edges) {
    const Eigen::Vector3d x((*e.position)[0], (*e.position)[1], (*e.position)[2]);
    const Eigen::Isometry3d& pose = e.pose->current;
    const double chi2 = e.obs.stereo() ? options.chi2_stereo : options.chi2_mono;
    e.outlier = (pose * x).z() <= 0.0 || squared_error(camera, e.obs, pose, x) > chi2;
  }
}

// Writes the adjusted poses and points back to the map, removes the outlier observations (a
// point may lose its last one and disappear) and updates what depends on them.
void write_back(Map& map, LocalWindow& window, const std::vector<Edge>& edges,
                const LocalBAOptions& options, LocalBAReport& report) {
  for (auto& [id, b] : window.poses)
    if (!b.fixed) b.kf->Tcw = to_pose(b);
  for (auto& [id, entry] : window.points)
    entry.first->position = Eigen::Vector3d(entry.second[0], entry.second[1], entry.second[2]);
  std::vector<std::pair<std::shared_ptr<MapPoint>, KeyFrame*>> remove;
  for (const auto& e : edges)
    if (e.outlier)
      remove.emplace_back(map.points().count(e.point->id) ? map.points().at(e.point->id) : nullptr,
                          e.pose->kf);
  for (auto& [point, kf] : remove)
    if (point && !point->bad) {
      map.erase_observation(*point, *kf);
      ++report.removed_observations;
    }
  for (auto& [id, entry] : window.points)
    if (map.points().count(id) && !entry.first->bad)
      map.update_point(*entry.first, options.scale_factor, options.n_levels);
  for (auto& [id, b] : window.poses)
    if (!b.fixed && !b.kf->bad) map.update_connections(*b.kf);
}

}  // namespace

LocalBAReport local_bundle_adjustment(Map& map, KeyFrame& newest, const StereoCamera& camera,
                                      const LocalBAOptions& options) {
  LocalBAReport report;
  LocalWindow window = local_window(map, newest, options);
  std::vector<Edge> edges = observation_edges(window);
  report.points = static_cast<int>(window.points.size());
  report.observations = static_cast<int>(edges.size());
  for (const auto& [id, b] : window.poses)
    (b.fixed ? report.fixed_keyframes : report.keyframes) += 1;
  if (edges.empty()) return report;
  report.rms_before = rms_error(window, edges, camera);

  // One Ceres problem serves both passes: building it (and Ceres' preprocessing of it) costs as
  // much as an iteration, and between the passes only the outlier residuals leave and the kernel
  // is switched off. Cost functions live in a deque and the two kernels are shared, so building
  // it allocates little.
  std::deque<BundleCost> costs;
  ceres::LossFunctionWrapper mono_loss(make_robust_loss(options.robust_kernel, options.chi2_mono),
                                       ceres::TAKE_OWNERSHIP);
  ceres::LossFunctionWrapper stereo_loss(
      make_robust_loss(options.robust_kernel, options.chi2_stereo), ceres::TAKE_OWNERSHIP);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // No fast removal: its hash sets cost more to fill than the few linear-time removals of
  // outliers cost. Blocks are added exactly once each, so Ceres' aliasing checks are skipped.
  problem_options.enable_fast_removal = false;
  problem_options.disable_all_safety_checks = true;
  ceres::Problem problem(problem_options);
  // Residual blocks of each edge: (u, v) and, for a stereo observation, (uR, 0).
  std::vector<std::array<ceres::ResidualBlockId, 2>> residual_ids(edges.size(), {nullptr, nullptr});
  std::set<PoseBlock*> added;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    auto& e = edges[k];
    if (added.insert(e.pose).second) {
      problem.AddParameterBlock(e.pose->x.data(), 6);
      if (e.pose->fixed) problem.SetParameterBlockConstant(e.pose->x.data());
    }
    ceres::LossFunction* loss = e.obs.stereo() ? &stereo_loss : &mono_loss;
    costs.emplace_back(camera, e.obs, e.pose->reference, BundleCost::Rows::left);
    residual_ids[k][0] =
        problem.AddResidualBlock(&costs.back(), loss, e.pose->x.data(), e.position->data());
    if (!e.obs.stereo()) continue;
    costs.emplace_back(camera, e.obs, e.pose->reference, BundleCost::Rows::right);
    residual_ids[k][1] =
        problem.AddResidualBlock(&costs.back(), loss, e.pose->x.data(), e.position->data());
  }
  const auto solve = [&](int iterations) {
    if (iterations <= 0 || problem.NumResidualBlocks() == 0) return;
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_SCHUR;
    // No explicit linear_solver_ordering: Ceres keeps a group's blocks sorted by address, which
    // would make the elimination order (and the rounding) differ between runs.
    solver.max_num_iterations = iterations;
    solver.function_tolerance = options.function_tolerance;
    solver.num_threads = options.threads;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    report.iterations += static_cast<int>(summary.iterations.size()) - 1;
  };
  solve(options.iterations);
  classify_outliers(window, edges, camera, options);
  if (options.refine_iterations > 0) {
    for (std::size_t k = 0; k < edges.size(); ++k)
      if (edges[k].outlier)
        for (auto* id : residual_ids[k])
          if (id) problem.RemoveResidualBlock(id);
    mono_loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);  // plain least squares on the inliers
    stereo_loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);
    solve(options.refine_iterations);
  }
  report.rms_after = rms_error(window, edges, camera);
  classify_outliers(window, edges, camera, options);
  write_back(map, window, edges, options, report);
  return report;
}

}  // namespace slamtune::vo
