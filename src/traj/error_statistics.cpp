#include "traj/error_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/statistics.hpp"

namespace slamtune::traj {

ErrorStatistics compute_error_statistics(std::span<const double> errors) {
  ErrorStatistics s;
  if (errors.empty()) return s;
  const double n = static_cast<double>(errors.size());
  double sum = 0.0, sse = 0.0;
  s.min = errors[0];
  s.max = errors[0];
  for (const double e : errors) {
    sum += e;
    sse += e * e;
    s.min = std::min(s.min, e);
    s.max = std::max(s.max, e);
  }
  s.mean = sum / n;
  s.sse = sse;
  s.rmse = std::sqrt(sse / n);
  // Two-pass deviation, as numpy.std computes it (no cancellation from sum of squares).
  double squared_deviation = 0.0;
  for (const double e : errors) squared_deviation += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(squared_deviation / n);
  s.median = slamtune::median(errors);
  return s;
}

nlohmann::ordered_json to_json(const ErrorStatistics& stats) {
  return nlohmann::ordered_json{
      {"rmse", stats.rmse}, {"mean", stats.mean}, {"median", stats.median}, {"std", stats.std},
      {"min", stats.min},   {"max", stats.max},   {"sse", stats.sse}};
}

}  // namespace slamtune::traj
