#pragma once
// Renders what a camera with a distorting lens sees: the ray caster renders a wide pinhole image
// at twice the output's resolution (it bins primitives by pinhole screen rectangles, so its rays
// must be a pinhole's), and every output pixel averages 2x2 rays, each the exact inverse of the
// lens model (dataset::CameraLens::unproject) at a quarter-pixel offset, bilinearly sampled from
// the wide image. The distortion is thus in the geometry of the rays, not a label on a pinhole
// image: a 3D point lands where the lens model projects it.

#include <vector>

#include "dataset/camera_lens.hpp"
#include "synth/stereo_rig.hpp"

namespace slamtune::synth {

class LensResampler {
 public:
  // Throws InputError when the lens sees 90 degrees or more off its axis inside the image (a
  // pinhole image cannot hold such rays).
  LensResampler(const dataset::CameraLens& lens, int width, int height);

  // The wide pinhole camera to render (baseline unused).
  const StereoRig& pinhole() const { return pinhole_; }
  // Wide radiance (pinhole().width x height) -> the distorted output image (width x height).
  void resample(const std::vector<float>& wide, std::vector<float>& out) const;

 private:
  StereoRig pinhole_;
  int width_ = 0;
  int height_ = 0;
  // Per output pixel, four sample positions in the wide image (x, y), row-major.
  std::vector<float> samples_;
};

}  // namespace slamtune::synth
