#include "plot/figure.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "core/input_error.hpp"

namespace slamtune::plot {

// ---------------------------------------------------------------- colours

Color Color::from_hex(std::string_view hex) {
  auto nibble = [&](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    throw InputError("colour", 0, fmt::format("'{}' is not a colour; write #rrggbb", hex));
  };
  if (hex.size() != 7 && hex.size() != 9) nibble('x');
  if (hex.front() != '#') nibble('x');
  auto byte = [&](std::size_t at) {
    return static_cast<double>(nibble(hex[at]) * 16 + nibble(hex[at + 1])) / 255.0;
  };
  return {byte(1), byte(3), byte(5), hex.size() == 9 ? byte(7) : 1.0};
}

Color palette(std::size_t index) {
  static const std::array<Color, 10> colors{Color::from_hex("#1f77b4"), Color::from_hex("#ff7f0e"),
                                            Color::from_hex("#2ca02c"), Color::from_hex("#d62728"),
                                            Color::from_hex("#9467bd"), Color::from_hex("#8c564b"),
                                            Color::from_hex("#e377c2"), Color::from_hex("#7f7f7f"),
                                            Color::from_hex("#bcbd22"), Color::from_hex("#17becf")};
  return colors[index % colors.size()];
}

namespace {

struct Stop {
  double t;
  double r, g, b;  // 0..255
};

// Control points sampled from the published colour maps; linear in between.
constexpr std::array kViridis{
    Stop{0.0, 68, 1, 84},      Stop{0.125, 71, 44, 122},  Stop{0.25, 59, 81, 139},
    Stop{0.375, 44, 113, 142}, Stop{0.5, 33, 144, 141},   Stop{0.625, 39, 173, 129},
    Stop{0.75, 92, 200, 99},   Stop{0.875, 170, 220, 50}, Stop{1.0, 253, 231, 37}};
constexpr std::array kPlasma{Stop{0.0, 13, 8, 135}, Stop{0.25, 126, 3, 168},
                             Stop{0.5, 204, 71, 120}, Stop{0.75, 248, 149, 64},
                             Stop{1.0, 240, 249, 33}};
constexpr std::array kCoolwarm{Stop{0.0, 59, 76, 192}, Stop{0.25, 141, 176, 254},
                               Stop{0.5, 221, 221, 221}, Stop{0.75, 244, 154, 123},
                               Stop{1.0, 180, 4, 38}};
constexpr std::array kGrayMap{Stop{0.0, 20, 20, 20}, Stop{1.0, 235, 235, 235}};

template <std::size_t N>
Color interpolate(const std::array<Stop, N>& stops, double t) {
  for (std::size_t i = 1; i < N; ++i) {
    if (t <= stops[i].t || i == N - 1) {
      const Stop& a = stops[i - 1];
      const Stop& b = stops[i];
      const double u = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
      return {(a.r + u * (b.r - a.r)) / 255.0, (a.g + u * (b.g - a.g)) / 255.0,
              (a.b + u * (b.b - a.b)) / 255.0, 1.0};
    }
  }
  return {};
}

}  // namespace

Color colormap_color(Colormap map, double t) {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0;
  switch (map) {
    case Colormap::viridis:
      return interpolate(kViridis, t);
    case Colormap::plasma:
      return interpolate(kPlasma, t);
    case Colormap::coolwarm:
      return interpolate(kCoolwarm, t);
    case Colormap::gray:
      return interpolate(kGrayMap, t);
  }
  return {};
}

// ---------------------------------------------------------------- ticks

std::vector<double> nice_ticks(double lo, double hi, std::size_t target) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) return {lo};
  const double raw = (hi - lo) / static_cast<double>(std::max<std::size_t>(target, 2));
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    if (ticks.size() > 100) break;
  }
  return ticks;
}

namespace {

std::string tick_label(double value, double step) {
  const double magnitude = std::max(std::abs(value), std::abs(step));
  if (magnitude >= 1e6 || (step > 0 && step < 1e-4)) return fmt::format("{:.3g}", value);
  int decimals = step > 0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 0;
  // 2.5 x 10^k steps need one more digit.
  if (step > 0 && std::abs(step / std::pow(10.0, -decimals) - 2.5) < 1e-6) ++decimals;
  return fmt::format("{:.{}f}", value, decimals);
}

}  // namespace

// ---------------------------------------------------------------- series

