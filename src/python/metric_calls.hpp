#pragma once
// slamtune.ape / rpe / drift: the library's evaluate_ape, evaluate_rpe and evaluate_kitti_drift
// with the CLI's options as keywords, on trajectories or files (read as the CLI reads them).
// Reading and evaluating run without the GIL. Each returns a result object with the statistics
// as attributes, the per-pose errors as a numpy view and `to_dict()`, the CLI's --json object.

#include <pybind11/pybind11.h>

namespace slamtune::python {

// Adds ApeResult, RpeResult, DriftResult and the three functions to `module`.
void bind_metric_calls(pybind11::module_& module);

}  // namespace slamtune::python
