#pragma once
// Renders what a pinhole camera sees of a StreetWorld by casting one analytic ray per pixel
// (ray-box / ray-cylinder / ray-sphere / ray-plane intersections, recessed openings included).
//
// Speed comes from three ideas: (1) per view, every primitive is projected to a screen
// rectangle and binned into 16x16-pixel tiles, sorted near to far, so a pixel tests only the
// few primitives that can cover it (and whose rectangle holds it) and stops once the next one
// starts behind its current hit; (2) anti-aliasing is adaptive: pixels whose centre sample sees
// a different surface than a neighbour get `edge_samples` samples in all (the centre one
// reused), all others one; (3) textures are mip-mapped and filtered over the pixel footprint
// from analytic ray differentials, so distant surfaces need no supersampling.

#include <Eigen/Geometry>
#include <vector>

#include "synth/stereo_rig.hpp"
#include "synth/street_world.hpp"

namespace slamtune::synth {

struct RenderSettings {
  int edge_samples = 4;  // samples at geometric edges; 1 = no anti-aliasing
  int threads = 1;       // the image does not depend on it
};

class RayCaster {
 public:
  RayCaster(const StreetWorld& world, const StereoRig& rig, RenderSettings settings);

  // Radiance in grey levels (before exposure and sensor noise), row-major width x height.
  void render(const Eigen::Isometry3d& camera_to_world, std::vector<float>& radiance) const;
  // Depth (camera z, metres) of the surface at each pixel centre; +infinity for the sky.
  void render_depth(const Eigen::Isometry3d& camera_to_world, std::vector<float>& depth) const;

  const StereoRig& rig() const { return rig_; }

 private:
  struct View;
  struct Hit;
  View make_view(const Eigen::Isometry3d& camera_to_world) const;
  Hit trace(const View& view, float px, float py) const;
  void trace4(const View& view, const float* px, const float* py, int tile, Hit* hits) const;
  void box_hit(const View& view, int index, float dx, float dy, float dz, float ix, float iy,
               float iz, float t_near, float ny, float nz, Hit& hit) const;
  void round_hit(const View& view, int index, float dx, float dy, float dz, Hit& hit) const;
  float shade(const View& view, const Hit& hit) const;
  bool shade4(const View& view, const Hit* hits, float* out) const;
  template <typename RowFn>
  void for_rows(RowFn&& fn) const;

  const StreetWorld& world_;
  StereoRig rig_;
  RenderSettings settings_;
};

}  // namespace slamtune::synth
