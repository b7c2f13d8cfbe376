// The study figures as pixels: a grid with fewer panels than cells leaves the spare cells
// blank, and long parameter names under the Spearman bars stay inside the figure.
#include "report/plots.hpp"

#include <cairo.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace slamtune::report {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "report";
  std::filesystem::create_directories(dir);
  return dir / name;
}

// Five swept parameters named after stvo's longest ones.
method::SensitivityResult five_parameters() {
  method::SensitivityResult result;
  result.sequence = "train";
  result.placebo = "placebo_parameter_that_the_target_never_reads";
  const std::string names[] = {"keyframe_culling_redundant_observation_ratio",
                               "loop_closure_minimum_consistent_group_count",
                               "feature_extractor_pyramid_scale_factor", "a", result.placebo};
  for (std::size_t i = 0; i < 5; ++i) {
    analysis::ParameterInfluence p;
    p.parameter = names[i];
    p.rank = i + 1;
    p.test.rho = 0.9 - 0.4 * static_cast<double>(i);
    p.test.p_value = 0.01 * static_cast<double>(i + 1);
    p.interval = {p.test.rho - 0.2, p.test.rho + 0.1, 0.95, 100};
    p.significant = i < 2;
    for (int v = 0; v < 5; ++v) {
      p.points.push_back({0.5 + 0.25 * v, 0.1 + 0.01 * v * static_cast<double>(i), 2, 0});
    }
    result.influences.push_back(std::move(p));
  }
  return result;
}

// The pixels of a PNG, as 0xRRGGBB, and whether a rectangle of it is all white.
class Image {
 public:
  explicit Image(const std::filesystem::path& png)
      : surface_(cairo_image_surface_create_from_png(png.c_str())) {}
  ~Image() { cairo_surface_destroy(surface_); }
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  // Pixels in [x0, x1) x [y0, y1) that are not white.
  int inked(int x0, int y0, int x1, int y1) const {
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    int count = 0;
    for (int y = y0; y < y1; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
      for (int x = x0; x < x1; ++x) count += (row[x] & 0xffffffu) != 0xffffffu;
    }
    return count;
  }

 private:
  cairo_surface_t* surface_;
};

TEST(Plots, SweepsGridLeavesItsSpareCellBlank) {
  const auto png = scratch("sweeps-five.png");
  plot_sweeps(five_parameters(), png);
  const Image image(png);
  ASSERT_TRUE(image.ok());
  // 2 rows x 3 columns under a 30 px figure title; the sixth cell is bottom right.
  const int cell_w = image.width() / 3, title = 30;
  const int cell_h = (image.height() - title) / 2;
  EXPECT_EQ(image.inked(2 * cell_w + 2, title + cell_h + 2, image.width(), image.height()), 0);
  // The fifth panel is drawn.
  EXPECT_GT(image.inked(cell_w, title + cell_h, 2 * cell_w, image.height()), 500);
}

TEST(Plots, LongParameterNamesUnderTheSpearmanBarsStayInsideTheFigure) {
  const auto png = scratch("sensitivity-long-names.png");
  plot_sensitivity(five_parameters(), png);
  const Image image(png);
  ASSERT_TRUE(image.ok());
  // Text cut by the figure's edge leaves ink in its outermost pixels.
  const int w = image.width(), h = image.height();
  EXPECT_EQ(image.inked(0, h - 2, w, h), 0) << "bottom edge";
  EXPECT_EQ(image.inked(0, 0, 2, h), 0) << "left edge";
  EXPECT_EQ(image.inked(w - 2, 0, w, h), 0) << "right edge";
}

}  // namespace
}  // namespace slamtune::report
