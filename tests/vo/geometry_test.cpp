#include <gtest/gtest.h>

#include <random>

#include "vo/local_bundle_adjustment.hpp"
#include "vo/map.hpp"
#include "vo/pnp_ransac.hpp"
#include "vo/pose_optimizer.hpp"

using namespace slamtune;
using namespace slamtune::vo;

namespace {

const StereoCamera kCamera{718.856, 718.856, 607.19, 185.22, 0.537, 1241, 376};

Eigen::Isometry3d make_pose(double yaw, const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  pose.translation() = t;
  return pose;
}

// Points in front of a camera at the origin, 4-40 m deep, spread over the image.
std::vector<Eigen::Vector3d> scene(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), z(4.0, 40.0);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double depth = z(rng);
    points.emplace_back(u(rng) * 0.8 * depth, u(rng) * 0.25 * depth, depth);
  }
  return points;
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / M_PI;
}

}  // namespace

TEST(PnpRansac, RecoversThePoseDespiteOutliers) {
  std::mt19937_64 gen(1);
  const auto world = scene(200, gen);
  const Eigen::Isometry3d Tcw = make_pose(0.05, {0.3, -0.1, -1.2});
  std::normal_distribution<double> noise(0.0, 0.5);
  std::uniform_real_distribution<double> anywhere(0.0, 1.0);
  std::vector<Correspondence> c;
  std::size_t outliers = 0;
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3d pc = Tcw * world[i];
    if (pc.z() <= 0.5) continue;
    Eigen::Vector2d px = kCamera.project(pc) + Eigen::Vector2d(noise(gen), noise(gen));
    if (i % 10 < 3) {  // 30 % gross outliers anywhere in the image
      px = {anywhere(gen) * kCamera.width, anywhere(gen) * kCamera.height};
      ++outliers;
    }
    c.push_back({world[i], px, 1.0});
  }
  Rng rng(7);
  PnpOptions o;
  o.max_iterations = 300;
  const auto result = pnp_ransac(c, kCamera, o, rng);
  ASSERT_TRUE(result.has_value());
  EXPECT_LT((result->Tcw.translation() - Tcw.translation()).norm(), 0.05);
  EXPECT_LT(rotation_error_deg(result->Tcw, Tcw), 0.2);
  EXPECT_GE(result->inlier_count, static_cast<int>(c.size() - outliers) * 9 / 10);
  EXPECT_LE(result->inlier_count, static_cast<int>(c.size() - outliers) + 5);
}

TEST(PnpRansac, SameSeedSameResultAndTooFewPointsFail) {
  std::mt19937_64 gen(2);
  const auto world = scene(60, gen);
  const Eigen::Isometry3d Tcw = make_pose(-0.1, {0.0, 0.0, -0.5});
  std::vector<Correspondence> c;
  for (const auto& p : world) c.push_back({p, kCamera.project(Tcw * p), 1.0});
  Rng a(5), b(5);
  const auto ra = pnp_ransac(c, kCamera, PnpOptions{}, a);
  const auto rb = pnp_ransac(c, kCamera, PnpOptions{}, b);
  ASSERT_TRUE(ra && rb);
  EXPECT_EQ(ra->Tcw.matrix(), rb->Tcw.matrix());
  c.resize(10);
  Rng r(1);
  EXPECT_FALSE(pnp_ransac(c, kCamera, PnpOptions{}, r).has_value());  // below PnP.minInliers
}

TEST(PoseOptimizer, ConvergesFromAPerturbedPoseAndFlagsOutliers) {
  std::mt19937_64 gen(3);
  const auto world = scene(300, gen);
  const Eigen::Isometry3d Tcw = make_pose(0.02, {0.1, 0.0, -0.9});
  Frame frame;
  frame.scales = std::make_shared<const std::vector<double>>(std::vector<double>{1.0, 1.2});
  std::normal_distribution<double> noise(0.0, 0.3);
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3d pc = Tcw * world[i];
    Eigen::Vector2d px = kCamera.project(pc) + Eigen::Vector2d(noise(gen), noise(gen));
    if (i % 20 == 0) px += Eigen::Vector2d(25, -15);  // outliers
    KeyPoint kp;
    kp.x = static_cast<float>(px.x());
    kp.y = static_cast<float>(px.y());
    frame.keypoints.push_back(kp);
    frame.right_u.push_back(i % 2 ? static_cast<float>(kCamera.project_right(pc) + noise(gen))
                                  : -1.0f);
    frame.depth.push_back(i % 2 ? static_cast<float>(pc.z()) : -1.0f);
    auto point = std::make_shared<MapPoint>();
    point->position = world[i];
    frame.points.push_back(point);
  }
  frame.outlier.assign(frame.size(), false);
  frame.Tcw = make_pose(0.0, {0.0, 0.1, -0.6});  // 32 cm and 1.1 degrees off
  const int inliers = optimize_pose(frame, kCamera, PoseOptimizerOptions{});
  EXPECT_LT((frame.Tcw.translation() - Tcw.translation()).norm(), 0.02);
  EXPECT_LT(rotation_error_deg(frame.Tcw, Tcw), 0.05);
  int flagged = 0;
  for (std::size_t i = 0; i < frame.size(); i += 20) flagged += frame.outlier[i] ? 1 : 0;
  EXPECT_EQ(flagged, 15);
  EXPECT_GE(inliers, 270);
}

