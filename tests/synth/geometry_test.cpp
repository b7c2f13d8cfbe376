// The rendered geometry obeys the rectified pinhole model exactly: a known 3D point lands where
// u = fx X / Z + cx, v = fy Y / Z + cy says, and a plane at depth Z has disparity fx b / Z.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "synth/procedural_textures.hpp"
#include "synth/ray_caster.hpp"
#include "synth/stereo_rig.hpp"

namespace slamtune::synth {
namespace {

// A world of flat materials (texture 0 = dark, 1 = bright) without the road, lit uniformly.
StreetWorld flat_world() {
  StreetWorld world;
  world.has_ground = false;
  world.textures.emplace_back(1, 1, std::vector<float>{40.0f});
  world.textures.emplace_back(1, 1, std::vector<float>{220.0f});
  world.materials.push_back({0, 1.0f, 1.0f});
  world.materials.push_back({1, 1.0f, 1.0f});
  world.ambient = 1.0f;
  world.diffuse = 0.0f;
  world.haze_distance = 1e9f;
  world.sky_horizon = world.sky_zenith = 40.0f;
  return world;
}

Primitive box(const Eigen::Vector3d& centre, const Eigen::Vector3f& half, int material) {
  Primitive p;
  p.centre = centre;
  p.half = half;
  p.side_material = p.top_material = material;
  return p;
}

TEST(Geometry, SmallRigScalesKittiIntrinsics) {
  const StereoRig kitti = kitti_rig();
  const StereoRig small = small_rig();
  EXPECT_EQ(kitti.width, 1241);
  EXPECT_EQ(kitti.height, 376);
  EXPECT_DOUBLE_EQ(kitti.fx, 718.856);
  EXPECT_DOUBLE_EQ(kitti.baseline, 0.537);
  EXPECT_EQ(small.width, 640);
  EXPECT_EQ(small.height, 192);
  EXPECT_NEAR(small.fx / kitti.fx, 640.0 / 1241.0, 1e-12);
  EXPECT_NEAR(small.fy, small.fx, 1e-12);
  EXPECT_GT(small.cx, 300.0);
  EXPECT_LT(small.cx, 330.0);
  EXPECT_GT(small.cy, 85.0);
  EXPECT_LT(small.cy, 100.0);
}

TEST(Geometry, KnownPointRendersWhereThePinholeModelSays) {
  StreetWorld world = flat_world();
  const Eigen::Vector3d point(1.3, -0.4, 9.0);
  // A thin bright square facing the camera, 0.2 m wide (~8 pixels).
  world.primitives.push_back(box(point, Eigen::Vector3f(0.1f, 0.1f, 0.001f), 1));
  const StereoRig rig = small_rig();
  const RayCaster caster(world, rig, RenderSettings{16, 1});
  Eigen::Isometry3d right = Eigen::Isometry3d::Identity();
  right.translation().x() = rig.baseline;
  for (const auto& [pose, camera_x] :
       {std::pair{Eigen::Isometry3d::Identity(), 0.0}, std::pair{right, rig.baseline}}) {
    std::vector<float> image;
    caster.render(pose, image);
    // Brightness-weighted centroid of the bright square (background 40, square 220).
    double sum = 0.0, su = 0.0, sv = 0.0;
    for (int v = 0; v < rig.height; ++v)
      for (int u = 0; u < rig.width; ++u) {
        const double w = image[static_cast<std::size_t>(v) * rig.width + u] - 40.0;
        sum += w;
        su += w * u;
        sv += w * v;
      }
    ASSERT_GT(sum, 0.0);
    // The face toward the camera is at Z - 0.001; its centre projects exactly.
    const double z = point.z() - 0.001;
    // Anti-aliasing with a 4x4 grid of samples resolves edges to a quarter pixel.
    EXPECT_NEAR(su / sum, rig.fx * (point.x() - camera_x) / z + rig.cx, 0.15);
    EXPECT_NEAR(sv / sum, rig.fy * point.y() / z + rig.cy, 0.15);
    // Exactly: a pixel centre sees the square iff the pinhole projection of the square
    // contains it.
    std::vector<float> depth;
    caster.render_depth(pose, depth);
    const double u0 = rig.fx * (point.x() - 0.1 - camera_x) / z + rig.cx;
    const double u1 = rig.fx * (point.x() + 0.1 - camera_x) / z + rig.cx;
    const double v0 = rig.fy * (point.y() - 0.1) / z + rig.cy;
    const double v1 = rig.fy * (point.y() + 0.1) / z + rig.cy;
    int inside = 0;
    for (int v = 0; v < rig.height; ++v)
      for (int u = 0; u < rig.width; ++u) {
        const bool expected = u > u0 && u < u1 && v > v0 && v < v1;
        const bool seen = std::isfinite(depth[static_cast<std::size_t>(v) * rig.width + u]);
        ASSERT_EQ(seen, expected) << "pixel " << u << "," << v;
        inside += seen ? 1 : 0;
      }
    EXPECT_GT(inside, 40);
  }
}

TEST(Geometry, DepthImageIsTheCameraZOfTheSurface) {
  StreetWorld world = flat_world();
  world.primitives.push_back(box({0.0, 0.0, 20.5}, {30.0f, 30.0f, 0.5f}, 0));
  const RayCaster caster(world, small_rig(), RenderSettings{1, 1});
  std::vector<float> depth;
  caster.render_depth(Eigen::Isometry3d::Identity(), depth);
  for (float z : depth) ASSERT_NEAR(z, 20.0f, 1e-3f);
}

// Block matching of a textured fronto-parallel plane between the left and right images.
double median_disparity(const std::vector<float>& left, const std::vector<float>& right,
                        const StereoRig& rig, int max_disparity) {
  const int half = 5;
  std::vector<double> found;
  for (int v = 20; v < rig.height - 20; v += 9) {
    for (int u = max_disparity + 20; u < rig.width - 20; u += 13) {
      std::vector<double> cost(static_cast<std::size_t>(max_disparity) + 1);
      for (int d = 0; d <= max_disparity; ++d) {
        double sad = 0.0;
        for (int dv = -half; dv <= half; ++dv)
          for (int du = -half; du <= half; ++du) {
            const std::size_t l = static_cast<std::size_t>(v + dv) * rig.width + (u + du);
            sad += std::abs(left[l] - right[l - d]);
          }
        cost[static_cast<std::size_t>(d)] = sad;
      }
      const auto best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
      if (best == 0 || best == max_disparity) continue;
      const double c0 = cost[best - 1], c1 = cost[best], c2 = cost[best + 1];
      const double denom = c0 - 2.0 * c1 + c2;
      if (denom <= 0.0) continue;
      found.push_back(best + 0.5 * (c0 - c2) / denom);  // parabola through the minimum
    }
  }
  EXPECT_GT(found.size(), 200u);
  std::nth_element(found.begin(), found.begin() + found.size() / 2, found.end());
  return found[found.size() / 2];
}

TEST(Geometry, DisparityOfAPlaneAtDepthZIsFxTimesBaselineOverZ) {
  StreetWorld world;
  world.has_ground = false;
  world.textures.push_back(make_procedural_texture(Surface::plaster, 512, 3));
  world.materials.push_back({0, 200.0f, 1.0f});
  world.haze_distance = 1e9f;
  const StereoRig rig = small_rig();
  for (const double depth : {6.0, 11.0}) {
    world.primitives = {box({0.0, 0.0, depth + 1.0}, {40.0f, 40.0f, 1.0f}, 0)};
    const RayCaster caster(world, rig, RenderSettings{4, 1});
    std::vector<float> left, right;
    caster.render(Eigen::Isometry3d::Identity(), left);
    Eigen::Isometry3d right_pose = Eigen::Isometry3d::Identity();
    right_pose.translation().x() = rig.baseline;
    caster.render(right_pose, right);
    const double expected = rig.disparity_at_depth(depth);
    EXPECT_NEAR(median_disparity(left, right, rig, static_cast<int>(expected) + 15), expected, 0.1)
        << "plane at " << depth << " m";
  }
}

}  // namespace
}  // namespace slamtune::synth
