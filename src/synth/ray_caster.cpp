#include "synth/ray_caster.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>

#include "synth/lanes4.hpp"

namespace slamtune::synth {
namespace {

constexpr int kTile = 16;
constexpr float kNear = 0.05f;
constexpr float kEdgeContrast = 6.0f;  // grey levels
constexpr float kInf = std::numeric_limits<float>::infinity();

// Surface parts of a primitive, distinguished so that anti-aliasing finds edges between them.
enum Part : std::uint32_t {
  kFaceBase = 0,  // box faces 0..5: axis * 2 + (normal positive)
  kRecessBack = 6,
  kRecessRevealU = 7,
  kRecessRevealV = 8,
  kRound = 9,  // cylinder mantle / sphere
  kCap = 10,
};

struct Vec3 {
  float x, y, z;
};

inline float dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

// max(0, n . sun) for the local normal n turned into the world by the primitive's yaw.
inline float lambert(const Vec3& n, float cos_yaw, float sin_yaw, const Vec3& sun) {
  const Vec3 nw{cos_yaw * n.x + sin_yaw * n.z, n.y, -sin_yaw * n.x + cos_yaw * n.z};
  return std::max(0.0f, dot(nw, sun));
}

inline Vec3 face_normal(int face) {
  const float sign = (face & 1) != 0 ? 1.0f : -1.0f;
  const int axis = face >> 1;
  return {axis == 0 ? sign : 0.0f, axis == 1 ? sign : 0.0f, axis == 2 ? sign : 0.0f};
}

}  // namespace

struct RayCaster::View {
  // World direction of the ray through pixel (px, py): a + px * bx + py * by (camera z = 1).
  Vec3 a, bx, by;
  Vec3 ground_origin;  // camera centre minus ground_offset (keeps floats small)
  double ground_offset_x = 0.0, ground_offset_z = 0.0;
  struct Prim {
    const Primitive* prim;
    Vec3 o;         // camera centre in the primitive frame
    Vec3 ddx, ddy;  // change of the local direction per pixel in x and y
    Vec3 d0;        // local direction of the ray through pixel (0, 0): d = d0 + px ddx + py ddy
    Vec3 box_lo, box_hi;   // box faces relative to o (-half - o, half - o): the slab test's planes
    float x0, x1, y0, y1;  // screen rectangle (pixel coordinates) outside which rays miss it
    float zmin;
    float cos_yaw, sin_yaw;
    // Lambert factor max(0, n . sun) of the six axis-aligned faces (index axis * 2 + (normal
    // positive)): the same for every sample of a face, so computed once per view.
    float face_lambert[6];
  };
  std::vector<Prim> prims;      // sorted by zmin
  std::vector<int> tile_start;  // tiles_x * tiles_y + 1 offsets into tile_items
  std::vector<int> tile_items;
  int tiles_x = 0;
  float ground_lambert = 0.0f;
};

struct RayCaster::Hit {
  float t = kInf;  // camera depth of the hit
  int prim = -1;   // index into view.prims; -1 = ground, -2 = sky
  std::uint32_t part = 0;
  Vec3 d{};       // ray direction (local frame of the primitive, world for the ground)
  int face = -1;  // axis-aligned surface: normal axis * 2 + (normal positive); -1 = curved
  int material = 0;
  float ao = 1.0f;  // ambient occlusion of recesses
};

RayCaster::RayCaster(const StreetWorld& world, const StereoRig& rig, RenderSettings settings)
    : world_(world), rig_(rig), settings_(settings) {}

RayCaster::View RayCaster::make_view(const Eigen::Isometry3d& camera_to_world) const {
  View view;
  const Eigen::Matrix3d r = camera_to_world.linear();
  const Eigen::Vector3d c = camera_to_world.translation();
  const auto to_vec = [](const Eigen::Vector3d& v) {
    return Vec3{static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
  };
  const Eigen::Vector3d bx = r.col(0) / rig_.fx;
  const Eigen::Vector3d by = r.col(1) / rig_.fy;
  const Eigen::Vector3d a = r.col(2) - rig_.cx * bx - rig_.cy * by;
  view.a = to_vec(a);
  view.bx = to_vec(bx);
  view.by = to_vec(by);
  constexpr double kWrap = 256.0;  // metres; a multiple of every ground texture period
  view.ground_offset_x = kWrap * std::floor(c.x() / kWrap);
  view.ground_offset_z = kWrap * std::floor(c.z() / kWrap);
  view.ground_origin = to_vec({c.x() - view.ground_offset_x, c.y(), c.z() - view.ground_offset_z});
  const Vec3 sun{world_.sun_direction.x(), world_.sun_direction.y(), world_.sun_direction.z()};
  view.ground_lambert = lambert(face_normal(2), 1.0f, 0.0f, sun);

  const int tiles_x = (rig_.width + kTile - 1) / kTile;
  const int tiles_y = (rig_.height + kTile - 1) / kTile;
  view.tiles_x = tiles_x;
  struct Binned {
    View::Prim prim;
    int x0, y0, x1, y1;
    Eigen::Vector3f corners[8];  // bounding box in the camera frame
  };
  std::vector<Binned> binned;
  const Eigen::Matrix3d r_t = r.transpose();
  for (const Primitive& p : world_.primitives) {
    const Eigen::Vector3d rel = p.centre - c;
    const double reach = p.half.norm();
    if (rel.norm() - reach > 400.0) continue;  // fully faded into the haze
    const Eigen::Matrix3d yaw =
        Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
    // Bounding box corners in the camera frame, clipped to z >= near (convex hull argument:
    // the visible part lies within the in-front corners and the edge/near-plane crossings).
    Eigen::Vector3f half = p.half;
    if (p.shape == Shape::cylinder) half.z() = half.x();
    if (p.shape == Shape::sphere) half = Eigen::Vector3f::Constant(p.half.x());
    Eigen::Vector3d corners[8];
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d local((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                                  (i & 4) ? half.z() : -half.z());
      corners[i] = r_t * (yaw * local + rel);
    }
    double zmin = std::numeric_limits<double>::max();
    double umin = std::numeric_limits<double>::max(), vmin = umin;
    double umax = -umin, vmax = -umin;
    bool any = false;
    const auto add_point = [&](const Eigen::Vector3d& q) {
      any = true;
      zmin = std::min(zmin, q.z());
      const double u = rig_.fx * q.x() / q.z() + rig_.cx;
      const double v = rig_.fy * q.y() / q.z() + rig_.cy;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    };
    for (int i = 0; i < 8; ++i)
      if (corners[i].z() >= kNear) add_point(corners[i]);
    for (int i = 0; i < 8; ++i)
      for (int bit : {1, 2, 4}) {
        const int j = i | bit;
        if (j == i) continue;
        const double zi = corners[i].z() - kNear;
        const double zj = corners[j].z() - kNear;
        if ((zi < 0.0) != (zj < 0.0)) {
          const double f = zi / (zi - zj);
          add_point(corners[i] + f * (corners[j] - corners[i]));
        }
      }
    if (!any) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(umin - 1.0)));
    const int x1 = std::min(rig_.width - 1, static_cast<int>(std::ceil(umax + 1.0)));
    const int y0 = std::max(0, static_cast<int>(std::floor(vmin - 1.0)));
    const int y1 = std::min(rig_.height - 1, static_cast<int>(std::ceil(vmax + 1.0)));
    if (x0 > x1 || y0 > y1) continue;
    View::Prim vp;
    vp.prim = &p;
    vp.o = to_vec(yaw.transpose() * (c - p.centre));
    const Eigen::Matrix3d m = yaw.transpose() * r;  // camera direction -> local direction
    vp.ddx = to_vec(m.col(0) / rig_.fx);
    vp.ddy = to_vec(m.col(1) / rig_.fy);
    vp.d0 = to_vec(m.col(2) - rig_.cx / rig_.fx * m.col(0) - rig_.cy / rig_.fy * m.col(1));
    vp.box_lo = Vec3{-p.half.x() - vp.o.x, -p.half.y() - vp.o.y, -p.half.z() - vp.o.z};
    vp.box_hi = Vec3{p.half.x() - vp.o.x, p.half.y() - vp.o.y, p.half.z() - vp.o.z};
    // The projection lies within [umin, umax] x [vmin, vmax]; x0..y1 enclose it with a margin.
    vp.x0 = static_cast<float>(x0);
    vp.x1 = static_cast<float>(x1);
    vp.y0 = static_cast<float>(y0);
    vp.y1 = static_cast<float>(y1);
    vp.zmin = static_cast<float>(std::max(zmin, static_cast<double>(kNear)));
    vp.cos_yaw = static_cast<float>(std::cos(p.yaw));
    vp.sin_yaw = static_cast<float>(std::sin(p.yaw));
    for (int face = 0; face < 6; ++face)
      vp.face_lambert[face] = lambert(face_normal(face), vp.cos_yaw, vp.sin_yaw, sun);
    Binned b{vp, x0, y0, x1, y1, {}};
    for (int i = 0; i < 8; ++i) b.corners[i] = corners[i].cast<float>();
    binned.push_back(b);
  }
  std::stable_sort(binned.begin(), binned.end(),
                   [](const Binned& l, const Binned& rr) { return l.prim.zmin < rr.prim.zmin; });
  // A primitive joins a tile when its screen rectangle covers the tile and its bounding box is
  // not entirely outside one of the four planes through the camera bounding the tile's pixels
  // (this drops long objects seen diagonally, like sidewalks, from tiles they do not touch).
  const auto fx = static_cast<float>(rig_.fx), fy = static_cast<float>(rig_.fy);
  const auto cx = static_cast<float>(rig_.cx), cy = static_cast<float>(rig_.cy);
  const auto touches_tile = [&](const Binned& b, int tx, int ty) {
    const float u_lo = static_cast<float>(tx * kTile) - 1.0f - cx;
    const float u_hi = static_cast<float>(tx * kTile + kTile) - cx;
    const float v_lo = static_cast<float>(ty * kTile) - 1.0f - cy;
    const float v_hi = static_cast<float>(ty * kTile + kTile) - cy;
    bool left = true, right = true, top = true, bottom = true;
    for (const Eigen::Vector3f& q : b.corners) {
      left = left && fx * q.x() - u_lo * q.z() < 0.0f;
      right = right && fx * q.x() - u_hi * q.z() > 0.0f;
      top = top && fy * q.y() - v_lo * q.z() < 0.0f;
      bottom = bottom && fy * q.y() - v_hi * q.z() > 0.0f;
    }
    return !(left || right || top || bottom);
  };
  view.prims.reserve(binned.size());
  std::vector<std::pair<int, int>> entries;  // (tile, primitive), primitives in zmin order
  for (std::size_t i = 0; i < binned.size(); ++i) {
    const Binned& b = binned[i];
    view.prims.push_back(b.prim);
    for (int ty = b.y0 / kTile; ty <= b.y1 / kTile; ++ty)
      for (int tx = b.x0 / kTile; tx <= b.x1 / kTile; ++tx)
        if (touches_tile(b, tx, ty)) entries.emplace_back(ty * tiles_x + tx, static_cast<int>(i));
  }
  std::vector<int> counts(static_cast<std::size_t>(tiles_x) * tiles_y + 1, 0);
  for (const auto& e : entries) ++counts[static_cast<std::size_t>(e.first)];
  view.tile_start.assign(counts.size(), 0);
  for (std::size_t i = 1; i < counts.size(); ++i)
    view.tile_start[i] = view.tile_start[i - 1] + counts[i - 1];
  view.tile_items.resize(entries.size());
  std::vector<int> fill(view.tile_start.begin(), view.tile_start.end() - 1);
  for (const auto& e : entries)
    view.tile_items[fill[static_cast<std::size_t>(e.first)]++] = e.second;
  return view;
}

