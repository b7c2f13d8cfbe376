#pragma once
// The 3D scene: analytic primitives (oriented boxes, vertical cylinders, spheres) standing on
// an infinite road plane, with the materials that texture them. Building facades carry a grid
// of recessed openings (windows, shop windows, doors) that the ray caster treats as real relief.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "synth/mip_texture.hpp"

namespace slamtune::synth {

struct Material {
  int texture = 0;  // index into StreetWorld::textures
  float texels_per_metre = 128.0f;
  float gain = 1.0f;  // albedo multiplier
};

enum class Shape : std::uint8_t { box, cylinder, sphere };

// Openings recessed into the face x = facade_sign * half.x of a box. Face coordinates: u along
// local z from -half.z, v = height above the box bottom (local y points down, as the world's).
struct OpeningGrid {
  float facade_sign = -1.0f;
  float margin = 1.0f;   // u of the first column's left edge
  float spacing = 3.0f;  // column pitch along u
  int columns = 0;
  float window_width = 1.2f;
  float floor_height = 3.0f;
  int floors = 0;     // upper floors with windows (ground floor excluded)
  float sill = 0.9f;  // window bottom above the floor
  float window_height = 1.5f;
  float depth = 0.25f;  // recess depth
  int door_every = 3;   // ground floor: every n-th column a door, the rest shop windows
  int door_phase = 1;
  int glass_material = 0;
  int door_material = 0;
};

struct Primitive {
  Shape shape = Shape::box;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double yaw = 0.0;  // rotation about the world y axis: local z -> (sin yaw, 0, cos yaw)
  // Box: half extents. Cylinder (axis local y): x = radius, y = half height. Sphere: x = radius.
  Eigen::Vector3f half = Eigen::Vector3f::Ones();
  int side_material = 0;
  int top_material = 0;
  float gain = 1.0f;      // per-object albedo variation
  float u_offset = 0.0f;  // per-object texture offset in metres, so objects do not repeat
  float v_offset = 0.0f;
  int openings = -1;  // index into StreetWorld::opening_grids, -1 = plain faces
};

struct StreetWorld {
  std::vector<MipTexture> textures;
  std::vector<Material> materials;
  std::vector<Primitive> primitives;
  std::vector<OpeningGrid> opening_grids;
  bool has_ground = true;
  double ground_y = 1.65;  // the road plane y = ground_y (world y points down)
  int ground_material = 0;
  int ground_stain_material = -1;  // optional large-scale modulation breaking the road's tiling
  Eigen::Vector3f sun_direction = Eigen::Vector3f(0.3f, -0.7f, 0.4f).normalized();  // toward sun
  float ambient = 0.55f;
  float diffuse = 0.6f;
  float sky_horizon = 215.0f;  // sky brightness at the horizon and at the zenith
  float sky_zenith = 185.0f;
  float haze_distance = 700.0f;  // metres at which surfaces have faded 63 % toward the horizon
};

}  // namespace slamtune::synth
