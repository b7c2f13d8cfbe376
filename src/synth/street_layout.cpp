#include "synth/street_layout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/random.hpp"
#include "synth/procedural_textures.hpp"
#include "synth/vehicle_trajectory.hpp"

namespace slamtune::synth {
namespace {

constexpr double kRoadHalfWidth = 5.5;  // two lanes plus a parking lane each side
constexpr double kSidewalkWidth = 3.5;
constexpr double kCurbHeight = 0.15;

struct Frame2 {
  Eigen::Vector2d position;  // (x, z)
  Eigen::Vector2d forward;
  Eigen::Vector2d right;
  double heading;
};

Frame2 frame_at(const StreetPath& path, double s) {
  const PathPoint p = path.at(s);
  Frame2 f;
  f.position = {p.x, p.z};
  f.forward = {std::sin(p.heading), std::cos(p.heading)};
  f.right = {std::cos(p.heading), -std::sin(p.heading)};
  f.heading = p.heading;
  return f;
}

}  // namespace

PathDistance::PathDistance(const StreetPath& path, double spacing) {
  std::vector<Eigen::Vector2d> points;
  for (double s = path.begin_s(); s <= path.end_s(); s += spacing) {
    const PathPoint p = path.at(s);
    points.emplace_back(p.x, p.z);
  }
  min_x_ = min_z_ = std::numeric_limits<double>::max();
  double max_x = -min_x_, max_z = -min_z_;
  for (const auto& p : points) {
    min_x_ = std::min(min_x_, p.x());
    min_z_ = std::min(min_z_, p.y());
    max_x = std::max(max_x, p.x());
    max_z = std::max(max_z, p.y());
  }
  nx_ = static_cast<int>((max_x - min_x_) / cell_) + 1;
  nz_ = static_cast<int>((max_z - min_z_) / cell_) + 1;
  cells_.resize(static_cast<std::size_t>(nx_) * nz_);
  for (const auto& p : points) {
    const int ix = static_cast<int>((p.x() - min_x_) / cell_);
    const int iz = static_cast<int>((p.y() - min_z_) / cell_);
    cells_[static_cast<std::size_t>(iz) * nx_ + ix].push_back(p);
  }
}

double PathDistance::operator()(double x, double z) const {
  // Search rings of cells outwards until the ring is farther than the best distance found.
  const int cx = static_cast<int>(std::floor((x - min_x_) / cell_));
  const int cz = static_cast<int>(std::floor((z - min_z_) / cell_));
  double best = std::numeric_limits<double>::max();
  const int max_ring = std::max(nx_, nz_) + std::abs(cx) + std::abs(cz) + 1;
  for (int ring = 0; ring <= max_ring; ++ring) {
    if ((ring - 1) * cell_ > std::sqrt(best)) break;
    for (int iz = cz - ring; iz <= cz + ring; ++iz) {
      for (int ix = cx - ring; ix <= cx + ring; ++ix) {
        if (std::max(std::abs(ix - cx), std::abs(iz - cz)) != ring) continue;
        if (ix < 0 || iz < 0 || ix >= nx_ || iz >= nz_) continue;
        for (const auto& p : cells_[static_cast<std::size_t>(iz) * nx_ + ix])
          best = std::min(best, (p - Eigen::Vector2d(x, z)).squaredNorm());
      }
    }
  }
  return std::sqrt(best);
}

namespace {

// Builds one street world: the materials, the sun, and along each side of the path sidewalks,
// buildings, parked cars, poles and trees. Every random draw comes from one generator in a
// fixed order (materials, sun, then per side: sidewalks, buildings, cars, poles and trees), so
// a seed gives the same world byte for byte; each part below keeps its draws in the order the
// single function it was split from made them.
class StreetBuilder {
 public:
  StreetBuilder(const StreetPath& path, std::uint64_t seed)
      : path_(path), rng_(derive_seed(seed, 0x6c61796f7574ULL)), distance_(path) {}

