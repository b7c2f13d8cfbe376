#include "report/convergence_line.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slamtune::report {

ConvergenceLine convergence_line(const method::TrainResult& train, std::size_t workers) {
  ConvergenceLine line;
  double used_runs = 0.0, used_seconds = 0.0;
  double best_so_far = std::numeric_limits<double>::infinity();
  // A point is kept when it starts or ends a flat stretch; the one before it is kept (it ends
  // the stretch) once the value changes. `pending` is the latest point not yet kept.
  bool pending = false;
  double pending_runs = 0.0, pending_seconds = 0.0;
  const auto keep = [&](double runs, double seconds, double best) {
    line.runs.push_back(runs);
    line.seconds.push_back(seconds);
    line.best.push_back(best);
  };
  for (const auto& trial : train.trials) {
    used_runs += static_cast<double>(trial.runs);
    used_seconds += trial.run_seconds / static_cast<double>(std::max<std::size_t>(workers, 1));
    const double before = best_so_far;
    if (trial.full_fidelity() && trial.objective)
      best_so_far = std::min(best_so_far, *trial.objective);
    if (!std::isfinite(best_so_far)) continue;
    if (line.best.empty() || best_so_far != before) {
      if (pending) keep(pending_runs, pending_seconds, before);  // the end of the last stretch
      keep(used_runs, used_seconds, best_so_far);                // the start of a new one
      pending = false;
    } else {
      pending = true;
      pending_runs = used_runs;
      pending_seconds = used_seconds;
    }
  }
  if (pending) keep(pending_runs, pending_seconds, best_so_far);
  return line;
}

}  // namespace slamtune::report
