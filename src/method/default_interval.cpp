#include "method/default_interval.hpp"

#include <cmath>
#include <vector>

namespace slamtune::method {

RepeatSummary summarize_repeats(std::string sequence, std::span<const std::optional<double>> ates,
                                double level, IntervalKind kind) {
  std::vector<double> ok;
  std::size_t failures = 0;
  for (const auto& ate : ates) {
    if (ate) {
      ok.push_back(*ate);
    } else {
      ++failures;
    }
  }
  const auto ci = mean_confidence_interval(ok, level, kind);
  RepeatSummary summary;
  summary.interval.sequence = std::move(sequence);
  summary.interval.mean = ci.mean;
  summary.interval.lower = ci.lower;
  summary.interval.upper = ci.upper;
  summary.interval.runs = ok.size();
  summary.interval.failures = failures;
  summary.std_sample = std_sample(ok);
  summary.half_width = ci.half_width;
  return summary;
}

DefaultInterval interval_from_summary(std::string sequence, double mean, double std_sample,
                                      std::size_t n, double level, IntervalKind kind) {
  DefaultInterval interval;
  interval.sequence = std::move(sequence);
  interval.mean = mean;
  interval.runs = n;
  const double half =
      n >= 2 ? interval_quantile(n, level, kind) * std_sample / std::sqrt(static_cast<double>(n))
             : 0.0;
  interval.lower = mean - half;
  interval.upper = mean + half;
  return interval;
}

}  // namespace slamtune::method
