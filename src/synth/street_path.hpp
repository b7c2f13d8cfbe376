#pragma once
// The centre line of the street the car drives along, parameterised by arc length s (metres)
// in the ground plane of the world frame (x right, z forward at the start, y down).
// Curvature is a sum of raised-cosine bumps, so heading and curvature change smoothly (no
// jumps in steering); a closed loop is built with a half-period symmetry that makes it close
// exactly.

#include <cstdint>
#include <vector>

#include "synth/synth_options.hpp"

namespace slamtune::synth {

struct PathPoint {
  double x = 0.0;
  double z = 0.0;
  double heading = 0.0;    // radians; forward = (sin h, 0, cos h); positive turns right
  double curvature = 0.0;  // 1/m, positive for a right turn
};

class StreetPath {
 public:
  // `length` is the driven length; open paths extend beyond both ends (straight before the
  // start, generated further after the end) so the street is seen up to the horizon.
  StreetPath(TrajectoryKind kind, double length, std::uint64_t seed);

  PathPoint at(double s) const;
  double length() const { return length_; }
  bool closed() const { return closed_; }
  // Arc-length range over which the street (and its objects) exists.
  double begin_s() const { return begin_s_; }
  double end_s() const { return end_s_; }

 private:
  struct Turn {
    double start = 0.0;
    double width = 0.0;
    double angle = 0.0;
  };
  double heading_at(double s) const;
  double curvature_at(double s) const;
  double wrap(double s) const;

  double length_ = 0.0;
  bool closed_ = false;
  double begin_s_ = 0.0;
  double end_s_ = 0.0;
  std::vector<Turn> turns_;
  double step_ = 0.05;
  std::vector<double> xs_;  // positions sampled every step_ from begin_s_
  std::vector<double> zs_;
};

}  // namespace slamtune::synth
