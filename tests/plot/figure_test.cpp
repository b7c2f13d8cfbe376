#include "plot/figure.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "core/input_error.hpp"

namespace slamtune::plot {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "plot";
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::filesystem::remove(file);
  return file;
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Figure sample_figure() {
  Figure figure(640, 480, 1, 2);
  figure.set_title("sample");
  std::vector<double> xs, ys, values;
  for (int i = 0; i < 200; ++i) {
    xs.push_back(std::cos(i * 0.05) * 100.0);
    ys.push_back(std::sin(i * 0.05) * 50.0);
    values.push_back(i * 0.01);
  }
  Axes& top = figure.axes(0, 0);
  top.set_title("top view");
  top.set_xlabel("x [m]");
  top.set_ylabel("y [m]");
  top.set_equal_aspect(true);
  top.line(xs, ys, {.color = kGray, .dashed = true}, "reference");
  top.colored_line(xs, ys, values, {.label = "error [m]"});
  top.legend();
  Axes& bars = figure.axes(0, 1);
  bars.set_categories({"alpha", "beta", "gamma"});
  const std::vector<double> at{0, 1, 2}, height{3, 5, 4}, lo{2.5, 4, 3.5}, hi{3.5, 6, 4.5};
  bars.bars(at, height, 0.6, palette(1), "mean");
  bars.error_bars(at, lo, hi, {.color = kBlack});
  bars.fill_between(at, lo, hi);
  bars.hline(4.0);
  bars.text(0.0, 5.5, "note");
  bars.legend(LegendCorner::top_left);
  return figure;
}

TEST(Figure, WritesSvg) {
  const auto file = scratch("sample.svg");
  sample_figure().save(file);
  const std::string svg = slurp(file);
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("width=\"640"));
  EXPECT_GT(svg.size(), 2000u);
}

TEST(Figure, WritesPngOfTheRequestedSize) {
  const auto file = scratch("sample.PNG");
  sample_figure().save(file);
  const std::string png = slurp(file);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), 640u);  // IHDR width
  EXPECT_EQ(be32(20), 480u);  // IHDR height
}

TEST(Figure, RejectsUnknownExtensionAndUnwritableFolder) {
  try {
    sample_figure().save(scratch("plot.pdf"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("name the file .svg or .png"));
  }
  EXPECT_THROW(sample_figure().save("/nonexistent-folder/x.png"), InputError);
  EXPECT_THROW(sample_figure().save("/nonexistent-folder/x.svg"), InputError);
}

TEST(Figure, RejectsMismatchedSeriesAndBadAxesIndex) {
  Figure figure;
  const std::vector<double> two{1, 2}, three{1, 2, 3};
  EXPECT_THROW(figure.axes().line(two, three), InputError);
  EXPECT_THROW(figure.axes(1, 0), InputError);
}

TEST(Ticks, NiceSteps) {
  EXPECT_THAT(nice_ticks(0, 10, 5), ElementsAre(0, 2, 4, 6, 8, 10));
  EXPECT_THAT(nice_ticks(-0.3, 0.72, 5), ElementsAre(-0.25, 0, 0.25, 0.5));
  EXPECT_THAT(nice_ticks(3, 3), ElementsAre(3));
  const auto wide = nice_ticks(-1234, 98765, 6);
  EXPECT_EQ(wide.front(), 0);
  EXPECT_EQ(wide[1] - wide[0], 20000);
}

TEST(Colors, MapsAndHex) {
  const Color c = Color::from_hex("#ff8000");
  EXPECT_DOUBLE_EQ(c.r, 1.0);
  EXPECT_NEAR(c.g, 128.0 / 255.0, 1e-12);
  EXPECT_THROW(Color::from_hex("red"), InputError);
  const Color lo = colormap_color(Colormap::viridis, 0.0),
              hi = colormap_color(Colormap::viridis, 1.0);
  EXPECT_NEAR(lo.r, 68.0 / 255.0, 1e-12);
  EXPECT_NEAR(hi.g, 231.0 / 255.0, 1e-12);
  EXPECT_NEAR(colormap_color(Colormap::viridis, 7.0).g, hi.g, 1e-12);  // clamped
  EXPECT_NE(palette(0).r, palette(1).r);
  EXPECT_EQ(palette(10).r, palette(0).r);
}

}  // namespace
}  // namespace slamtune::plot