struct Axes::Impl {
  enum class Kind {
    line,
    scatter,
    colored_line,
    colored_scatter,
    bars,
    error_bars,
    fill,
    hline,
    vline,
    text
  };
  struct Series {
    Kind kind = Kind::line;
    std::vector<double> x{}, y{}, y2{}, v{};
    LineStyle line{};
    MarkerStyle marker{};
    ColorScale scale{};
    Color color{};
    double width = 0.8, base = 0.0, cap = 6.0, size = 11.0;
    std::string label{}, text{};
  };
  std::vector<Series> series;
};

Axes::Axes() : impl_(std::make_unique<Impl>()) {}
Axes::~Axes() = default;
Axes::Axes(Axes&&) noexcept = default;
Axes& Axes::operator=(Axes&&) noexcept = default;

namespace {
std::vector<double> copy(std::span<const double> s) {
  return {s.begin(), s.end()};
}

void require_same_size(std::size_t a, std::size_t b, const char* what) {
  if (a != b) {
    throw InputError("plot", 0, fmt::format("{}: {} x values but {} y values", what, a, b));
  }
}
}  // namespace

void Axes::line(std::span<const double> xs, std::span<const double> ys, LineStyle style,
                std::string label) {
  require_same_size(xs.size(), ys.size(), "line");
  Impl::Series s{.kind = Impl::Kind::line, .x = copy(xs), .y = copy(ys), .line = style};
  s.label = std::move(label);
  impl_->series.push_back(std::move(s));
}

void Axes::scatter(std::span<const double> xs, std::span<const double> ys, MarkerStyle style,
                   std::string label) {
  require_same_size(xs.size(), ys.size(), "scatter");
  Impl::Series s{.kind = Impl::Kind::scatter, .x = copy(xs), .y = copy(ys), .marker = style};
  s.label = std::move(label);
  impl_->series.push_back(std::move(s));
}

void Axes::colored_line(std::span<const double> xs, std::span<const double> ys,
                        std::span<const double> values, ColorScale scale) {
  require_same_size(xs.size(), ys.size(), "colored_line");
  Impl::Series s{.kind = Impl::Kind::colored_line, .x = copy(xs), .y = copy(ys), .v = copy(values)};
  s.scale = std::move(scale);
  impl_->series.push_back(std::move(s));
}

void Axes::colored_scatter(std::span<const double> xs, std::span<const double> ys,
                           std::span<const double> values, ColorScale scale) {
  require_same_size(xs.size(), ys.size(), "colored_scatter");
  require_same_size(xs.size(), values.size(), "colored_scatter values");
  Impl::Series s{
      .kind = Impl::Kind::colored_scatter, .x = copy(xs), .y = copy(ys), .v = copy(values)};
  s.scale = std::move(scale);
  impl_->series.push_back(std::move(s));
}

void Axes::bars(std::span<const double> xs, std::span<const double> heights, double width,
                Color color, std::string label, double base) {
  require_same_size(xs.size(), heights.size(), "bars");
  Impl::Series s{.kind = Impl::Kind::bars, .x = copy(xs), .y = copy(heights)};
  s.color = color;
  s.width = width;
  s.base = base;
  s.label = std::move(label);
  impl_->series.push_back(std::move(s));
}

void Axes::error_bars(std::span<const double> xs, std::span<const double> lower,
                      std::span<const double> upper, LineStyle style, double cap_width) {
  require_same_size(xs.size(), lower.size(), "error_bars");
  require_same_size(xs.size(), upper.size(), "error_bars");
  Impl::Series s{.kind = Impl::Kind::error_bars,
                 .x = copy(xs),
                 .y = copy(lower),
                 .y2 = copy(upper),
                 .line = style};
  s.cap = cap_width;
  impl_->series.push_back(std::move(s));
}

void Axes::fill_between(std::span<const double> xs, std::span<const double> lower,
                        std::span<const double> upper, Color color, std::string label) {
  require_same_size(xs.size(), lower.size(), "fill_between");
  require_same_size(xs.size(), upper.size(), "fill_between");
  Impl::Series s{.kind = Impl::Kind::fill, .x = copy(xs), .y = copy(lower), .y2 = copy(upper)};
  s.color = color;
  s.label = std::move(label);
  impl_->series.push_back(std::move(s));
}

void Axes::hline(double y, LineStyle style, std::string label) {
  Impl::Series s{.kind = Impl::Kind::hline, .y = {y}, .line = style};
  s.label = std::move(label);
  impl_->series.push_back(std::move(s));
}

void Axes::vline(double x, LineStyle style, std::string label) {
  Impl::Series s{.kind = Impl::Kind::vline, .x = {x}, .line = style};
  s.label = std::move(label);
  impl_->series.push_back(std::move(s));
}

