#include "vo/pose_optimizer.hpp"

#include <ceres/ceres.h>

#include <deque>
#include <memory>

#include "vo/map.hpp"
#include "vo/reprojection_error.hpp"

namespace slamtune::vo {

int optimize_pose(Frame& frame, const StereoCamera& camera, const PoseOptimizerOptions& options) {
  std::vector<std::size_t> used;
  std::vector<Observation> observations;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (!frame.points[i]) continue;
    frame.outlier[i] = false;
    used.push_back(i);
    const auto& kp = frame.keypoints[i];
    observations.push_back(
        {kp.x, kp.y, frame.right_u[i] > 0 ? frame.right_u[i] : -1.0, 1.0 / frame.scale(i)});
  }
  if (used.size() < 3) return 0;

  PoseBlock7 pose_block = to_block(frame.Tcw);
  // Cost functions, kernels and the manifold are made once and shared by the rounds' problems
  // (each round has its own inlier set), so a round allocates little.
  std::deque<PoseCost> costs;
  for (std::size_t k = 0; k < used.size(); ++k)
    costs.emplace_back(camera, observations[k], frame.points[used[k]]->position);
  const std::unique_ptr<ceres::LossFunction> mono_loss(
      make_robust_loss(options.robust_kernel, options.chi2_mono));
  const std::unique_ptr<ceres::LossFunction> stereo_loss(
      make_robust_loss(options.robust_kernel, options.chi2_stereo));
  PoseManifold manifold;
  int inliers = 0;
  for (int round = 0; round < options.rounds; ++round) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    problem.AddParameterBlock(pose_block.data(), 7, &manifold);
    // The kernel only in the first rounds: the last round fits the inliers by least squares.
    const bool robust = round < options.rounds - 1 || options.rounds == 1;
    int active = 0;
    for (std::size_t k = 0; k < used.size(); ++k) {
      if (frame.outlier[used[k]]) continue;
      ceres::LossFunction* loss =
          robust ? (observations[k].stereo() ? stereo_loss.get() : mono_loss.get()) : nullptr;
      problem.AddResidualBlock(&costs[k], loss, pose_block.data());
      ++active;
    }
    if (active < 3) break;
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.iterations;
    solver.num_threads = options.threads;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);

    const Eigen::Isometry3d pose = from_block(pose_block.data());
    inliers = 0;
    for (std::size_t k = 0; k < used.size(); ++k) {
      const std::size_t i = used[k];
      const auto& obs = observations[k];
      const double e = squared_error(camera, obs, pose, frame.points[i]->position);
      frame.outlier[i] = e > (obs.stereo() ? options.chi2_stereo : options.chi2_mono);
      if (!frame.outlier[i]) ++inliers;
    }
    if (inliers < 10 && round > 0) break;
  }
  frame.Tcw = from_block(pose_block.data());
  return inliers;
}

}  // namespace slamtune::vo