  StreetWorld build(LayoutOptions options) {
    add_materials(std::move(options));
    world_.ground_material = material(Surface::asphalt);
    world_.ground_y = kCameraHeight;
    ground_ = world_.ground_y;
    const double azimuth = uniform(0.0, 2.0 * 3.14159265358979);
    const double elevation = uniform(0.5, 0.9);
    world_.sun_direction =
        Eigen::Vector3f(static_cast<float>(std::cos(elevation) * std::sin(azimuth)),
                        static_cast<float>(-std::sin(elevation)),
                        static_cast<float>(std::cos(elevation) * std::cos(azimuth)));
    s_begin_ = path_.begin_s();
    s_end_ = path_.closed() ? path_.length() : path_.end_s();
    for (int side : {-1, 1}) {
      add_sidewalks(side);
      add_buildings(side);
      add_parked_cars(side);
      add_poles_and_trees(side);
    }
    return std::move(world_);
  }

 private:
  static int material(Surface s) { return static_cast<int>(s); }
  double uniform(double a, double b) { return a + (b - a) * unit_(rng_); }

  // Materials: one per surface kind. Procedural textures, or photographs when given.
  void add_materials(LayoutOptions options) {
    constexpr float kDensity[kSurfaceCount] = {128, 128, 200, 100, 110, 90, 100,
                                               120, 160, 140, 200, 200, 110};
    constexpr float kGain[kSurfaceCount] = {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f,
                                            1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
    const bool photos = !options.photos.empty();
    if (photos) {
      world_.textures = std::move(options.photos);
    } else {
      for (int s = 0; s < kSurfaceCount; ++s)
        world_.textures.push_back(
            make_procedural_texture(static_cast<Surface>(s), options.texture_size, options.seed));
    }
    const float density_scale = photos ? 1.0f : static_cast<float>(options.texture_size) / 1024.0f;
    for (int s = 0; s < kSurfaceCount; ++s) {
      Material m;
      m.texture = photos ? s % static_cast<int>(world_.textures.size()) : s;
      // A photograph (~1024 px wide) covers about 8 m of surface; glass stays dark.
      m.texels_per_metre = photos ? 128.0f : kDensity[s] * density_scale;
      m.gain = kGain[s];
      if (photos &&
          (s == static_cast<int>(Surface::glass) || s == static_cast<int>(Surface::car_window)))
        m.gain = 0.45f;
      world_.materials.push_back(m);
    }
  }

  // A box footprint is clear when its outline keeps `clearance` from the path everywhere.
  bool footprint_clear(const Eigen::Vector2d& centre, const Frame2& f, double half_lat,
                       double half_along, double clearance) const {
    const int n_lat = std::max(1, static_cast<int>(std::ceil(2.0 * half_lat / 0.7)));
    const int n_along = std::max(1, static_cast<int>(std::ceil(2.0 * half_along / 0.7)));
    for (int i = 0; i <= n_along; ++i) {
      const double a = -half_along + 2.0 * half_along * i / n_along;
      for (double l : {-half_lat, half_lat}) {
        const Eigen::Vector2d p = centre + a * f.forward + l * f.right;
        if (distance_(p.x(), p.y()) < clearance) return false;
      }
    }
    for (int i = 0; i <= n_lat; ++i) {
      const double l = -half_lat + 2.0 * half_lat * i / n_lat;
      for (double a : {-half_along, half_along}) {
        const Eigen::Vector2d p = centre + a * f.forward + l * f.right;
        if (distance_(p.x(), p.y()) < clearance) return false;
      }
    }
    return true;
  }

  Primitive& add_box(const Eigen::Vector2d& centre, double heading, double half_lat,
                     double half_height, double half_along, double bottom_above_ground, int side,
                     int top, float gain) {
    Primitive p;
    p.shape = Shape::box;
    p.centre = {centre.x(), ground_ - bottom_above_ground - half_height, centre.y()};
    p.yaw = heading;
    p.half = {static_cast<float>(half_lat), static_cast<float>(half_height),
              static_cast<float>(half_along)};
    p.side_material = side;
    p.top_material = top;
    p.gain = gain;
    p.u_offset = static_cast<float>(uniform(0.0, 64.0));
    p.v_offset = static_cast<float>(uniform(0.0, 64.0));
    world_.primitives.push_back(p);
    return world_.primitives.back();
  }

  void add_round(Shape shape, const Eigen::Vector2d& centre, double radius, double half_height,
                 double centre_above_ground, int mat, float gain) {
    Primitive p;
    p.shape = shape;
    p.centre = {centre.x(), ground_ - centre_above_ground, centre.y()};
    p.half = {static_cast<float>(radius), static_cast<float>(half_height),
              static_cast<float>(radius)};
    p.side_material = p.top_material = mat;
    p.gain = gain;
    p.u_offset = static_cast<float>(uniform(0.0, 64.0));
    p.v_offset = static_cast<float>(uniform(0.0, 64.0));
    world_.primitives.push_back(p);
  }

  // Sidewalk slabs with curbs: short pieces in curves, long on straights.
  void add_sidewalks(int side) {
    for (double s = s_begin_; s < s_end_;) {
      const double curvature =
          std::abs(path_.at(s).curvature) + std::abs(path_.at(s + 5.0).curvature);
      const double piece = curvature > 1e-4 ? 4.0 : 16.0;
      const Frame2 f = frame_at(path_, s + piece / 2.0);
      const double lateral = kRoadHalfWidth + kSidewalkWidth / 2.0;
      const Eigen::Vector2d c = f.position + side * lateral * f.right;
      if (footprint_clear(c, f, kSidewalkWidth / 2.0, piece / 2.0, kRoadHalfWidth - 0.6))
        add_box(c, f.heading, kSidewalkWidth / 2.0, kCurbHeight / 2.0, piece / 2.0 + 0.05, 0.0,
                material(Surface::paving), material(Surface::paving),
                static_cast<float>(uniform(0.9, 1.1)));
      s += piece;
    }
  }

  // The windows and doors of a block's street face (`floors` floors, `length` long).
  OpeningGrid openings(int side, double length, int floors, double floor_height) {
    OpeningGrid g;
    g.facade_sign = static_cast<float>(-side);  // the face toward the street
    g.spacing = static_cast<float>(uniform(2.4, 3.8));
    g.window_width = static_cast<float>(uniform(0.9, std::min(1.8, g.spacing - 0.6)));
    g.columns = static_cast<int>((length - 1.2) / g.spacing);
    g.margin = static_cast<float>(0.5 * (length - static_cast<double>(g.columns) * g.spacing) +
                                  0.5 * (g.spacing - g.window_width));
    g.floor_height = static_cast<float>(floor_height);
    g.floors = floors - 1;
    g.sill = static_cast<float>(uniform(0.7, 1.0));
    g.window_height = static_cast<float>(uniform(1.2, std::min(1.9, floor_height - 1.1)));
    g.depth = static_cast<float>(uniform(0.15, 0.4));
    g.door_every = 2 + static_cast<int>(unit_(rng_) * 3);
    g.door_phase = static_cast<int>(unit_(rng_) * g.door_every);
    g.glass_material = material(Surface::glass);
    g.door_material = material(Surface::door);
    return g;
  }

  // Buildings: a row of blocks of varied length, height and setback with windows and doors.
  void add_buildings(int side) {
    const Surface facades[] = {Surface::bricks, Surface::plaster, Surface::stone_blocks,
                               Surface::panels};
    for (double s = s_begin_ + uniform(0.0, 6.0); s < s_end_;) {
      double length = uniform(8.0, 30.0);
      const double setback = unit_(rng_) < 0.5 ? 0.0 : uniform(0.3, 3.0);
      const double depth = uniform(8.0, 14.0);
      const int floors = static_cast<int>(uniform(2.0, 8.99));
      const double floor_height = uniform(2.9, 3.4);
      const double height = floors * floor_height + uniform(0.4, 1.5);
      const Surface facade = facades[static_cast<int>(unit_(rng_) * 4) % 4];
      const float gain = static_cast<float>(uniform(0.75, 1.2));
      bool placed = false;
      for (int attempt = 0; attempt < 3 && !placed; ++attempt) {
        const Frame2 f = frame_at(path_, s + length / 2.0);
        const double lateral = kRoadHalfWidth + kSidewalkWidth + setback + depth / 2.0;
        const Eigen::Vector2d c = f.position + side * lateral * f.right;
        if (footprint_clear(c, f, depth / 2.0, length / 2.0,
                            kRoadHalfWidth + kSidewalkWidth - 0.6)) {
          Primitive& b = add_box(c, f.heading, depth / 2.0, height / 2.0, length / 2.0, 0.0,
                                 material(facade), material(Surface::stone_blocks), gain);
          const OpeningGrid g = openings(side, length, floors, floor_height);
          if (g.columns > 0) {
            b.openings = static_cast<int>(world_.opening_grids.size());
            world_.opening_grids.push_back(g);
          }
          placed = true;
        } else {
          length *= 0.5;  // too long for this curve: try a shorter block
        }
      }
      s += length + (unit_(rng_) < 0.6 ? 0.05 : uniform(1.0, 7.0));
    }
  }

  // Parked cars at the road edge (not in sharp turns).
  void add_parked_cars(int side) {
    for (double s = s_begin_ + uniform(0.0, 3.0); s < s_end_; s += uniform(5.6, 7.0)) {
      if (unit_(rng_) > 0.45) continue;
      if (std::abs(path_.at(s).curvature) > 0.01) continue;
      const Frame2 f = frame_at(path_, s);
      const double lateral = kRoadHalfWidth - 1.1;
      const Eigen::Vector2d c = f.position + side * lateral * f.right;
      const double half_len = uniform(1.9, 2.4);
      if (!footprint_clear(c, f, 0.9, half_len, 2.9)) continue;
      const float paint = static_cast<float>(uniform(0.35, 1.45));
      add_box(c, f.heading, 0.85, 0.15, half_len - 0.3, 0.05, material(Surface::metal),
              material(Surface::metal), 0.3f);  // under-body and wheels in shadow
      add_box(c, f.heading, 0.9, 0.33, half_len, 0.35, material(Surface::car_paint),
              material(Surface::car_paint), paint);
      const Eigen::Vector2d cabin = c - 0.25 * f.forward;
      add_box(cabin, f.heading, 0.8, 0.28, half_len * 0.55, 1.01, material(Surface::car_window),
              material(Surface::car_paint), 1.0f);
    }
  }

  // Poles and trees on the sidewalk.
  void add_poles_and_trees(int side) {
    for (double s = s_begin_ + uniform(0.0, 10.0); s < s_end_; s += uniform(8.0, 16.0)) {
      const Frame2 f = frame_at(path_, s);
      if (unit_(rng_) < 0.4) {
        const Eigen::Vector2d c = f.position + side * (kRoadHalfWidth + 0.6) * f.right;
        if (distance_(c.x(), c.y()) < kRoadHalfWidth) continue;
        const double h = uniform(4.5, 8.0);
        add_round(Shape::cylinder, c, uniform(0.07, 0.13), h / 2.0, h / 2.0,
                  material(Surface::metal), static_cast<float>(uniform(0.7, 1.3)));
      } else {
        const Eigen::Vector2d c = f.position + side * (kRoadHalfWidth + 1.8) * f.right;
        if (distance_(c.x(), c.y()) < kRoadHalfWidth + 1.0) continue;
        const double trunk = uniform(2.2, 3.5);
        const double crown = uniform(1.3, 2.4);
        add_round(Shape::cylinder, c, uniform(0.12, 0.25), trunk / 2.0, trunk / 2.0,
                  material(Surface::bark), static_cast<float>(uniform(0.8, 1.2)));
        add_round(Shape::sphere, c, crown, crown, trunk + 0.7 * crown, material(Surface::foliage),
                  static_cast<float>(uniform(0.7, 1.3)));
      }
    }
  }

  const StreetPath& path_;
  Rng rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  const PathDistance distance_;
  StreetWorld world_;
  double ground_ = 0.0;
  double s_begin_ = 0.0;
  double s_end_ = 0.0;
};

}  // namespace

StreetWorld build_street_world(const StreetPath& path, LayoutOptions options) {
  const std::uint64_t seed = options.seed;
  return StreetBuilder(path, seed).build(std::move(options));
}

}  // namespace slamtune::synth