void Axes::text(double x, double y, std::string text, Color color, double size) {
  Impl::Series s{.kind = Impl::Kind::text, .x = {x}, .y = {y}};
  s.text = std::move(text);
  s.color = color;
  s.size = size;
  impl_->series.push_back(std::move(s));
}

// ---------------------------------------------------------------- figure

Figure::Figure(double width, double height, std::size_t rows, std::size_t cols)
    : width_(width),
      height_(height),
      rows_(std::max<std::size_t>(rows, 1)),
      cols_(std::max<std::size_t>(cols, 1)) {
  axes_.resize(rows_ * cols_);
  asked_.assign(rows_ * cols_, false);
}

Axes& Figure::axes(std::size_t row, std::size_t col) {
  if (row >= rows_ || col >= cols_) {
    throw InputError("plot", 0,
                     fmt::format("axes ({}, {}) outside the {}x{} grid", row, col, rows_, cols_));
  }
  asked_[row * cols_ + col] = true;
  return axes_[row * cols_ + col];
}

namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

void set_color(cairo_t* cr, const Color& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

void set_line(cairo_t* cr, const LineStyle& style) {
  set_color(cr, style.color);
  cairo_set_line_width(cr, style.width);
  if (style.dashed) {
    const double dashes[] = {5.0 * style.width, 3.0 * style.width};
    cairo_set_dash(cr, dashes, 2, 0.0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
  }
}

enum class Align { left, center, right };

// Where draw_text puts a text relative to its anchor, before rotation: the pen position and
// the ink's extents. One function for drawing and for measuring, so the room a layout
// reserves is the room the text takes.
struct TextPlacement {
  double pen_x = 0.0, pen_y = 0.0;
  cairo_text_extents_t ext{};
};

TextPlacement place_text(cairo_t* cr, const std::string& text, double size, Align h,
                         double v_anchor) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  TextPlacement placed;
  cairo_text_extents(cr, text.c_str(), &placed.ext);
  const double w = placed.ext.width;
  const double dx = h == Align::left ? 0.0 : h == Align::center ? -w / 2 : -w;
  // Vertical placement from the font's cap height (~0.72 em), independent of the glyphs.
  const double cap = 0.72 * size;
  placed.pen_x = dx - placed.ext.x_bearing;
  placed.pen_y = cap * (1.0 - v_anchor);
  return placed;
}

void draw_text(cairo_t* cr, const std::string& text, double x, double y, double size, Align h,
               double v_anchor /*0 top .. 1 bottom of text*/, double angle = 0.0) {
  if (text.empty()) return;
  cairo_save(cr);
  const TextPlacement placed = place_text(cr, text, size, h, v_anchor);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, placed.pen_x, placed.pen_y);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

// The ink of draw_text(text, x, y, ...) as offsets from (x, y): an axis-aligned box around the
// rotated glyphs.
struct Extent {
  double left = 0.0, top = 0.0, right = 0.0, bottom = 0.0;
};

Extent text_extent(cairo_t* cr, const std::string& text, double size, Align h, double v_anchor,
                   double angle = 0.0) {
  if (text.empty()) return {};
  cairo_save(cr);
  const TextPlacement placed = place_text(cr, text, size, h, v_anchor);
  cairo_restore(cr);
  const double x0 = placed.pen_x + placed.ext.x_bearing, x1 = x0 + placed.ext.width;
  const double y0 = placed.pen_y + placed.ext.y_bearing, y1 = y0 + placed.ext.height;
  const double c = std::cos(angle), s = std::sin(angle);
  Extent box{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const double x : {x0, x1}) {
    for (const double y : {y0, y1}) {
      const double rx = x * c - y * s, ry = x * s + y * c;
      box = {std::min(box.left, rx), std::min(box.top, ry), std::max(box.right, rx),
             std::max(box.bottom, ry)};
    }
  }
  return box;
}

double text_width(cairo_t* cr, const std::string& text, double size) {
  cairo_save(cr);
  const double advance = place_text(cr, text, size, Align::left, 0.0).ext.x_advance;
  cairo_restore(cr);
  return advance;
}

// The size (at most `size`, at least 8) at which a title fits `width`: long parameter names in
// a grid's panel titles would otherwise run into the neighbouring panel or off the figure.
double fitting_size(cairo_t* cr, const std::string& text, double size, double width) {
  const double w = text_width(cr, text, size);
  return w <= width ? size : std::max(8.0, size * width / w);
}

struct Box {
  double x, y, w, h;
};

// Category names under the x axis: upright when the widest fits its slot, else rotated by
// 45 degrees and hanging left of their ticks. The extents (from the tick at the plot's bottom
// edge) are what the layout reserves room for.
struct Categories {
  bool rotate = false;
  double size = 10.0;
  double gap = 7.0;  // from the plot's bottom edge to the label's anchor
  std::vector<Extent> extents;

  double angle() const { return rotate ? -std::numbers::pi / 4 : 0.0; }
  Align align() const { return rotate ? Align::right : Align::center; }
  double v_anchor() const { return rotate ? 0.5 : 0.0; }
  void draw(cairo_t* cr, const std::string& name, double x, double plot_bottom) const {
    draw_text(cr, name, x, plot_bottom + gap, size, align(), v_anchor(), angle());
  }
};

Categories layout_categories(cairo_t* cr, const std::vector<std::string>& names, double plot_w) {
  Categories layout;
  if (names.empty()) return layout;
  double widest = 0.0;
  for (const auto& name : names) widest = std::max(widest, text_width(cr, name, 10.0));
  const double slot = plot_w / static_cast<double>(names.size());
  if (widest > slot * 0.95) layout = {.rotate = true, .size = 9.0, .gap = 8.0, .extents = {}};
  for (const auto& name : names) {
    layout.extents.push_back(
        text_extent(cr, name, layout.size, layout.align(), layout.v_anchor(), layout.angle()));
  }
  return layout;
}

}  // namespace

