#include "synth/street_path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/random.hpp"

namespace slamtune::synth {
namespace {

// Fraction of a raised-cosine turn completed at normalised position u (0..1).
double turn_progress(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return u - std::sin(2.0 * std::numbers::pi * u) / (2.0 * std::numbers::pi);
}

}  // namespace

StreetPath::StreetPath(TrajectoryKind kind, double length, std::uint64_t seed)
    : length_(std::max(length, 1.0)) {
  Rng rng(derive_seed(seed, 0x7061746855ULL));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr double kHorizon = 150.0;  // street generated beyond the last pose
  switch (kind) {
    case TrajectoryKind::straight:
      begin_s_ = -40.0;
      end_s_ = length_ + kHorizon;
      break;
    case TrajectoryKind::curves: {
      begin_s_ = -40.0;
      end_s_ = length_ + kHorizon;
      double s = 15.0 + 30.0 * unit(rng);
      double last_sign = unit(rng) < 0.5 ? -1.0 : 1.0;
      while (s < end_s_) {
        Turn turn;
        turn.start = s;
        turn.width = 35.0 + 40.0 * unit(rng);
        // Mostly alternate directions so the street meanders instead of spiralling.
        const double sign = unit(rng) < 0.7 ? -last_sign : last_sign;
        last_sign = sign;
        turn.angle = sign * (20.0 + 70.0 * unit(rng)) * std::numbers::pi / 180.0;
        turns_.push_back(turn);
        s += turn.width + 25.0 + 80.0 * unit(rng);
      }
      break;
    }
    case TrajectoryKind::loop: {
      // Rounded rectangle of four right turns. The curvature has period length/2, so the second
      // half retraces the first rotated by 180 degrees and the path ends where it started.
      closed_ = true;
      begin_s_ = 0.0;
      end_s_ = length_;
      const double half = length_ / 2.0;
      const double width = std::min(50.0, length_ / 10.0);
      const double short_side = (half - 2.0 * width) / 2.6;
      const double long_side = 1.6 * short_side;
      const double first = long_side / 2.0;
      const double second = first + width + short_side;
      for (double offset : {0.0, half}) {
        turns_.push_back({first + offset, width, std::numbers::pi / 2.0});
        turns_.push_back({second + offset, width, std::numbers::pi / 2.0});
      }
      break;
    }
  }
  // Integrate the position with the midpoint rule on a fine grid; heading is analytic.
  const auto count = static_cast<std::size_t>(std::ceil((end_s_ - begin_s_) / step_)) + 2;
  xs_.resize(count);
  zs_.resize(count);
  double x = 0.0;
  double z = 0.0;
  // The origin is at s = 0; integrate backwards from it for the part before the start.
  const auto origin = static_cast<std::size_t>(std::llround(-begin_s_ / step_));
  xs_[origin] = 0.0;
  zs_[origin] = 0.0;
  for (std::size_t i = origin + 1; i < count; ++i) {
    const double mid = begin_s_ + (static_cast<double>(i) - 0.5) * step_;
    const double h = heading_at(mid);
    x += step_ * std::sin(h);
    z += step_ * std::cos(h);
    xs_[i] = x;
    zs_[i] = z;
  }
  x = 0.0;
  z = 0.0;
  for (std::size_t i = origin; i-- > 0;) {
    const double mid = begin_s_ + (static_cast<double>(i) + 0.5) * step_;
    const double h = heading_at(mid);
    x -= step_ * std::sin(h);
    z -= step_ * std::cos(h);
    xs_[i] = x;
    zs_[i] = z;
  }
}

double StreetPath::wrap(double s) const {
  if (!closed_) return std::clamp(s, begin_s_, end_s_);
  double w = std::fmod(s, length_);
  if (w < 0.0) w += length_;
  return w;
}

double StreetPath::heading_at(double s) const {
  double h = 0.0;
  for (const Turn& t : turns_) h += t.angle * turn_progress((s - t.start) / t.width);
  return h;
}

double StreetPath::curvature_at(double s) const {
  double k = 0.0;
  for (const Turn& t : turns_) {
    const double u = (s - t.start) / t.width;
    if (u > 0.0 && u < 1.0) k += t.angle / t.width * (1.0 - std::cos(2.0 * std::numbers::pi * u));
  }
  return k;
}

PathPoint StreetPath::at(double s_in) const {
  const double s = wrap(s_in);
  const double pos = (s - begin_s_) / step_;
  const auto i = std::min(static_cast<std::size_t>(std::max(pos, 0.0)), xs_.size() - 2);
  const double s0 = begin_s_ + static_cast<double>(i) * step_;
  const double h_mid = heading_at(0.5 * (s0 + s));
  PathPoint p;
  p.x = xs_[i] + (s - s0) * std::sin(h_mid);
  p.z = zs_[i] + (s - s0) * std::cos(h_mid);
  p.heading = heading_at(s);
  p.curvature = curvature_at(s);
  return p;
}

}  // namespace slamtune::synth