// The face of box `vp` that the ray d (local frame) enters at t_near, nearer than `hit`: the
// face itself, or the recess behind it when the ray passes through an opening of a facade.
[[gnu::always_inline]] inline void RayCaster::box_hit(const View& view, int index, float dx,
                                                      float dy, float dz, float ix, float iy,
                                                      float iz, float t_near, float ny, float nz,
                                                      Hit& hit) const {
  const View::Prim& vp = view.prims[static_cast<std::size_t>(index)];
  const Vec3 d{dx, dy, dz};
  const Primitive& p = *vp.prim;
  const Vec3& o = vp.o;
  int axis = 0;
  if (t_near == ny) axis = 1;
  if (t_near == nz) axis = 2;
  const float dir[3] = {d.x, d.y, d.z};
  const float sign = dir[axis] > 0.0f ? -1.0f : 1.0f;
  hit.t = t_near;
  hit.prim = index;
  hit.ao = 1.0f;
  hit.d = d;
  hit.face = axis * 2 + (sign > 0.0f ? 1 : 0);
  hit.part = kFaceBase + static_cast<std::uint32_t>(hit.face);
  hit.material = axis == 1 && sign < 0.0f ? p.top_material : p.side_material;
  if (p.openings >= 0 && axis == 0) {
    const OpeningGrid& g = world_.opening_grids[static_cast<std::size_t>(p.openings)];
    if (sign == g.facade_sign) {
      const float py_local = o.y + t_near * d.y;
      const float pz_local = o.z + t_near * d.z;
      const float u = pz_local + p.half.z();
      const float v = p.half.y() - py_local;  // height above the bottom
      const float column_f = std::floor((u - g.margin) / g.spacing);
      const int column = static_cast<int>(column_f);
      const int floor_index = static_cast<int>(std::floor(v / g.floor_height));
      if (column >= 0 && column < g.columns && floor_index >= 0 && floor_index <= g.floors) {
        const float centre_u = g.margin + column_f * g.spacing + 0.5f * g.window_width;
        float half_w = 0.5f * g.window_width;
        float v0 = static_cast<float>(floor_index) * g.floor_height + g.sill;
        float v1 = v0 + g.window_height;
        int back_material = g.glass_material;
        if (floor_index == 0) {  // ground floor: doors and shop windows
          if ((column % g.door_every) == g.door_phase) {
            v0 = 0.02f;
            v1 = std::min(2.3f, g.floor_height - 0.3f);
            half_w = 0.55f;
            back_material = g.door_material;
          } else {
            v0 = 0.6f;
            v1 = std::min(2.5f, g.floor_height - 0.3f);
            half_w = std::min(0.7f * g.window_width, 0.5f * g.spacing - 0.25f);
          }
        }
        if (std::abs(u - centre_u) < half_w && v > v0 && v < v1) {
          // Inside the opening: continue through the recess box to its exit face.
          const float back = g.facade_sign * (p.half.x() - g.depth);
          const float t_back = (back - o.x) * ix;
          const float z_lo = centre_u - half_w - p.half.z(), z_hi = centre_u + half_w - p.half.z();
          const float y_lo = p.half.y() - v1, y_hi = p.half.y() - v0;
          const float t_u = ((d.z > 0.0f ? z_hi : z_lo) - o.z) * iz;
          const float t_v = ((d.y > 0.0f ? y_hi : y_lo) - o.y) * iy;
          if (t_back <= t_u && t_back <= t_v) {
            hit.t = t_back;
            hit.part = kRecessBack;
            hit.material = back_material;
            hit.ao = 0.8f;
          } else if (t_u <= t_v) {
            hit.t = t_u;
            hit.part = kRecessRevealU;
            hit.face = 4 + (d.z > 0.0f ? 0 : 1);
            hit.ao = 0.7f;
          } else {
            hit.t = t_v;
            hit.part = kRecessRevealV;
            hit.face = 2 + (d.y > 0.0f ? 0 : 1);
            hit.ao = 0.7f;
          }
        }
      }
    }
  }
}

