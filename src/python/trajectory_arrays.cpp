#include "python/trajectory_arrays.hpp"

#include <fmt/format.h>

#include <sys/mman.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "core/input_error.hpp"

namespace py = pybind11;

namespace slamtune::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A view must not be written through: the trajectory's digest, alignment and file rotations
// would no longer agree with its poses.
py::array read_only(py::array array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

std::string shape_text(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d)
    text += (d ? ", " : "") + std::to_string(array.shape(d));
  if (array.ndim() == 1) text += ",";
  return text + ")";
}

// Asks the kernel for huge pages under a large block that is about to be written for the first
// time. A million poses are 56 MB per trajectory; in 4 KB pages their first touch costs 14,000
// page faults, which took longer than evaluating the APE (bench/python.md). Only the whole
// 2 MB pages inside the block are advised; a refusal (huge pages off) changes nothing.
void advise_huge_pages(void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

// The argument as a C-contiguous float64 array (converted when it is another dtype or layout).
DoubleArray as_doubles(py::handle value, const char* name, const char* expected) {
  DoubleArray array;
  try {
    array = py::cast<DoubleArray>(value);
  } catch (const py::error_already_set&) {
    throw InputError(name, 0, fmt::format("cannot be read as numbers; give {}", expected));
  } catch (const py::cast_error&) {
    throw InputError(name, 0, fmt::format("cannot be read as numbers; give {}", expected));
  }
  if (!array)
    throw InputError(name, 0, fmt::format("cannot be read as numbers; give {}", expected));
  return array;
}

DoubleArray rows_of(py::handle value, const char* name, py::ssize_t columns, const char* what) {
  const std::string expected =
      fmt::format("an N x {} array ({} per row, one row per pose)", columns, what);
  DoubleArray array = as_doubles(value, name, expected.c_str());
  if (array.ndim() != 2 || array.shape(1) != columns)
    throw InputError(name, 0, fmt::format("has shape {}; give {}", shape_text(array), expected));
  return array;
}

}  // namespace

py::object stamps_view(const traj::Trajectory& trajectory, py::handle owner) {
  if (!trajectory.has_stamps()) return py::none();
  return read_only(
      py::array(py::dtype::of<double>(), {static_cast<py::ssize_t>(trajectory.stamps.size())},
                {static_cast<py::ssize_t>(sizeof(double))}, trajectory.stamps.data(), owner));
}

py::array positions_view(const traj::Trajectory& trajectory, py::handle owner) {
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "positions must be packed");
  const auto n = static_cast<py::ssize_t>(trajectory.size());
  return read_only(py::array(
      py::dtype::of<double>(), {n, py::ssize_t{3}},
      {static_cast<py::ssize_t>(sizeof(Eigen::Vector3d)), static_cast<py::ssize_t>(sizeof(double))},
      trajectory.positions.empty() ? nullptr : trajectory.positions.front().data(), owner));
}

py::array orientations_array(const traj::Trajectory& trajectory) {
  const auto n = static_cast<py::ssize_t>(trajectory.has_orientations() ? trajectory.size() : 0);
  py::array_t<double> array({n, py::ssize_t{4}});
  auto out = array.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond& q = trajectory.orientations[static_cast<std::size_t>(i)];
    out(i, 0) = q.w();
    out(i, 1) = q.x();
    out(i, 2) = q.y();
    out(i, 3) = q.z();
  }
  return array;
}

SharedTrajectory trajectory_from_arrays(py::handle stamps, py::handle positions,
                                        py::handle orientations) {
  const DoubleArray p = rows_of(positions, "positions", 3, "x y z");
  const DoubleArray q = rows_of(orientations, "orientations", 4, "w x y z");
  const auto n = static_cast<std::size_t>(p.shape(0));
  if (n == 0) throw InputError("positions", 0, "has no rows; give at least one pose");
  if (static_cast<std::size_t>(q.shape(0)) != n)
    throw InputError("orientations", 0,
                     fmt::format("has {} rows but positions has {}; give one quaternion per pose",
                                 q.shape(0), n));
  // A default array_t is an empty array, not None: whether stamps were given is kept apart.
  const bool stamped = !stamps.is_none();
  DoubleArray t;
  if (stamped) {
    t = as_doubles(stamps, "stamps", "an array of N times in seconds (or None)");
    if (t.ndim() != 1 || static_cast<std::size_t>(t.shape(0)) != n)
      throw InputError("stamps", 0,
                       fmt::format("has shape {}; give {} times in seconds, one per pose (or None "
                                   "to match poses by index)",
                                   shape_text(t), n));
  }
  auto trajectory = std::make_shared<traj::Trajectory>();
  const double* pd = p.data();
  const double* qd = q.data();
  const double* td = stamped ? t.data() : nullptr;
  // The arrays are held above; checking and copying them needs no Python. One pass over the
  // rows checks and copies each: on a million poses the arrays are read from memory once.
  py::gil_scoped_release release;
  // resize() leaves Eigen's values uninitialised: the memory is first touched by the copy below.
  trajectory->positions.resize(n);
  trajectory->orientations.resize(n);
  advise_huge_pages(trajectory->positions.data(), n * sizeof(Eigen::Vector3d));
  advise_huge_pages(trajectory->orientations.data(), n * sizeof(Eigen::Quaterniond));
  for (std::size_t i = 0; i < n; ++i) {
    const double* x = pd + 3 * i;
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      throw InputError("positions", 0,
                       fmt::format("row {} is ({}, {}, {}); every coordinate must be a finite "
                                   "number (drop or fix the pose)",
                                   i, x[0], x[1], x[2]));
    trajectory->positions[i] = Eigen::Vector3d(x[0], x[1], x[2]);
    const double* r = qd + 4 * i;
    // Normalised as the file readers do (Eigen's norm, coefficients divided by it).
    Eigen::Quaterniond orientation(r[0], r[1], r[2], r[3]);
    const double norm = orientation.norm();
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-6)
      throw InputError("orientations", 0,
                       fmt::format("row {} is ({}, {}, {}, {}) with norm {:.9g}; give unit "
                                   "quaternions w x y z (divide each row by its norm)",
                                   i, r[0], r[1], r[2], r[3], norm));
    orientation.coeffs() /= norm;
    trajectory->orientations[i] = orientation;
    if (td) {
      if (!std::isfinite(td[i]))
        throw InputError(
            "stamps", 0,
            fmt::format("row {} is {}; every stamp must be a finite number", i, td[i]));
      if (i > 0 && td[i] < td[i - 1])
        throw InputError("stamps", 0,
                         fmt::format("row {} ({}) is before row {} ({}); stamps must not go "
                                     "backwards (sort the poses by time)",
                                     i, td[i], i - 1, td[i - 1]));
    }
  }
  if (td) trajectory->stamps.assign(td, td + n);
  return trajectory;
}

}  // namespace slamtune::python