// Renders one axes into its cell. A free function with access through the friend Figure.
struct AxesRenderer {
  using Kind = Axes::Impl::Kind;
  using Series = Axes::Impl::Series;

  // The colour scale of the first colour-mapped series (one colour bar per axes).
  struct ColorScale {
    const Series* mapped = nullptr;
    double vmin = 0.0;
    double vmax = 1.0;
  };
  // Where data lands in the cell: the plot box and the data limits it spans.
  struct View {
    Box plot;
    double x0, x1, y0, y1;
    double px(double x) const { return plot.x + (x - x0) / (x1 - x0) * plot.w; }
    double py(double y) const { return plot.y + plot.h - (y - y0) / (y1 - y0) * plot.h; }
  };
  // The view and what the margins below it hold.
  struct Layout {
    View view;
    Categories categories;
    double xlabel_at = 0.0;  // from the plot's bottom edge to the x label
  };

  static void render(const Axes& axes, cairo_t* cr, Box cell) {
    const ColorScale scale = color_scale(axes);
    const Layout layout = lay_out(axes, cr, cell, scale.mapped != nullptr);
    const View& view = layout.view;
    const std::vector<double> xticks =
        nice_ticks(view.x0, view.x1, static_cast<std::size_t>(std::max(3.0, view.plot.w / 90.0)));
    const std::vector<double> yticks =
        nice_ticks(view.y0, view.y1, static_cast<std::size_t>(std::max(3.0, view.plot.h / 60.0)));
    if (axes.grid_) draw_grid(cr, axes, view, xticks, yticks);

    // Series, clipped to the plot box.
    cairo_save(cr);
    cairo_rectangle(cr, view.plot.x, view.plot.y, view.plot.w, view.plot.h);
    cairo_clip(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (const auto& s : axes.impl_->series) draw_series(cr, s, view, scale);
    cairo_restore(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);

    draw_frame_and_ticks(cr, axes, layout, xticks, yticks);
    draw_labels(cr, axes, layout, cell);
    if (scale.mapped) draw_colorbar(cr, *scale.mapped, scale.vmin, scale.vmax, view.plot);
    if (axes.legend_) draw_legend(cr, axes, view.plot);
  }

  static ColorScale color_scale(const Axes& axes) {
    ColorScale scale;
    Range value_range;
    for (const auto& s : axes.impl_->series) {
      if (s.kind != Kind::colored_line && s.kind != Kind::colored_scatter) continue;
      if (!scale.mapped) scale.mapped = &s;
      for (const double v : s.v) value_range.add(v);
    }
    if (scale.mapped) {
      scale.vmin = scale.mapped->scale.min.value_or(value_range.valid() ? value_range.lo : 0.0);
      scale.vmax = scale.mapped->scale.max.value_or(value_range.valid() ? value_range.hi : 1.0);
      if (!(scale.vmax > scale.vmin)) scale.vmax = scale.vmin + 1.0;
    }
    return scale;
  }

  // The data's x and y ranges: every series, the bars' widths and bases, the category slots.
  static std::array<Range, 2> data_ranges(const Axes& axes) {
    Range xr, yr;
    for (const auto& s : axes.impl_->series) {
      switch (s.kind) {
        case Kind::hline:
          yr.add(s.y[0]);
          break;
        case Kind::vline:
          xr.add(s.x[0]);
          break;
        case Kind::bars:
          for (std::size_t i = 0; i < s.x.size(); ++i) {
            xr.add(s.x[i] - s.width / 2);
            xr.add(s.x[i] + s.width / 2);
            yr.add(s.y[i]);
            yr.add(s.base);
          }
          break;
        default:
          for (const double x : s.x) xr.add(x);
          for (const double y : s.y) yr.add(y);
          for (const double y : s.y2) yr.add(y);
      }
    }
    if (!axes.categories_.empty()) {
      xr.add(-0.5);
      xr.add(static_cast<double>(axes.categories_.size()) - 0.5);
    }
    return {xr, yr};
  }

  // An axis' limits: the fixed ones, else the range padded by 4% (a single value by 5% of it).
  static std::array<double, 2> limits(Range r, const std::optional<std::array<double, 2>>& fixed) {
    if (fixed) return std::array{(*fixed)[0], (*fixed)[1]};
    if (!r.valid()) return std::array{0.0, 1.0};
    if (r.hi == r.lo) {
      const double pad = r.lo == 0.0 ? 1.0 : 0.05 * std::abs(r.lo);
      return std::array{r.lo - pad, r.hi + pad};
    }
    const double pad = 0.04 * (r.hi - r.lo);
    return std::array{r.lo - pad, r.hi + pad};
  }

  // Layout: room for tick labels, axis labels, title and colour bar.
  static Layout lay_out(const Axes& axes, cairo_t* cr, Box cell, bool colour_bar) {
    const auto [xr, yr] = data_ranges(axes);
    const auto xlim = limits(xr, axes.xlim_);
    const auto ylim = limits(yr, axes.ylim_);
    double x0 = xlim[0], x1 = xlim[1], y0 = ylim[0], y1 = ylim[1];
    double left = axes.ylabel_.empty() ? 58.0 : 74.0;
    const double right = colour_bar ? 80.0 : 18.0;
    const double top = axes.title_.empty() ? 14.0 : 34.0;
    // Below the plot: the tick labels' band (numbers: 7 px gap and one line), then the x label.
    double tick_band = 18.0;
    Categories categories =
        layout_categories(cr, axes.categories_, std::max(10.0, cell.w - left - right));
    for (std::size_t i = 0; i < categories.extents.size(); ++i) {
      const Extent& e = categories.extents[i];
      tick_band = std::max(tick_band, categories.gap + e.bottom);
      // Category i sits at the fraction f of the plot's width; a long name hanging left of the
      // first ones must end inside the cell: left (1 - f) + f (cell.w - right) + e.left >= 4.
      const double f = (static_cast<double>(i) - x0) / (x1 - x0);
      if (f >= 0.0 && f < 1.0) {
        left = std::max(left, (4.0 - e.left - f * (cell.w - right)) / (1.0 - f));
      }
    }
    const double xlabel_at = std::max(28.0, tick_band + 8.0);
    const double bottom =
        axes.xlabel_.empty() ? std::max(34.0, tick_band + 8.0) : std::max(52.0, xlabel_at + 22.0);
    Box plot{cell.x + left, cell.y + top, std::max(10.0, cell.w - left - right),
             std::max(10.0, cell.h - top - bottom)};
    if (axes.equal_aspect_) {
      const double scale = std::min(plot.w / (x1 - x0), plot.h / (y1 - y0));
      const double xc = 0.5 * (x0 + x1), yc = 0.5 * (y0 + y1);
      const double xhalf = 0.5 * plot.w / scale, yhalf = 0.5 * plot.h / scale;
      x0 = xc - xhalf;
      x1 = xc + xhalf;
      y0 = yc - yhalf;
      y1 = yc + yhalf;
    }
    return {View{plot, x0, x1, y0, y1}, std::move(categories), xlabel_at};
  }

  static void draw_grid(cairo_t* cr, const Axes& axes, const View& view,
                        const std::vector<double>& xticks, const std::vector<double>& yticks) {
    const Box& plot = view.plot;
    cairo_set_source_rgb(cr, 0.92, 0.92, 0.92);
    cairo_set_line_width(cr, 1.0);
    if (axes.categories_.empty()) {
      for (const double t : xticks) {
        cairo_move_to(cr, view.px(t), plot.y);
        cairo_line_to(cr, view.px(t), plot.y + plot.h);
      }
    }
    for (const double t : yticks) {
      cairo_move_to(cr, plot.x, view.py(t));
      cairo_line_to(cr, plot.x + plot.w, view.py(t));
    }
    cairo_stroke(cr);
  }

  // A line through the finite points; a NaN or infinity lifts the pen (a gap in the line).
  static void draw_line(cairo_t* cr, const Series& s, const View& view) {
    set_line(cr, s.line);
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen_down = false;
        continue;
      }
      if (pen_down)
        cairo_line_to(cr, view.px(s.x[i]), view.py(s.y[i]));
      else
        cairo_move_to(cr, view.px(s.x[i]), view.py(s.y[i]));
      pen_down = true;
    }
    cairo_stroke(cr);
  }

  static void draw_colored_line(cairo_t* cr, const Series& s, const View& view,
                                const ColorScale& scale) {
    const double vmin = scale.vmin, vmax = scale.vmax;
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_set_line_width(cr, s.scale.width);
    // Consecutive segments of the same quantised colour share one path (fast, small SVG).
    constexpr int kLevels = 64;
    int current = -1;
    for (std::size_t i = 0; i + 1 < s.x.size(); ++i) {
      const double v = i < s.v.size() ? s.v[i] : vmin;
      const int level =
          static_cast<int>(std::clamp((v - vmin) / (vmax - vmin), 0.0, 1.0) * (kLevels - 1) + 0.5);
      if (level != current) {
        if (current >= 0) cairo_stroke(cr);
        set_color(cr, colormap_color(s.scale.colormap, level / double(kLevels - 1)));
        cairo_move_to(cr, view.px(s.x[i]), view.py(s.y[i]));
        current = level;
      }
      cairo_line_to(cr, view.px(s.x[i + 1]), view.py(s.y[i + 1]));
    }
    if (current >= 0) cairo_stroke(cr);
  }

  static void draw_error_bars(cairo_t* cr, const Series& s, const View& view) {
    set_line(cr, s.line);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double x = view.px(s.x[i]);
      cairo_move_to(cr, x, view.py(s.y[i]));
      cairo_line_to(cr, x, view.py(s.y2[i]));
      for (const double y : {s.y[i], s.y2[i]}) {
        cairo_move_to(cr, x - s.cap / 2, view.py(y));
        cairo_line_to(cr, x + s.cap / 2, view.py(y));
      }
    }
    cairo_stroke(cr);
  }

  static void draw_series(cairo_t* cr, const Series& s, const View& view, const ColorScale& scale) {
    const Box& plot = view.plot;
    const auto px = [&](double x) { return view.px(x); };
    const auto py = [&](double y) { return view.py(y); };
    switch (s.kind) {
      case Kind::line:
        draw_line(cr, s, view);
        break;
      case Kind::scatter:
        set_color(cr, s.marker.color);
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          cairo_new_sub_path(cr);
          cairo_arc(cr, px(s.x[i]), py(s.y[i]), s.marker.size, 0, 2 * std::numbers::pi);
        }
        cairo_fill(cr);
        break;
      case Kind::colored_line:
        draw_colored_line(cr, s, view, scale);
        break;
      case Kind::colored_scatter:
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          set_color(cr, colormap_color(s.scale.colormap,
                                       (s.v[i] - scale.vmin) / (scale.vmax - scale.vmin)));
          cairo_arc(cr, px(s.x[i]), py(s.y[i]), s.scale.width, 0, 2 * std::numbers::pi);
          cairo_fill(cr);
        }
        break;
      case Kind::bars:
        set_color(cr, s.color);
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          const double xa = px(s.x[i] - s.width / 2), xb = px(s.x[i] + s.width / 2);
          const double ya = py(s.base), yb = py(s.y[i]);
          cairo_rectangle(cr, xa, std::min(ya, yb), xb - xa, std::abs(yb - ya));
        }
        cairo_fill(cr);
        break;
      case Kind::error_bars:
        draw_error_bars(cr, s, view);
        break;
      case Kind::fill:
        if (s.x.empty()) break;
        set_color(cr, s.color);
        cairo_move_to(cr, px(s.x[0]), py(s.y2[0]));
        for (std::size_t i = 1; i < s.x.size(); ++i) cairo_line_to(cr, px(s.x[i]), py(s.y2[i]));
        for (std::size_t i = s.x.size(); i-- > 0;) cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
        cairo_close_path(cr);
        cairo_fill(cr);
        break;
      case Kind::hline:
        set_line(cr, s.line);
        cairo_move_to(cr, plot.x, py(s.y[0]));
        cairo_line_to(cr, plot.x + plot.w, py(s.y[0]));
        cairo_stroke(cr);
        break;
      case Kind::vline:
        set_line(cr, s.line);
        cairo_move_to(cr, px(s.x[0]), plot.y);
        cairo_line_to(cr, px(s.x[0]), plot.y + plot.h);
        cairo_stroke(cr);
        break;
      case Kind::text:
        set_color(cr, s.color);
        draw_text(cr, s.text, px(s.x[0]), py(s.y[0]), s.size, Align::left, 0.5);
        break;
    }
  }

  // Frame, tick marks, tick labels (numbers, or the category names).
  static void draw_frame_and_ticks(cairo_t* cr, const Axes& axes, const Layout& layout,
                                   const std::vector<double>& xticks,
                                   const std::vector<double>& yticks) {
    const View& view = layout.view;
    const Box& plot = view.plot;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, plot.x, plot.y, plot.w, plot.h);
    cairo_stroke(cr);
    // A lone tick has no step to take its decimals from: the axis span stands in (else 0.119
    // would read "0").
    const double xstep = xticks.size() > 1 ? xticks[1] - xticks[0] : view.x1 - view.x0;
    const double ystep = yticks.size() > 1 ? yticks[1] - yticks[0] : view.y1 - view.y0;
    if (axes.categories_.empty()) {
      for (const double t : xticks) {
        cairo_move_to(cr, view.px(t), plot.y + plot.h);
        cairo_line_to(cr, view.px(t), plot.y + plot.h + 4);
        cairo_stroke(cr);
        draw_text(cr, tick_label(t, xstep), view.px(t), plot.y + plot.h + 7, 10.0, Align::center,
                  0.0);
      }
    } else {
      for (std::size_t i = 0; i < axes.categories_.size(); ++i) {
        const double x = view.px(static_cast<double>(i));
        cairo_move_to(cr, x, plot.y + plot.h);
        cairo_line_to(cr, x, plot.y + plot.h + 4);
        cairo_stroke(cr);
        layout.categories.draw(cr, axes.categories_[i], x, plot.y + plot.h);
      }
    }
    for (const double t : yticks) {
      cairo_move_to(cr, plot.x - 4, view.py(t));
      cairo_line_to(cr, plot.x, view.py(t));
      cairo_stroke(cr);
      draw_text(cr, tick_label(t, ystep), plot.x - 7, view.py(t), 10.0, Align::right, 0.5);
    }
  }

  // The axis labels and the title (shrunk to fit between the cell's edges).
  static void draw_labels(cairo_t* cr, const Axes& axes, const Layout& layout, Box cell) {
    const Box& plot = layout.view.plot;
    draw_text(cr, axes.xlabel_, plot.x + plot.w / 2, plot.y + plot.h + layout.xlabel_at, 11.0,
              Align::center, 0.0);
    draw_text(cr, axes.ylabel_, cell.x + 8, plot.y + plot.h / 2, 11.0, Align::center, 0.0,
              -std::numbers::pi / 2);
    const double title_x = plot.x + plot.w / 2;
    const double title_room = 2 * std::min(title_x - cell.x, cell.x + cell.w - title_x) - 8;
    draw_text(cr, axes.title_, title_x, cell.y + 8, fitting_size(cr, axes.title_, 13.0, title_room),
              Align::center, 0.0);
  }

  static void draw_colorbar(cairo_t* cr, const Axes::Impl::Series& s, double vmin, double vmax,
                            Box plot) {
    const Box bar{plot.x + plot.w + 14, plot.y, 14, plot.h};
    cairo_pattern_t* gradient = cairo_pattern_create_linear(0, bar.y + bar.h, 0, bar.y);
    for (int i = 0; i <= 16; ++i) {
      const double t = i / 16.0;
      const Color c = colormap_color(s.scale.colormap, t);
      cairo_pattern_add_color_stop_rgb(gradient, t, c.r, c.g, c.b);
    }
    cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
    cairo_set_source(cr, gradient);
    cairo_fill(cr);
    cairo_pattern_destroy(gradient);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
    cairo_stroke(cr);
    const std::vector<double> ticks = nice_ticks(vmin, vmax, 5);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 0.0;
    for (const double t : ticks) {
      const double y = bar.y + bar.h - (t - vmin) / (vmax - vmin) * bar.h;
      cairo_move_to(cr, bar.x + bar.w, y);
      cairo_line_to(cr, bar.x + bar.w + 3, y);
      cairo_stroke(cr);
      draw_text(cr, tick_label(t, step), bar.x + bar.w + 5, y, 9.0, Align::left, 0.5);
    }
    draw_text(cr, s.scale.label, bar.x + bar.w + 36, bar.y + bar.h / 2, 11.0, Align::center, 0.0,
              -std::numbers::pi / 2);
  }

  static void draw_legend(cairo_t* cr, const Axes& axes, Box plot) {
    using Kind = Axes::Impl::Kind;
    std::vector<const Axes::Impl::Series*> entries;
    for (const auto& s : axes.impl_->series) {
      const bool labelled =
          !s.label.empty() || ((s.kind == Kind::colored_line || s.kind == Kind::colored_scatter) &&
                               !s.scale.label.empty());
      if (labelled) entries.push_back(&s);
    }
    if (entries.empty()) return;
    auto label_of = [](const Axes::Impl::Series& s) {
      return s.label.empty() ? s.scale.label : s.label;
    };
    double widest = 0.0;
    for (const auto* s : entries) widest = std::max(widest, text_width(cr, label_of(*s), 10.0));
    const double row = 16.0, w = widest + 42.0, h = row * static_cast<double>(entries.size()) + 8.0;
    const LegendCorner corner = *axes.legend_;
    const bool right = corner == LegendCorner::top_right || corner == LegendCorner::bottom_right;
    const bool topside = corner == LegendCorner::top_right || corner == LegendCorner::top_left;
    const double bx = right ? plot.x + plot.w - w - 8 : plot.x + 8;
    const double by = topside ? plot.y + 8 : plot.y + plot.h - h - 8;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, bx, by, w, h);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const auto& s = *entries[i];
      const double y = by + 4 + row * (static_cast<double>(i) + 0.5);
      const double x = bx + 6;
      switch (s.kind) {
        case Kind::scatter:
          set_color(cr, s.marker.color);
          cairo_arc(cr, x + 12, y, std::min(s.marker.size, 5.0), 0, 2 * std::numbers::pi);
          cairo_fill(cr);
          break;
        case Kind::bars:
        case Kind::fill:
          set_color(cr, s.color);
          cairo_rectangle(cr, x + 2, y - 5, 20, 10);
          cairo_fill(cr);
          break;
        case Kind::colored_line:
        case Kind::colored_scatter: {
          cairo_pattern_t* g = cairo_pattern_create_linear(x, 0, x + 24, 0);
          for (const double t : {0.0, 0.5, 1.0}) {
            const Color c = colormap_color(s.scale.colormap, t);
            cairo_pattern_add_color_stop_rgb(g, t, c.r, c.g, c.b);
          }
          cairo_set_source(cr, g);
          cairo_set_line_width(cr, 3.0);
          cairo_move_to(cr, x, y);
          cairo_line_to(cr, x + 24, y);
          cairo_stroke(cr);
          cairo_pattern_destroy(g);
          break;
        }
        default:
          set_line(cr, s.line);
          cairo_move_to(cr, x, y);
          cairo_line_to(cr, x + 24, y);
          cairo_stroke(cr);
          cairo_set_dash(cr, nullptr, 0, 0.0);
      }
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      draw_text(cr, label_of(s), x + 30, y, 10.0, Align::left, 0.5);
    }
  }
};

