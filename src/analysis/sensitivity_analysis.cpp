#include "analysis/sensitivity_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "core/random.hpp"

namespace slamtune::analysis {

std::string ParameterInfluence::verdict() const {
  if (failing_values > 0) {
    return "fails at " + std::to_string(failing_values) + " of " + std::to_string(values.size()) +
           " values";
  }
  if (!rho_defined())
    return "rho undefined: " + std::to_string(points.size()) +
           " values with an ATE (Spearman needs 3)";
  return significant ? "significant" : "not significant";
}

std::vector<ParameterInfluence> analyse_sensitivity(const std::vector<SweepObservation>& runs,
                                                    const SensitivityOptions& options) {
  if (runs.empty()) throw std::invalid_argument("sensitivity analysis needs at least one run");
  // parameter -> value -> (sum, runs, failures); std::map keeps both in a stable order.
  struct Accumulator {
    double sum = 0.0;
    std::size_t runs = 0;
    std::size_t failures = 0;
  };
  std::map<std::string, std::map<double, Accumulator>> grouped;
  // Every run per parameter for the failure-aware rho: a failed run's ATE is +inf, which
  // average_ranks ranks worst, all failures tied.
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> every_run;
  for (const auto& run : runs) {
    auto& [run_values, run_ates] = every_run[run.parameter];
    run_values.push_back(run.value);
    run_ates.push_back(run.ate ? *run.ate : std::numeric_limits<double>::infinity());
    auto& acc = grouped[run.parameter][run.value];
    if (run.ate) {
      acc.sum += *run.ate;
      ++acc.runs;
    } else {
      ++acc.failures;
    }
  }
  std::vector<ParameterInfluence> result;
  std::uint64_t stream = 0;
  for (const auto& [parameter, values] : grouped) {
    ParameterInfluence influence;
    influence.parameter = parameter;
    std::vector<double> xs, ys;
    for (const auto& [value, acc] : values) {
      influence.values.push_back({value, acc.runs + acc.failures, acc.failures});
      if (acc.failures > 0) ++influence.failing_values;
      if (acc.runs == 0) continue;
      ValuePoint point{value, acc.sum / static_cast<double>(acc.runs), acc.runs, acc.failures};
      influence.points.push_back(point);
      xs.push_back(point.value);
      ys.push_back(point.mean_ate);
    }
    influence.test = spearman_test(xs, ys);
    influence.failure_aware =
        spearman_test(every_run[parameter].first, every_run[parameter].second);
    // Each parameter gets its own bootstrap stream, so adding a parameter leaves others' CIs be.
    influence.interval =
        bootstrap_spearman_interval(xs, ys, options.bootstrap_resamples, options.interval_level,
                                    derive_seed(options.seed, stream++));
    influence.significant = influence.test.method != PValueMethod::undefined &&
                            influence.test.p_value < options.significance_level;
    result.push_back(std::move(influence));
  }
  const bool failure_aware = options.rank_by_failure_aware;
  std::stable_sort(result.begin(), result.end(), [failure_aware](const auto& a, const auto& b) {
    if (failure_aware) return std::fabs(a.failure_aware.rho) > std::fabs(b.failure_aware.rho);
    return std::fabs(a.test.rho) > std::fabs(b.test.rho);
  });
  for (std::size_t i = 0; i < result.size(); ++i) {
    result[i].rank = i + 1;
    result[i].selected = options.top_k == 0 || i < options.top_k;
  }
  return result;
}

}  // namespace slamtune::analysis