// Cylinder (mantle, then caps) or sphere `vp` against the ray d (local frame): updates `hit`
// when it is nearer.
inline void RayCaster::round_hit(const View& view, int index, float dx, float dy, float dz,
                                 Hit& hit) const {
  const View::Prim& vp = view.prims[static_cast<std::size_t>(index)];
  const Vec3 d{dx, dy, dz};
  const Primitive& p = *vp.prim;
  const Vec3& o = vp.o;
  // Round shapes are never in a recess, so ambient occlusion is 1.
  const auto take = [&](float t, auto part, int face, auto material) {
    hit.t = t;
    hit.prim = index;
    hit.part = part;
    hit.d = d;
    hit.face = face;
    hit.material = material;
    hit.ao = 1.0f;
  };
  if (p.shape == Shape::cylinder) {
    const float r = p.half.x();
    const float qa = d.x * d.x + d.z * d.z;
    const float qb = o.x * d.x + o.z * d.z;
    const float qc = o.x * o.x + o.z * o.z - r * r;
    const float disc = qb * qb - qa * qc;
    if (disc < 0.0f || qa <= 0.0f) return;
    const float t_side = (-qb - std::sqrt(disc)) / qa;
    const float y_side = o.y + t_side * d.y;
    if (t_side > kNear && t_side < hit.t && std::abs(y_side) <= p.half.y()) {
      take(t_side, kRound, -1, p.side_material);
      return;
    }
    for (float cap : {-p.half.y(), p.half.y()}) {
      const float t_cap = (cap - o.y) / d.y;
      if (t_cap <= kNear || t_cap >= hit.t) continue;
      const float cx = o.x + t_cap * d.x, cz = o.z + t_cap * d.z;
      if (cx * cx + cz * cz > r * r) continue;
      take(t_cap, kCap, 2 + (cap < 0.0f ? 0 : 1), p.top_material);
    }
  } else {
    const float r = p.half.x();
    const float qa = dot(d, d);
    const float qb = dot(o, d);
    const float qc = dot(o, o) - r * r;
    const float disc = qb * qb - qa * qc;
    if (disc < 0.0f) return;
    const float t = (-qb - std::sqrt(disc)) / qa;
    if (t <= kNear || t >= hit.t) return;
    take(t, kRound, -1, p.side_material);
  }
}

