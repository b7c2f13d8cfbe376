#pragma once
// traj::Trajectory seen from numpy. Stamps and positions are read-only views of the trajectory's
// own vectors (no copy: a million-pose trajectory is not duplicated by looking at it). The
// orientations are a copy, since slamtune stores quaternions x y z w and the array is w x y z.
// A Trajectory made from arrays is checked first (shapes, finite values, unit quaternions,
// stamps in order) and every problem is an InputError naming the argument, the row and what to
// change.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>

#include "traj/trajectory.hpp"

namespace slamtune::python {

// A shared trajectory: Python objects and results (an aligned estimate, a view) keep it alive.
using SharedTrajectory = std::shared_ptr<traj::Trajectory>;

// Read-only views whose base is `owner` (the Python Trajectory), so they outlive neither it nor
// its memory. `stamps_view` is None for a trajectory without stamps.
pybind11::object stamps_view(const traj::Trajectory& trajectory, pybind11::handle owner);
pybind11::array positions_view(const traj::Trajectory& trajectory, pybind11::handle owner);
// N x 4, w x y z (a new array).
pybind11::array orientations_array(const traj::Trajectory& trajectory);

// `stamps` may be None (poses matched by index); positions N x 3, orientations N x 4 (w x y z,
// unit norm to within 1e-6; normalised exactly as a file's are). Any array-like of numbers.
SharedTrajectory trajectory_from_arrays(pybind11::handle stamps, pybind11::handle positions,
                                        pybind11::handle orientations);

}  // namespace slamtune::python
