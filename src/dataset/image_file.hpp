#pragma once
// 8-bit grayscale image files, read and written with libpng and libjpeg directly.
//
// Why not OpenCV's imgcodecs: on Debian it links GDAL, GDCM, OpenEXR and ~140 shared libraries,
// which every program linking it must load at start-up (about 150 ms for `slamtune --version`).
// This module needs only libpng (with its zlib), libdeflate and libjpeg.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

namespace slamtune::dataset {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, width * height grey levels
};

// Where a decoder puts the grey levels: the first row and the distance between rows in bytes
// (at least the width). Lets callers decode straight into their own image type.
struct PixelDestination {
  std::uint8_t* first_row = nullptr;
  std::size_t row_stride = 0;
};
using AllocatePixels = std::function<PixelDestination(int width, int height)>;

// Decodes a PNG (any bit depth, colour type or interlacing) or a JPEG file into 8-bit grey
// levels, the format told by the file's first bytes, not its name. Colour becomes luma, 16-bit
// samples are scaled to 8 bits and an alpha channel is dropped. `allocate` is called once with
// the image size, before any pixel is decoded. Throws InputError naming the file when it is
// missing, neither PNG nor JPEG, truncated or corrupt.
void read_gray_image(const std::filesystem::path& file, const AllocatePixels& allocate);
GrayImage read_gray_image(const std::filesystem::path& file);

// True when the file's first bytes are those of a PNG or JPEG file (it may still be corrupt).
bool is_png_or_jpeg(const std::filesystem::path& file);

// Writes an 8-bit grayscale PNG, tuned for speed on photographic (noisy) images: the SUB row
// filter and libdeflate's fastest level (level 1), about 35 % faster than zlib's Huffman-only
// coding on camera-like frames for files about 10 % larger. The same pixels give byte-identical
// files (with the same libdeflate version).
// Throws InputError naming the file when it cannot be written.
void write_gray_png(const std::filesystem::path& file, const std::uint8_t* pixels, int width,
                    int height, std::size_t row_stride);
inline void write_gray_png(const std::filesystem::path& file, const GrayImage& image) {
  write_gray_png(file, image.pixels.data(), image.width, image.height,
                 static_cast<std::size_t>(image.width));
}

}  // namespace slamtune::dataset
