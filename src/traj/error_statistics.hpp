#pragma once
// The statistics evo reports for an error array: rmse, mean, median, std (population, ddof 0),
// min, max, sse.

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <span>

namespace slamtune::traj {

struct ErrorStatistics {
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;
};

ErrorStatistics compute_error_statistics(std::span<const double> errors);

// {"rmse": ..., "mean": ..., "median": ..., "std": ..., "min": ..., "max": ..., "sse": ...}
nlohmann::ordered_json to_json(const ErrorStatistics& stats);

}  // namespace slamtune::traj