[[gnu::always_inline]] inline RayCaster::Hit RayCaster::trace(const View& view, float px,
                                                              float py) const {
  Hit hit;
  const Vec3 dw{view.a.x + px * view.bx.x + py * view.by.x,
                view.a.y + px * view.bx.y + py * view.by.y,
                view.a.z + px * view.bx.z + py * view.by.z};
  if (world_.has_ground && dw.y > 1e-7f) {
    hit.t = (static_cast<float>(world_.ground_y) - view.ground_origin.y) / dw.y;
    hit.prim = -1;
    hit.d = dw;
    hit.face = 2;  // normal -y (up)
    hit.material = world_.ground_material;
  }
  const int tx = std::min(static_cast<int>(px) / kTile, view.tiles_x - 1);
  const int ty = static_cast<int>(py) / kTile;
  const int tile = ty * view.tiles_x + tx;
  for (int k = view.tile_start[tile]; k < view.tile_start[tile + 1]; ++k) {
    const int index = view.tile_items[k];
    const View::Prim& vp = view.prims[index];
    if (vp.zmin >= hit.t) break;  // this and every later primitive start behind the hit
    // The tile's list holds every primitive touching the tile; most cover only part of it.
    if (px < vp.x0 || px > vp.x1 || py < vp.y0 || py > vp.y1) continue;
    const Vec3 d{vp.d0.x + px * vp.ddx.x + py * vp.ddy.x, vp.d0.y + px * vp.ddx.y + py * vp.ddy.y,
                 vp.d0.z + px * vp.ddx.z + py * vp.ddy.z};
    if (vp.prim->shape == Shape::box) {
      const float ix = 1.0f / d.x, iy = 1.0f / d.y, iz = 1.0f / d.z;
      const float ax = vp.box_lo.x * ix, bx = vp.box_hi.x * ix;
      const float ay = vp.box_lo.y * iy, by = vp.box_hi.y * iy;
      const float az = vp.box_lo.z * iz, bz = vp.box_hi.z * iz;
      const float nx = std::min(ax, bx), fx = std::max(ax, bx);
      const float ny = std::min(ay, by), fy = std::max(ay, by);
      const float nz = std::min(az, bz), fz = std::max(az, bz);
      const float t_near = std::max(nx, std::max(ny, nz));
      const float t_far = std::min(fx, std::min(fy, fz));
      if (!(t_near <= t_far) || t_near <= kNear || t_near >= hit.t) continue;
      box_hit(view, index, d.x, d.y, d.z, ix, iy, iz, t_near, ny, nz, hit);
    } else {
      round_hit(view, index, d.x, d.y, d.z, hit);
    }
  }
  if (hit.t == kInf) {
    hit.prim = -2;
    hit.d = dw;
  }
  return hit;
}