// Local BA on a small map: three keyframes observe points whose positions (and two poses) were
// disturbed; the adjustment must lower the reprojection error and move the points back.
TEST(LocalBundleAdjustment, LowersReprojectionError) {
  std::mt19937_64 gen(4);
  const auto world = scene(150, gen);
  const std::vector<Eigen::Isometry3d> truth{make_pose(0, {0, 0, 0}), make_pose(0.02, {0, 0, -1.0}),
                                             make_pose(0.04, {0.05, 0, -2.0})};
  Map map;
  auto scales = std::make_shared<const std::vector<double>>(std::vector<double>{1.0});
  std::vector<std::shared_ptr<KeyFrame>> kfs;
  for (const auto& pose : truth) {
    Frame f;
    f.Tcw = pose;
    f.scales = scales;
    for (const auto& p : world) {
      const Eigen::Vector3d pc = pose * p;
      KeyPoint kp;
      const Eigen::Vector2d uv = kCamera.project(pc);
      kp.x = static_cast<float>(uv.x());
      kp.y = static_cast<float>(uv.y());
      f.keypoints.push_back(kp);
      f.descriptors.push_back(Descriptor{});
      f.right_u.push_back(static_cast<float>(kCamera.project_right(pc)));
      f.depth.push_back(static_cast<float>(pc.z()));
    }
    kfs.push_back(map.add_keyframe(f));
  }
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<std::shared_ptr<MapPoint>> points;
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3d disturbed =
        world[i] + Eigen::Vector3d(noise(gen), noise(gen), noise(gen));
    auto p = map.add_point(disturbed, *kfs[0], i);
    map.add_observation(*p, *kfs[1], i);
    map.add_observation(*p, *kfs[2], i);
    map.update_point(*p, 1.2, 1);
    points.push_back(p);
  }
  for (auto& kf : kfs) map.update_connections(*kf);
  kfs[1]->Tcw.translation() += Eigen::Vector3d(0.03, -0.02, 0.04);
  kfs[2]->Tcw.translation() += Eigen::Vector3d(-0.04, 0.02, 0.03);
  LocalBAOptions o;
  o.window = 3;
  o.iterations = 10;
  o.refine_iterations = 10;
  o.chi2_stereo = 1e9;  // exact data: keep every observation
  o.chi2_mono = 1e9;
  o.n_levels = 1;
  const auto report = local_bundle_adjustment(map, *kfs[2], kCamera, o);
  EXPECT_EQ(report.keyframes + report.fixed_keyframes, 3);
  EXPECT_GE(report.fixed_keyframes, 1);
  EXPECT_GT(report.rms_before, 1.0);
  EXPECT_LT(report.rms_after, 0.05 * report.rms_before);
  double before = 0, after = 0;
  for (std::size_t i = 0; i < world.size(); ++i) after += (points[i]->position - world[i]).norm();
  before = 0.05 * std::sqrt(3.0) * static_cast<double>(world.size());
  EXPECT_LT(after, 0.5 * before);
  EXPECT_LT((kfs[1]->Tcw.translation() - truth[1].translation()).norm(), 0.01);
}

TEST(Map, ErasingAKeyframeRemovesPointsOnlyItSaw) {
  Map map;
  Frame f;
  f.scales = std::make_shared<const std::vector<double>>(std::vector<double>{1.0});
  f.keypoints.resize(2);
  f.descriptors.resize(2);
  f.right_u.assign(2, 10.0f);
  f.depth.assign(2, 5.0f);
  auto a = map.add_keyframe(f);
  auto b = map.add_keyframe(f);
  auto shared = map.add_point({0, 0, 5}, *a, 0);
  map.add_observation(*shared, *b, 0);
  auto only_a = map.add_point({1, 0, 5}, *a, 1);
  map.update_connections(*a);
  EXPECT_EQ(b->covisibility.at(a->id), 1);
  map.erase_keyframe(*a);
  EXPECT_EQ(map.keyframes().size(), 1u);
  EXPECT_TRUE(only_a->bad);
  EXPECT_FALSE(shared->bad);
  EXPECT_EQ(shared->observation_count(), 1);
  EXPECT_TRUE(b->covisibility.empty());
  EXPECT_EQ(map.points().size(), 1u);
}
