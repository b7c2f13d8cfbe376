#pragma once
// nlohmann JSON values as Python objects (dict, list, str, int, float, bool, None), so that a
// result's `to_dict()` is exactly what the CLI prints with --json.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace slamtune::python {

pybind11::object to_python(const nlohmann::ordered_json& value);

}  // namespace slamtune::python
