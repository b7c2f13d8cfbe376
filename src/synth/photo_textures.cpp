#include "synth/photo_textures.hpp"

#include <algorithm>
#include <cctype>

#include "core/input_error.hpp"
#include "dataset/image_file.hpp"
#include "synth/area_resample.hpp"

namespace slamtune::synth {
namespace {

int power_of_two_at_most(int n) {
  int p = 1;
  while (p * 2 <= n) p *= 2;
  return p;
}

}  // namespace

std::vector<std::filesystem::path> list_image_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") files.push_back(entry.path());
  }
  if (ec) throw InputError(dir.string(), 0, "--textures folder cannot be read: " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<MipTexture> load_photo_textures(const std::filesystem::path& dir, int max_count,
                                            int max_side) {
  const std::vector<std::filesystem::path> files = list_image_files(dir);
  if (files.empty())
    throw InputError(dir.string(), 0,
                     "--textures folder holds no .png/.jpg/.jpeg image: give a folder of photos");
  const std::size_t count = std::min(files.size(), static_cast<std::size_t>(max_count));
  std::vector<MipTexture> textures;
  for (std::size_t i = 0; i < count; ++i) {
    const std::filesystem::path& file = files[i * files.size() / count];
    const dataset::GrayImage image = dataset::read_gray_image(file);  // InputError names it
    if (image.width < 8 || image.height < 8)
      throw InputError(file.string(), 0, "this image is smaller than 8x8: too small for a texture");
    const int w = std::min(power_of_two_at_most(image.width), max_side);
    const int h = std::min(power_of_two_at_most(image.height), max_side);
    std::vector<float> texels = area_downsample(image.pixels, image.width, image.height, w, h);
    textures.emplace_back(w, h, std::move(texels));
  }
  return textures;
}

}  // namespace slamtune::synth
