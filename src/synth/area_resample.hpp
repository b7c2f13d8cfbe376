#pragma once
// Shrinking a grey-level image by averaging: every output pixel is the mean of the input area
// it covers (partly covered input pixels weigh by the covered fraction), so a photograph made
// smaller for a texture keeps its mean and loses detail without aliasing.

#include <cstdint>
#include <vector>

namespace slamtune::synth {

// `pixels` row-major width x height; 0 < out_width <= width, 0 < out_height <= height.
// Returns out_width * out_height grey levels (not rounded).
std::vector<float> area_downsample(const std::vector<std::uint8_t>& pixels, int width, int height,
                                   int out_width, int out_height);

}  // namespace slamtune::synth
