#pragma once
// A small figure API for slamtune's plots (trajectory top views, CI plots, bar charts,
// convergence curves), drawn with cairo and saved as SVG or PNG by the file's extension.
//
//   slamtune::plot::Figure figure(900, 700);            // pixels (SVG: points)
//   auto& ax = figure.axes();                           // or Figure(w, h, rows, cols).axes(r, c)
//   ax.set_title("APE"); ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]");
//   ax.set_equal_aspect(true);
//   ax.line(xs, ys, {.color = slamtune::plot::kGray, .dashed = true}, "reference");
//   ax.colored_line(xs2, ys2, errors, {.colormap = Colormap::viridis, .label = "APE [m]"});
//   ax.legend();
//   figure.save("ape.svg");                              // or "ape.png"
//
// Everything is in data coordinates; the axes range is the data's bounding box plus a margin
// unless set_xlim/set_ylim fix it. Series draw in the order they were added. A colour-mapped
// series adds a colour bar to the right of its axes. Bars use the x axis as categories when
// set_categories() names them, and the axes reserve room below for the names (rotated when
// they would collide), measured with cairo. Only the axes asked for through Figure::axes() are
// drawn: the spare cells of a grid with fewer panels than cells stay blank. Nothing here knows
// about trajectories or studies.

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace slamtune::plot {

struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;  // each in [0, 1]
  // "#rrggbb" or "#rrggbbaa"; InputError otherwise.
  static Color from_hex(std::string_view hex);
  Color with_alpha(double alpha) const { return {r, g, b, alpha}; }
};

inline constexpr Color kBlack{0.0, 0.0, 0.0, 1.0};
inline constexpr Color kGray{0.45, 0.45, 0.45, 1.0};
inline constexpr Color kLightGray{0.85, 0.85, 0.85, 1.0};

// Categorical colours (matplotlib's tab10 order), cycling.
Color palette(std::size_t index);

enum class Colormap { viridis, plasma, coolwarm, gray };
// Colour for t in [0, 1] (clamped).
Color colormap_color(Colormap map, double t);

struct LineStyle {
  Color color = palette(0);
  double width = 1.5;
  bool dashed = false;
};

struct MarkerStyle {
  Color color = palette(0);
  double size = 3.0;  // radius, pixels
};

struct ColorScale {
  Colormap colormap = Colormap::viridis;
  std::string label{};                 // colour bar label
  std::optional<double> min{}, max{};  // default: the range of the values
  double width = 2.0;                  // line width or marker radius
};

enum class LegendCorner { top_right, top_left, bottom_right, bottom_left };

class Axes {
 public:
  void set_title(std::string title) { title_ = std::move(title); }
  void set_xlabel(std::string label) { xlabel_ = std::move(label); }
  void set_ylabel(std::string label) { ylabel_ = std::move(label); }
  void set_xlim(double lo, double hi) { xlim_ = std::array{lo, hi}; }
  void set_ylim(double lo, double hi) { ylim_ = std::array{lo, hi}; }
  // One data unit has the same length on both axes (maps, trajectories).
  void set_equal_aspect(bool equal) { equal_aspect_ = equal; }
  void set_grid(bool grid) { grid_ = grid; }
  // Names for x = 0, 1, 2, ... shown as tick labels instead of numbers (bar charts).
  void set_categories(std::vector<std::string> names) { categories_ = std::move(names); }
  void legend(LegendCorner corner = LegendCorner::top_right) { legend_ = corner; }

  // A polyline through the points (NaN breaks the line).
  void line(std::span<const double> xs, std::span<const double> ys, LineStyle style = {},
            std::string label = "");
  void scatter(std::span<const double> xs, std::span<const double> ys, MarkerStyle style = {},
               std::string label = "");
  // A polyline whose segment i (from point i to i+1) takes the colour of values[i].
  void colored_line(std::span<const double> xs, std::span<const double> ys,
                    std::span<const double> values, ColorScale scale = {});
  void colored_scatter(std::span<const double> xs, std::span<const double> ys,
                       std::span<const double> values, ColorScale scale = {});
  // Vertical bars centred at xs with the given heights from `base`.
  void bars(std::span<const double> xs, std::span<const double> heights, double width = 0.8,
            Color color = palette(0), std::string label = "", double base = 0.0);
  // Vertical error bars from lower[i] to upper[i] at xs[i], with caps.
  void error_bars(std::span<const double> xs, std::span<const double> lower,
                  std::span<const double> upper, LineStyle style = {}, double cap_width = 6.0);
  // A band between two curves (confidence bands).
  void fill_between(std::span<const double> xs, std::span<const double> lower,
                    std::span<const double> upper, Color color = palette(0).with_alpha(0.25),
                    std::string label = "");
  void hline(double y, LineStyle style = {.color = kGray, .width = 1.0, .dashed = true},
             std::string label = "");
  void vline(double x, LineStyle style = {.color = kGray, .width = 1.0, .dashed = true},
             std::string label = "");
  // Text at a data position (left-aligned, vertically centred).
  void text(double x, double y, std::string text, Color color = kBlack, double size = 11.0);

  struct Impl;  // drawing details live in figure.cpp
  Axes();
  ~Axes();
  Axes(Axes&&) noexcept;
  Axes& operator=(Axes&&) noexcept;

 private:
  friend class Figure;
  friend struct AxesRenderer;
  std::string title_, xlabel_, ylabel_;
  std::optional<std::array<double, 2>> xlim_, ylim_;
  bool equal_aspect_ = false;
  bool grid_ = true;
  std::vector<std::string> categories_;
  std::optional<LegendCorner> legend_;
  std::unique_ptr<Impl> impl_;
};

class Figure {
 public:
  // Size in pixels (PNG) or points (SVG); a grid of rows x cols axes.
  explicit Figure(double width = 800, double height = 600, std::size_t rows = 1,
                  std::size_t cols = 1);
  // The axes of one cell; asking for it is what makes the cell drawn.
  Axes& axes(std::size_t row = 0, std::size_t col = 0);
  void set_title(std::string title) { title_ = std::move(title); }
  // Renders to `file`: ".svg" or ".png" (case-insensitive); InputError for any other
  // extension or when the file cannot be written.
  void save(const std::filesystem::path& file) const;

 private:
  double width_, height_;
  std::size_t rows_, cols_;
  std::string title_;
  std::vector<Axes> axes_;
  std::vector<bool> asked_;  // per cell: axes() was called for it
};

// "Nice" tick positions (1, 2, 2.5, 5 x 10^k steps) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, std::size_t target = 6);

}  // namespace slamtune::plot
