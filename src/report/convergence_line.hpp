#pragma once
// The convergence figure's line for one training step: the best full-fidelity objective so far
// against the runs spent and the run time spent, one point per trial from the first that has
// one. Flat between improvements, so only the ends of each flat stretch are kept: the same
// picture from a handful of points instead of one per trial (a million in a big step).

#include <cstddef>
#include <vector>

#include "method/study_results.hpp"

namespace slamtune::report {

struct ConvergenceLine {
  std::vector<double> runs;     // target runs spent, after the point's trial
  std::vector<double> seconds;  // run time spent (sum of run wall times / workers)
  std::vector<double> best;     // best full-fidelity objective so far
};

// Empty when no trial has a full-fidelity objective yet.
ConvergenceLine convergence_line(const method::TrainResult& train, std::size_t workers);

}  // namespace slamtune::report
