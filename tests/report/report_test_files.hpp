#pragma once
// Files for the report tests: a whole file's bytes, a scratch folder of the running test, and
// how much of a PNG figure is drawn.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace slamtune::report::testing {

inline std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One folder per test and process (ctest runs a fixture's tests in parallel), emptied.
inline std::filesystem::path per_test_dir(const std::string& prefix) {
  const auto dir = std::filesystem::temp_directory_path() /
                   (prefix + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                    "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// Pixels of a PNG that are not white (a figure that drew nothing has none).
inline int inked(const std::filesystem::path& png) {
  cairo_surface_t* surface = cairo_image_surface_create_from_png(png.c_str());
  EXPECT_EQ(cairo_surface_status(surface), CAIRO_STATUS_SUCCESS) << png;
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  int count = 0;
  for (int y = 0; y < cairo_image_surface_get_height(surface); ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < cairo_image_surface_get_width(surface); ++x)
      count += (row[x] & 0xffffffu) != 0xffffffu;
  }
  cairo_surface_destroy(surface);
  return count;
}

}  // namespace slamtune::report::testing