// trace() for four rays, through (px[l], py[l]), all within the area whose primitives `tile`
// lists (the tile's pixels and one pixel around them: the four pixels of a row of the tile, or
// the anti-aliasing samples of one of its pixels). The lists are conservative and in one global
// near-to-far order, so any list covering a point gives the hit trace() finds there.
// The ray-box slab test, most of the work, runs over the four lanes in loops the compiler turns
// into SSE; hits, recesses and round shapes are then handled per lane by the same code as in
// trace(). Every lane sees the same arithmetic as there, so each finds exactly trace()'s hit.
[[gnu::always_inline]] inline void RayCaster::trace4(const View& view, const float* px_in,
                                                     const float* py_in, int tile,
                                                     Hit* hits) const {
  constexpr int kLanes = 4;
  F4 px, py, t;
  for (int l = 0; l < kLanes; ++l) {
    px[l] = px_in[l];
    py[l] = py_in[l];
    Hit& hit = hits[l];
    hit = Hit{};
    const Vec3 dw{view.a.x + px[l] * view.bx.x + py[l] * view.by.x,
                  view.a.y + px[l] * view.bx.y + py[l] * view.by.y,
                  view.a.z + px[l] * view.bx.z + py[l] * view.by.z};
    hit.d = dw;  // kept for the sky; replaced by the direction of any nearer hit
    if (world_.has_ground && dw.y > 1e-7f) {
      hit.t = (static_cast<float>(world_.ground_y) - view.ground_origin.y) / dw.y;
      hit.face = 2;  // normal -y (up)
      hit.material = world_.ground_material;
    }
    t[l] = hit.t;
  }
  const float px_min = std::min(std::min(px[0], px[1]), std::min(px[2], px[3]));
  const float px_max = std::max(std::max(px[0], px[1]), std::max(px[2], px[3]));
  const float py_min = std::min(std::min(py[0], py[1]), std::min(py[2], py[3]));
  const float py_max = std::max(std::max(py[0], py[1]), std::max(py[2], py[3]));
  for (int k = view.tile_start[tile]; k < view.tile_start[tile + 1]; ++k) {
    const int index = view.tile_items[k];
    const View::Prim& vp = view.prims[index];
    // A lane takes part while the primitive may start in front of its hit (trace() stops at the
    // first primitive that does not: all later ones start further away) and its ray lies in
    // the primitive's screen rectangle.
    if (py_max < vp.y0 || py_min > vp.y1 || px_max < vp.x0 || px_min > vp.x1) continue;
    const I4 in_front = ~(vp.zmin >= t);
    const I4 active = in_front & (px >= vp.x0) & (px <= vp.x1) & (py >= vp.y0) & (py <= vp.y1);
    if (none(active)) {
      if (none(in_front)) break;  // every lane's hit is nearer than this and all later ones
      continue;
    }
    const F4 dx = vp.d0.x + px * vp.ddx.x + py * vp.ddy.x;
    const F4 dy = vp.d0.y + px * vp.ddx.y + py * vp.ddy.y;
    const F4 dz = vp.d0.z + px * vp.ddx.z + py * vp.ddy.z;
    if (vp.prim->shape != Shape::box) {
      for (int l = 0; l < kLanes; ++l)
        if (active[l] != 0) {
          round_hit(view, index, dx[l], dy[l], dz[l], hits[l]);
          t[l] = hits[l].t;
        }
      continue;
    }
    const F4 ix = 1.0f / dx, iy = 1.0f / dy, iz = 1.0f / dz;
    const F4 ax = vp.box_lo.x * ix, bx = vp.box_hi.x * ix;
    const F4 ay = vp.box_lo.y * iy, by = vp.box_hi.y * iy;
    const F4 az = vp.box_lo.z * iz, bz = vp.box_hi.z * iz;
    // std::min(a, b) is b < a ? b : a and std::max(a, b) is a < b ? b : a, spelt out so that
    // the lanes keep trace()'s results for NaN too (0 * inf on a slab plane).
    const F4 nx = bx < ax ? bx : ax, fx = ax < bx ? bx : ax;
    const F4 ny = by < ay ? by : ay, fy = ay < by ? by : ay;
    const F4 nz = bz < az ? bz : az, fz = az < bz ? bz : az;
    const F4 nyz = ny < nz ? nz : ny, fyz = fz < fy ? fz : fy;
    const F4 t_near = nx < nyz ? nyz : nx;
    const F4 t_far = fyz < fx ? fyz : fx;
    const I4 accept = active & (t_near <= t_far) & (t_near > kNear) & (t_near < t);
    if (none(accept)) continue;
    for (int l = 0; l < kLanes; ++l)
      if (accept[l] != 0) {
        box_hit(view, index, dx[l], dy[l], dz[l], ix[l], iy[l], iz[l], t_near[l], ny[l], nz[l],
                hits[l]);
        t[l] = hits[l].t;
      }
  }
  for (int l = 0; l < kLanes; ++l)
    if (hits[l].t == kInf) hits[l].prim = -2;
}

