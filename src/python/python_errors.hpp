#pragma once
// Bad input reaches Python as `slamtune.InputError`, a ValueError whose message is the C++ one
// (`FILE:LINE: what to change`) and which carries its parts as `.source` and `.line`. Binding
// code reports bad arguments (array shapes, keywords) by throwing slamtune::InputError too, so
// every bad input takes the one path.

#include <pybind11/pybind11.h>

namespace slamtune::python {

// Creates slamtune.InputError in `module` (the trajectory module, loaded first by the package).
pybind11::object create_input_error_type(pybind11::module_& module);

// Translates slamtune::InputError (as compiled into this module) to `python_type`. Each compiled
// module registers its own translator, all raising the one Python type.
void translate_input_errors(pybind11::object python_type);

}  // namespace slamtune::python
