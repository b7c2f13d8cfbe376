// slamtune._traj: trajectories and their metrics (the package's `slamtune.Trajectory`,
// `read_trajectory`, `ape`, `rpe`, `drift`, `InputError`). Linked against the lean copy of core
// and traj only, so that `import slamtune` loads no cairo, SQLite or OpenCV.
#include <fmt/format.h>
#include <pybind11/pybind11.h>

#include <mutex>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "python/metric_calls.hpp"
#include "python/metric_keywords.hpp"
#include "python/python_errors.hpp"
#include "python/trajectory_arrays.hpp"
#include "traj/trajectory_io.hpp"

namespace py = pybind11;
using slamtune::python::SharedTrajectory;

namespace {

SharedTrajectory read_trajectory_file(py::object path, const py::kwargs& kwargs) {
  const slamtune::python::MetricKeywords keywords("read_trajectory", kwargs,
                                                  {"format", "times", "drop_duplicate_stamps"});
  if (!py::isinstance<py::str>(path) && !py::hasattr(path, "__fspath__"))
    throw slamtune::InputError("path", 0, "give a trajectory file path (str or os.PathLike)");
  const std::string file = py::str(py::module_::import("os").attr("fspath")(path));
  slamtune::traj::ReadOptions options;
  if (const auto format = keywords.text("format"))
    options.format = slamtune::traj::parse_format(*format, "format");
  options.times = keywords.path("times");
  options.drop_duplicate_stamps = keywords.flag("drop_duplicate_stamps").value_or(false);
  // KITTI matrices as written, so that rpe() and rotation errors on this object agree with
  // the CLI (evo's arithmetic); 72 bytes per pose.
  options.keep_file_rotations = true;
  std::vector<std::string> warnings;
  options.warn = [&warnings](const std::string& message) { warnings.push_back(message); };
  SharedTrajectory trajectory;
  {
    py::gil_scoped_release release;
    trajectory = std::make_shared<slamtune::traj::Trajectory>(
        slamtune::traj::read_trajectory(file, options));
  }
  for (const auto& message : warnings)
    py::module_::import("warnings").attr("warn")(message, py::arg("stacklevel") = 2);
  return trajectory;
}

}  // namespace

PYBIND11_MODULE(_traj, module) {
  module.doc() = "slamtune's trajectories and metrics (the C++ library, see slamtune.ape)";
  slamtune::python::translate_input_errors(slamtune::python::create_input_error_type(module));

  py::class_<slamtune::traj::Trajectory, SharedTrajectory>(
      module, "Trajectory",
      R"(Poses: stamps (N, or None), positions (N x 3), orientations (N x 4, w x y z).

Trajectory(stamps, positions, orientations) checks and copies the arrays once; .stamps and
.positions are read-only views of the trajectory's memory, .orientations a new array (slamtune
stores x y z w).)")
      .def(py::init([](py::object stamps, py::object positions, py::object orientations,
                       const py::kwargs& kwargs) {
             // Only unknown keywords reach `kwargs`; the message lists the known ones.
             slamtune::python::MetricKeywords("Trajectory", kwargs,
                                              {"stamps", "positions", "orientations"});
             return slamtune::python::trajectory_from_arrays(stamps, positions, orientations);
           }),
           py::arg("stamps"), py::arg("positions"), py::arg("orientations"))
      .def_property_readonly(
          "stamps",
          [](py::object self) {
            return slamtune::python::stamps_view(self.cast<const slamtune::traj::Trajectory&>(),
                                                 self);
          },
          "seconds (a read-only view), None when the poses carry no stamps")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            return slamtune::python::positions_view(self.cast<const slamtune::traj::Trajectory&>(),
                                                    self);
          },
          "N x 3 metres (a read-only view)")
      .def_property_readonly(
          "orientations",
          [](const slamtune::traj::Trajectory& t) {
            return slamtune::python::orientations_array(t);
          },
          "N x 4 unit quaternions w x y z (a copy)")
      .def("__len__", &slamtune::traj::Trajectory::size)
      .def("path_length", &slamtune::traj::Trajectory::path_length,
           "sum of the distances between consecutive positions, metres")
      .def("__repr__", [](const slamtune::traj::Trajectory& t) {
        return fmt::format("<slamtune.Trajectory {} poses{}, {:.1f} m>", t.size(),
                           t.has_stamps() ? "" : " without stamps", t.path_length());
      });

  module.def("read_trajectory", &read_trajectory_file, py::arg("path"),
             R"(Reads a KITTI, TUM or EuRoC file (format detected from the content).

Keywords: format ("kitti", "tum", "euroc"), times (a KITTI times file),
drop_duplicate_stamps. Problems in the file raise InputError naming FILE:LINE.)");
  slamtune::python::bind_metric_calls(module);
}
