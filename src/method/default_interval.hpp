#pragma once
// The default config's reference interval from repeated runs (thesis 3.3.1): mean, sample std,
// C_d = t(0.975, N-1) s / sqrt(N) (rule: Student t; z on request). Failed runs are excluded from
// the statistics and counted apart.

#include <optional>
#include <span>
#include <string>

#include "core/statistics.hpp"
#include "method/rates.hpp"

namespace slamtune::method {

struct RepeatSummary {
  DefaultInterval interval;  // lower/upper/mean of the successful runs
  double std_sample = 0.0;
  double half_width = 0.0;
};

// `ates` holds one entry per run; nullopt is a failed run.
RepeatSummary summarize_repeats(std::string sequence, std::span<const std::optional<double>> ates,
                                double level = 0.95, IntervalKind kind = IntervalKind::student_t);

// The interval from a typed-in summary (mean, sample std, n), as a DEFAULT.csv row may give it.
DefaultInterval interval_from_summary(std::string sequence, double mean, double std_sample,
                                      std::size_t n, double level = 0.95,
                                      IntervalKind kind = IntervalKind::student_t);

}  // namespace slamtune::method
