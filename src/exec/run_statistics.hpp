#pragma once
// The statistics of repeated runs of one config: ATE mean, std and 95 % CI over the successful
// runs only, with the count of every failure beside them (a failure is never averaged in).

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <span>

#include "core/statistics.hpp"
#include "storage/storage.hpp"

namespace slamtune::exec {

struct RunStatistics {
  std::int64_t runs = 0;        // finished runs considered
  std::int64_t ok = 0;          // of which scored
  std::int64_t failed = 0;      // crashed + timeout + no_trajectory + incomplete + invalid
  std::int64_t unscored = 0;    // ok runs without ground truth to score them
  std::int64_t unfinished = 0;  // queued, running or interrupted (not part of the statistics)
  std::map<target::Outcome, std::int64_t> by_outcome;
  ConfidenceInterval ate;  // of ate_rmse over ok runs (n = ok); half_width 0 when n < 2; its
                           // centre is the geometric mean under the log-t rule
  IntervalKind interval = IntervalKind::student_t;  // the rule behind `ate`
  double ate_mean = 0.0;                            // arithmetic mean
  double ate_std = 0.0;                             // sample standard deviation
  double ate_median = 0.0;
  double ate_min = 0.0;
  double ate_max = 0.0;
  double failure_rate() const {
    return runs ? static_cast<double>(failed) / static_cast<double>(runs) : 0.0;
  }
};

RunStatistics summarize_runs(std::span<const storage::RunRecord> runs, double level = 0.95,
                             IntervalKind kind = IntervalKind::student_t);
nlohmann::json to_json(const RunStatistics& statistics);

}  // namespace slamtune::exec
