#include "synth/photo_textures.hpp"

#include <algorithm>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/input_error.hpp"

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
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
    if (image.empty() || image.cols < 8 || image.rows < 8)
      throw InputError(file.string(), 0, "cannot decode this image (or it is smaller than 8x8)");
    const int w = std::min(power_of_two_at_most(image.cols), max_side);
    const int h = std::min(power_of_two_at_most(image.rows), max_side);
    cv::Mat resized;
    cv::resize(image, resized, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    std::vector<float> texels(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        texels[static_cast<std::size_t>(y) * w + x] =
            static_cast<float>(resized.at<std::uint8_t>(y, x));
    textures.emplace_back(w, h, std::move(texels));
  }
  return textures;
}

}  // namespace slamtune::synth