[[gnu::always_inline]] inline float RayCaster::shade(const View& view, const Hit& hit) const {
  if (hit.prim == -2) {
    const float len = std::sqrt(dot(hit.d, hit.d));
    const float up = std::clamp(-hit.d.y / len, 0.0f, 1.0f);
    return world_.sky_horizon + (world_.sky_zenith - world_.sky_horizon) * std::sqrt(up);
  }
  // Hit point, and where the rays through the neighbouring pixels meet the hit's tangent plane
  // (ray differentials): their difference is the pixel footprint on the surface.
  Vec3 o, ddx, ddy;
  float gain = 1.0f, u_offset = 0.0f, v_offset = 0.0f;
  const View::Prim* vp = nullptr;
  if (hit.prim == -1) {
    o = view.ground_origin;
    ddx = view.bx;
    ddy = view.by;
  } else {
    vp = &view.prims[static_cast<std::size_t>(hit.prim)];
    o = vp->o;
    ddx = vp->ddx;
    ddy = vp->ddy;
    gain = vp->prim->gain;
    u_offset = vp->prim->u_offset;
    v_offset = vp->prim->v_offset;
  }
  const Vec3& d = hit.d;
  // Texture coordinates (metres) and their derivatives, by surface part.
  float u = 0.0f, v = 0.0f, dudx = 0.0f, dvdx = 0.0f, dudy = 0.0f, dvdy = 0.0f;
  float sun_factor = 0.0f;  // max(0, n . sun) with the normal in the world
  if (hit.face >= 0) {
    // Axis-aligned plane (the ground, box faces, recess walls, caps): the normal is +-e_k, so
    // n . d = +-d[k] and only the two in-plane coordinates matter. The same arithmetic as the
    // general case below with the zero terms left out (the sign cancels in t2), so the same
    // values.
    const float pd[3] = {d.x, d.y, d.z}, po[3] = {o.x, o.y, o.z};
    const float px[3] = {ddx.x, ddx.y, ddx.z}, py[3] = {ddy.x, ddy.y, ddy.z};
    const auto planar = [&](int k, int ua, int va) {
      const float pu = po[ua] + hit.t * pd[ua], pv = po[va] + hit.t * pd[va];
      const float t_dk = hit.t * pd[k];
      const auto footprint = [&](const float* dd, float& du, float& dv) {
        const float denom = pd[k] + dd[k];
        const float t2 = std::abs(denom) > 1e-9f ? t_dk / denom : hit.t;
        du = po[ua] + t2 * (pd[ua] + dd[ua]) - pu;
        dv = po[va] + t2 * (pd[va] + dd[va]) - pv;
      };
      footprint(px, dudx, dvdx);
      footprint(py, dudy, dvdy);
      u = pu;
      v = pv;
    };
    switch (hit.face >> 1) {
      case 0:
        planar(0, 2, 1);
        break;
      case 1:
        planar(1, 0, 2);
        break;
      default:
        planar(2, 0, 1);
        break;
    }
    sun_factor =
        vp == nullptr ? view.ground_lambert : vp->face_lambert[static_cast<std::size_t>(hit.face)];
  } else {
    // Cylinder mantle or sphere: the normal is the hit point (local frame) over the radius.
    const Primitive* prim = vp->prim;
    const Vec3 p{o.x + hit.t * d.x, o.y + hit.t * d.y, o.z + hit.t * d.z};
    const float r = prim->half.x();
    const Vec3 n = prim->shape == Shape::cylinder ? Vec3{p.x / r, 0.0f, p.z / r}
                                                  : Vec3{p.x / r, p.y / r, p.z / r};
    const float n_d = dot(n, d);
    const auto footprint = [&](const Vec3& dd) {
      const Vec3 d2{d.x + dd.x, d.y + dd.y, d.z + dd.z};
      const float denom = dot(n, d2);
      const float t2 = std::abs(denom) > 1e-9f ? hit.t * n_d / denom : hit.t;
      return Vec3{o.x + t2 * d2.x - p.x, o.y + t2 * d2.y - p.y, o.z + t2 * d2.z - p.z};
    };
    const Vec3 dpx = footprint(ddx);
    const Vec3 dpy = footprint(ddy);
    if (prim->shape == Shape::cylinder) {
      u = r * std::atan2(p.x, p.z);
      v = p.y;
      dudx = (p.z * dpx.x - p.x * dpx.z) / r;
      dudy = (p.z * dpy.x - p.x * dpy.z) / r;
      dvdx = dpx.y;
      dvdy = dpy.y;
    } else {
      u = p.x;
      v = p.y + p.z;
      dudx = dpx.x;
      dudy = dpy.x;
      dvdx = dpx.y + dpx.z;
      dvdy = dpy.y + dpy.z;
    }
    const Vec3 sun{world_.sun_direction.x(), world_.sun_direction.y(), world_.sun_direction.z()};
    sun_factor = lambert(n, vp->cos_yaw, vp->sin_yaw, sun);
  }
  const Material& material = world_.materials[static_cast<std::size_t>(hit.material)];
  const MipTexture& texture = world_.textures[static_cast<std::size_t>(material.texture)];
  const float s = material.texels_per_metre;
  float albedo = texture.sample((u + u_offset) * s, (v + v_offset) * s, dudx * s, dvdx * s,
                                dudy * s, dvdy * s) *
                 material.gain * gain;
  if (hit.prim == -1 && world_.ground_stain_material >= 0) {
    const Material& stain =
        world_.materials[static_cast<std::size_t>(world_.ground_stain_material)];
    const MipTexture& st = world_.textures[static_cast<std::size_t>(stain.texture)];
    const float ss = stain.texels_per_metre;
    albedo *= 0.6f +
              0.4f / 128.0f * st.sample(u * ss, v * ss, dudx * ss, dvdx * ss, dudy * ss, dvdy * ss);
  }
  // Lambertian light from the sun plus sky light.
  const float light = world_.ambient * hit.ao + world_.diffuse * sun_factor * hit.ao;
  float value = albedo * light;
  // Aerial perspective: far surfaces fade toward the horizon's brightness.
  // d is the ray direction of camera depth 1 turned into the hit's frame (rotations keep its
  // length), so hit.t * |d| is the distance. (Not t * sqrt(1 + (dx^2 + dy^2) / dz^2): that holds
  // only in the camera frame and overstated the haze on surfaces turned away from local z.)
  const float distance = hit.t * std::sqrt(dot(d, d));
  // exp(-x) by its Taylor series where the haze is thin (most pixels), exactly beyond.
  const float x = distance / world_.haze_distance;
  const float visibility =
      x < 0.25f ? 1.0f - x * (1.0f - x * (0.5f - x * (1.0f / 6.0f - x / 24.0f))) : std::exp(-x);
  value = world_.sky_horizon + visibility * (value - world_.sky_horizon);
  return value;
}

