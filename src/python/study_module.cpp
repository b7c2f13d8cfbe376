// slamtune._study: studies in storage seen from Python, loaded by the package on first use of
// slamtune.Study (it links the study, method and target layers, which `import slamtune` does
// not need). python/slamtune/study.py turns its column dicts into pandas DataFrames.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "python/python_errors.hpp"
#include "python/study_ask_tell.hpp"
#include "python/study_handle.hpp"

namespace py = pybind11;
using slamtune::python::StudyHandle;

PYBIND11_MODULE(_study, module) {
  module.doc() = "slamtune's studies (the C++ library, see slamtune.Study)";
  // One Python type for bad input, whichever module raised it.
  slamtune::python::translate_input_errors(
      py::module_::import("slamtune._traj").attr("InputError"));

  py::class_<StudyHandle, std::shared_ptr<StudyHandle>>(module, "StudyHandle")
      .def_static("open", &StudyHandle::open, py::arg("target"), py::arg("name") = py::none(),
                  py::arg("storage") = py::none())
      .def_property_readonly("name", &StudyHandle::name)
      .def_property_readonly("storage", &StudyHandle::storage_url)
      .def_property_readonly("study_file", &StudyHandle::study_file)
      .def_property_readonly("attributes", &StudyHandle::attributes)
      .def("trials_columns", &StudyHandle::trials_columns)
      .def("runs_columns", &StudyHandle::runs_columns)
      .def("steps", &StudyHandle::steps)
      .def("recommendation", &StudyHandle::recommendation)
      .def_property_readonly("alignment", &StudyHandle::alignment)
      .def("importance", &StudyHandle::importance, py::arg("step") = "");

  using slamtune::python::AskTellWorker;
  py::class_<AskTellWorker, std::shared_ptr<AskTellWorker>>(module, "AskTellWorker")
      .def(py::init<const std::string&, const std::string&, const std::string&>(),
           py::arg("storage"), py::arg("study"), py::arg("alignment"))
      .def("claim", &AskTellWorker::claim)
      .def("tell_trajectory", &AskTellWorker::tell_trajectory, py::arg("run"), py::arg("stamps"),
           py::arg("positions"), py::arg("orientations"))
      .def("tell_value", &AskTellWorker::tell_value, py::arg("run"), py::arg("value"))
      .def("tell_failure", &AskTellWorker::tell_failure, py::arg("run"), py::arg("cause"))
      .def("close", &AskTellWorker::close);
}
