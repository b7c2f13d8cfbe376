#pragma once
// Lays out a street along a path: sidewalks with curbs, buildings with recessed windows and
// doors, parked cars, poles and trees on both sides, none of them intruding on the driven lane
// anywhere along the path (checked against the whole path, so curves and loops stay clear).

#include <cstdint>
#include <vector>

#include "synth/mip_texture.hpp"
#include "synth/street_path.hpp"
#include "synth/street_world.hpp"

namespace slamtune::synth {

struct LayoutOptions {
  std::uint64_t seed = 1;
  int texture_size = 1024;  // procedural texture side (power of two)
  // When not empty, these photographs texture every surface instead of procedural textures.
  std::vector<MipTexture> photos;
};

StreetWorld build_street_world(const StreetPath& path, LayoutOptions options);

// Distance from a ground point (x, z) to the nearest point of a path (exposed for tests).
class PathDistance {
 public:
  explicit PathDistance(const StreetPath& path, double spacing = 0.5);
  double operator()(double x, double z) const;

 private:
  double cell_ = 10.0;
  double min_x_ = 0.0, min_z_ = 0.0;
  int nx_ = 0, nz_ = 0;
  std::vector<std::vector<Eigen::Vector2d>> cells_;
};

}  // namespace slamtune::synth