// shade() for four hits on one plane of one primitive (same primitive, part, face, material
// and occlusion; most packets of four neighbouring pixels): everything that depends on the
// surface only is looked up once, and the per-pixel arithmetic runs on four lanes, the same
// operations in the same order as in shade(), so each lane gets exactly shade()'s value. Only
// the texture fetches stay per lane. False (and nothing written) when the hits do not qualify.
[[gnu::always_inline]] inline bool RayCaster::shade4(const View& view, const Hit* hits,
                                                     float* out) const {
  const Hit& first = hits[0];
  if (first.face < 0 || first.prim == -2) return false;
  for (int l = 1; l < 4; ++l)
    if (hits[l].prim != first.prim || hits[l].part != first.part || hits[l].face != first.face ||
        hits[l].material != first.material || hits[l].ao != first.ao)
      return false;
  Vec3 o, ddx, ddy;
  float gain = 1.0f, u_offset = 0.0f, v_offset = 0.0f, sun_factor = view.ground_lambert;
  if (first.prim != -1) {
    const View::Prim& vp = view.prims[static_cast<std::size_t>(first.prim)];
    o = vp.o;
    ddx = vp.ddx;
    ddy = vp.ddy;
    gain = vp.prim->gain;
    u_offset = vp.prim->u_offset;
    v_offset = vp.prim->v_offset;
    sun_factor = vp.face_lambert[static_cast<std::size_t>(first.face)];
  } else {
    o = view.ground_origin;
    ddx = view.bx;
    ddy = view.by;
  }
  const int k = first.face >> 1;
  static constexpr int kU[3] = {2, 0, 0}, kV[3] = {1, 2, 1};  // in-plane axes, as in shade()
  const int ua = kU[k], va = kV[k];
  const auto component = [](const Vec3& v, int axis) {
    return axis == 0 ? v.x : axis == 1 ? v.y : v.z;
  };
  F4 t, dx, dy, dz;
  for (int l = 0; l < 4; ++l) {
    t[l] = hits[l].t;
    dx[l] = hits[l].d.x;
    dy[l] = hits[l].d.y;
    dz[l] = hits[l].d.z;
  }
  const F4 d_k = k == 0 ? dx : k == 1 ? dy : dz;
  const F4 d_u = ua == 0 ? dx : dz;  // ua is x or z
  const F4 d_v = va == 1 ? dy : dz;  // va is y or z
  const float o_u = component(o, ua), o_v = component(o, va);
  const F4 pu = o_u + t * d_u, pv = o_v + t * d_v;
  const F4 t_dk = t * d_k;
  const auto footprint = [&](const Vec3& dd, F4& du, F4& dv) {
    const F4 denom = d_k + component(dd, k);
    const I4 sign_bit = {INT32_MIN, INT32_MIN, INT32_MIN, INT32_MIN};
    const F4 magnitude = reinterpret_cast<F4>(reinterpret_cast<I4>(denom) & ~sign_bit);
    const F4 t2 = magnitude > 1e-9f ? t_dk / denom : t;
    du = o_u + t2 * (d_u + component(dd, ua)) - pu;
    dv = o_v + t2 * (d_v + component(dd, va)) - pv;
  };
  F4 dudx, dvdx, dudy, dvdy;
  footprint(ddx, dudx, dvdx);
  footprint(ddy, dudy, dvdy);
  const Material& material = world_.materials[static_cast<std::size_t>(first.material)];
  const MipTexture& texture = world_.textures[static_cast<std::size_t>(material.texture)];
  const float s = material.texels_per_metre;
  const F4 tu = (pu + u_offset) * s, tv = (pv + v_offset) * s;
  const F4 tdudx = dudx * s, tdvdx = dvdx * s, tdudy = dudy * s, tdvdy = dvdy * s;
  F4 albedo = texture.sample4(tu, tv, tdudx, tdvdx, tdudy, tdvdy) * material.gain * gain;
  if (first.prim == -1 && world_.ground_stain_material >= 0) {
    const Material& stain =
        world_.materials[static_cast<std::size_t>(world_.ground_stain_material)];
    const MipTexture& st = world_.textures[static_cast<std::size_t>(stain.texture)];
    const float ss = stain.texels_per_metre;
    const F4 su = pu * ss, sv = pv * ss;
    const F4 sdudx = dudx * ss, sdvdx = dvdx * ss, sdudy = dudy * ss, sdvdy = dvdy * ss;
    albedo *= 0.6f + 0.4f / 128.0f * st.sample4(su, sv, sdudx, sdvdx, sdudy, sdvdy);
  }
  const float light = world_.ambient * first.ao + world_.diffuse * sun_factor * first.ao;
  const F4 value = albedo * light;
  const F4 length2 = dx * dx + dy * dy + dz * dz;
  F4 length;
  for (int l = 0; l < 4; ++l) length[l] = std::sqrt(length2[l]);
  const F4 x = t * length / world_.haze_distance;
  F4 visibility = 1.0f - x * (1.0f - x * (0.5f - x * (1.0f / 6.0f - x / 24.0f)));
  for (int l = 0; l < 4; ++l)
    if (!(x[l] < 0.25f)) visibility[l] = std::exp(-x[l]);
  const F4 result = world_.sky_horizon + visibility * (value - world_.sky_horizon);
  for (int l = 0; l < 4; ++l) out[l] = result[l];
  return true;
}