void Figure::save(const std::filesystem::path& file) const {
  std::string ext = file.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const bool svg = ext == ".svg";
  if (!svg && ext != ".png") {
    throw InputError(file.string(), 0, "unknown plot format; name the file .svg or .png");
  }
  cairo_surface_t* surface =
      svg ? cairo_svg_surface_create(file.string().c_str(), width_, height_)
          : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(std::lround(width_)),
                                       static_cast<int>(std::lround(height_)));
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface));
    cairo_surface_destroy(surface);
    throw InputError(file.string(), 0,
                     fmt::format("cannot create the plot ({}); check the folder exists and is "
                                 "writable",
                                 why));
  }
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double title_height = title_.empty() ? 0.0 : 30.0;
  if (!title_.empty()) {
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    draw_text(cr, title_, width_ / 2, 8, fitting_size(cr, title_, 15.0, width_ - 16), Align::center,
              0.0);
  }
  const double cell_w = width_ / static_cast<double>(cols_);
  const double cell_h = (height_ - title_height) / static_cast<double>(rows_);
  for (std::size_t r = 0; r < rows_; ++r) {
    for (std::size_t c = 0; c < cols_; ++c) {
      const Box cell{static_cast<double>(c) * cell_w,
                     title_height + static_cast<double>(r) * cell_h, cell_w, cell_h};
      if (asked_[r * cols_ + c]) AxesRenderer::render(axes_[r * cols_ + c], cr, cell);
    }
  }
  cairo_destroy(cr);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (svg) {
    cairo_surface_finish(surface);
    status = cairo_surface_status(surface);
  } else {
    status = cairo_surface_write_to_png(surface, file.string().c_str());
  }
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw InputError(file.string(), 0,
                     fmt::format("cannot write the plot ({}); check the folder exists and is "
                                 "writable",
                                 cairo_status_to_string(status)));
  }
}

}  // namespace slamtune::plot
