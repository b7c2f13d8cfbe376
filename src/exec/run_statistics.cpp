#include "exec/run_statistics.hpp"

#include <algorithm>
#include <vector>

namespace slamtune::exec {

RunStatistics summarize_runs(std::span<const storage::RunRecord> runs, double level,
                             IntervalKind kind) {
  RunStatistics s;
  s.interval = kind;
  std::vector<double> ates;
  for (const storage::RunRecord& run : runs) {
    if (run.state != storage::RunState::finished || !run.result) {
      ++s.unfinished;
      continue;
    }
    ++s.runs;
    ++s.by_outcome[run.result->outcome];
    if (const auto ate = run.result->ate_rmse()) {
      ++s.ok;
      ates.push_back(*ate);
    } else if (target::is_failure(run.result->outcome)) {
      ++s.failed;
    } else {
      ++s.unscored;  // ok, but the sequence has no ground truth
    }
  }
  if (!ates.empty()) {
    s.ate = mean_confidence_interval(ates, level, kind);
    s.ate_mean = mean(ates);
    s.ate_std = std_sample(ates);
    s.ate_median = median(ates);
    s.ate_min = *std::min_element(ates.begin(), ates.end());
    s.ate_max = *std::max_element(ates.begin(), ates.end());
  }
  return s;
}

nlohmann::json to_json(const RunStatistics& s) {
  nlohmann::json outcomes = nlohmann::json::object();
  for (const target::Outcome outcome : target::kAllOutcomes) {
    const auto it = s.by_outcome.find(outcome);
    outcomes[std::string(target::to_string(outcome))] = it == s.by_outcome.end() ? 0 : it->second;
  }
  nlohmann::json j{{"runs", s.runs},
                   {"ok", s.ok},
                   {"failed", s.failed},
                   {"unscored", s.unscored},
                   {"unfinished", s.unfinished},
                   {"outcomes", outcomes},
                   {"failure_rate", s.failure_rate()}};
  if (s.ok > 0) {
    j["ate_rmse"] = {{"n", s.ate.n},
                     {"mean", s.ate_mean},
                     {"interval", to_string(s.interval)},
                     {"ci_centre", s.ate.mean},
                     {"std", s.ate_std},
                     {"ci_half_width", s.ate.half_width},
                     {"ci_lower", s.ate.lower},
                     {"ci_upper", s.ate.upper},
                     {"median", s.ate_median},
                     {"min", s.ate_min},
                     {"max", s.ate_max}};
  } else {
    j["ate_rmse"] = nullptr;
  }
  return j;
}

}  // namespace slamtune::exec