template <typename RowFn>
void RayCaster::for_rows(RowFn&& fn) const {
  // Rows in blocks handed out by a counter; each pixel depends on nothing but its coordinates,
  // so the result is the same for any number of threads.
  const int threads = std::max(1, settings_.threads);
  if (threads == 1) {
    for (int y = 0; y < rig_.height; ++y) fn(y);
    return;
  }
  std::atomic<int> next{0};
  constexpr int kBlock = 8;
  const auto worker = [&] {
    for (int start; (start = next.fetch_add(kBlock)) < rig_.height;)
      for (int y = start; y < std::min(start + kBlock, rig_.height); ++y) fn(y);
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

void RayCaster::render(const Eigen::Isometry3d& camera_to_world,
                       std::vector<float>& radiance) const {
  const View view = make_view(camera_to_world);
  const int w = rig_.width, h = rig_.height;
  radiance.assign(static_cast<std::size_t>(w) * h, 0.0f);
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(w) * h, 0);
  for_rows([&](int y) {
    const std::size_t row = static_cast<std::size_t>(y) * w;
    int x = 0;
    Hit hits[4];
    const float fy = static_cast<float>(y);
    const float py[4] = {fy, fy, fy, fy};
    for (; x + 4 <= w; x += 4) {  // x a multiple of 4: the four pixels share a tile
      const float fx = static_cast<float>(x);
      const float px[4] = {fx, fx + 1.0f, fx + 2.0f, fx + 3.0f};
      trace4(view, px, py, (y / kTile) * view.tiles_x + x / kTile, hits);
      const bool shaded = shade4(view, hits, &radiance[row + x]);
      for (int l = 0; l < 4; ++l) {
        if (!shaded) radiance[row + x + l] = shade(view, hits[l]);
        ids[row + x + l] = static_cast<std::uint32_t>(hits[l].prim + 2) << 4 | hits[l].part;
      }
    }
    for (; x < w; ++x) {
      const Hit hit = trace(view, static_cast<float>(x), static_cast<float>(y));
      radiance[row + x] = shade(view, hit);
      ids[row + x] = static_cast<std::uint32_t>(hit.prim + 2) << 4 | hit.part;
    }
  });
  const int samples = settings_.edge_samples;
  if (samples <= 1) return;
  // Sample offsets. The centre sample is already traced and shaded: it is one of the samples
  // whenever the pattern has one. For 4: the centre plus three on a circle of radius 0.36 px at
  // 120 degrees, turned 20 degrees off the axes so that near-horizontal and near-vertical edges
  // see four distinct sample rows and columns; the mean of the four is the pixel centre (no
  // bias in edge positions, which stereo depends on). Otherwise a regular k x k grid (with the
  // centre when k is odd).
  std::vector<std::pair<float, float>> offsets;
  bool with_centre = false;
  if (samples == 4) {
    with_centre = true;
    constexpr float kRadius = 0.36f;
    for (int j = 0; j < 3; ++j) {
      const double angle = (20.0 + 120.0 * j) * 3.14159265358979323846 / 180.0;
      offsets.emplace_back(static_cast<float>(kRadius * std::cos(angle)),
                           static_cast<float>(kRadius * std::sin(angle)));
    }
  } else {
    const int k = std::max(2, static_cast<int>(std::lround(std::sqrt(samples))));
    for (int j = 0; j < k; ++j)
      for (int i = 0; i < k; ++i) {
        if (k % 2 == 1 && 2 * i + 1 == k && 2 * j + 1 == k) {
          with_centre = true;
          continue;
        }
        offsets.emplace_back((static_cast<float>(i) + 0.5f) / static_cast<float>(k) - 0.5f,
                             (static_cast<float>(j) + 0.5f) / static_cast<float>(k) - 0.5f);
      }
  }
  const float sample_count = static_cast<float>(offsets.size() + (with_centre ? 1 : 0));
  std::vector<float> refined(radiance);
  for_rows([&](int y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const std::uint32_t id = ids[i];
      // A geometric edge worth refining: another surface next door with a visible step in
      // brightness (edges between surfaces of nearly equal shade cannot alias visibly).
      const float value = radiance[i];
      const auto differs = [&](std::size_t j) {
        return ids[j] != id && std::abs(radiance[j] - value) > kEdgeContrast;
      };
      const bool edge = (x > 0 && differs(i - 1)) || (x + 1 < w && differs(i + 1)) ||
                        (y > 0 && differs(i - w)) || (y + 1 < h && differs(i + w));
      if (!edge) continue;
      float total = with_centre ? value : 0.0f;
      for (const auto& [ox, oy] : offsets)
        total += shade(
            view,
            trace(view,
                  std::clamp(static_cast<float>(x) + ox, 0.0f, static_cast<float>(w) - 0.001f),
                  std::clamp(static_cast<float>(y) + oy, 0.0f, static_cast<float>(h) - 0.001f)));
      refined[i] = total / sample_count;
    }
  });
  radiance.swap(refined);
}

void RayCaster::render_depth(const Eigen::Isometry3d& camera_to_world,
                             std::vector<float>& depth) const {
  const View view = make_view(camera_to_world);
  depth.assign(static_cast<std::size_t>(rig_.width) * rig_.height, kInf);
  for_rows([&](int y) {
    for (int x = 0; x < rig_.width; ++x) {
      const Hit hit = trace(view, static_cast<float>(x), static_cast<float>(y));
      depth[static_cast<std::size_t>(y) * rig_.width + x] = hit.prim == -2 ? kInf : hit.t;
    }
  });
}

}  // namespace slamtune::synth
