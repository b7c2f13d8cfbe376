#include "python/python_errors.hpp"

#include <exception>

#include "core/input_error.hpp"

namespace py = pybind11;

namespace slamtune::python {
namespace {

// The Python type, kept for the translator. A leaked reference: the type lives as long as the
// interpreter, and releasing it at exit would run after Python's own teardown.
PyObject*& input_error_type() {
  static PyObject* type = nullptr;
  return type;
}

}  // namespace

py::object create_input_error_type(py::module_& module) {
  py::object type = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "slamtune.InputError",
      "Bad input (a file, an array, a keyword): the message names where (FILE:LINE or the "
      "argument) and what to change. A ValueError; .source and .line hold the parts.",
      PyExc_ValueError, nullptr));
  if (!type) throw py::error_already_set();
  module.attr("InputError") = type;
  return type;
}

void translate_input_errors(py::object python_type) {
  input_error_type() = python_type.release().ptr();
  py::register_exception_translator([](std::exception_ptr pending) {
    try {
      if (pending) std::rethrow_exception(pending);
    } catch (const InputError& e) {
      PyObject* type = input_error_type();
      py::object error = py::reinterpret_borrow<py::object>(type)(e.what());
      error.attr("source") = e.source();
      error.attr("line") = e.line();
      PyErr_SetObject(type, error.ptr());
    }
  });
}

}  // namespace slamtune::python
