#pragma once
// Real photographs as textures (--textures DIR): every PNG/JPG in the folder, in name order,
// converted to grey levels and resampled to power-of-two sides so they tile and mip-map.

#include <filesystem>
#include <vector>

#include "synth/mip_texture.hpp"

namespace slamtune::synth {

// At most `max_count` photos, spread evenly over the sorted file list. Throws InputError when
// the folder has no image file or an image cannot be decoded (naming the file).
std::vector<MipTexture> load_photo_textures(const std::filesystem::path& dir, int max_count = 12,
                                            int max_side = 1024);

// The image files (.png, .jpg, .jpeg, any case) of a folder, sorted by name.
std::vector<std::filesystem::path> list_image_files(const std::filesystem::path& dir);

}  // namespace slamtune::synth
