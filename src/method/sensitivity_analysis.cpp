#include "method/sensitivity_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/random.hpp"

namespace slamtune::method {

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
  for (const auto& run : runs) {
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
      if (acc.runs == 0) continue;
      ValuePoint point{value, acc.sum / static_cast<double>(acc.runs), acc.runs, acc.failures};
      influence.points.push_back(point);
      xs.push_back(point.value);
      ys.push_back(point.mean_ate);
    }
    influence.test = spearman_test(xs, ys);
    // Each parameter gets its own bootstrap stream, so adding a parameter leaves others' CIs be.
    influence.interval =
        bootstrap_spearman_interval(xs, ys, options.bootstrap_resamples, options.interval_level,
                                    derive_seed(options.seed, stream++));
    influence.significant = influence.test.method != PValueMethod::undefined &&
                            influence.test.p_value < options.significance_level;
    result.push_back(std::move(influence));
  }
  std::stable_sort(result.begin(), result.end(), [](const auto& a, const auto& b) {
    return std::fabs(a.test.rho) > std::fabs(b.test.rho);
  });
  for (std::size_t i = 0; i < result.size(); ++i) {
    result[i].rank = i + 1;
    result[i].selected = options.top_k == 0 || i < options.top_k;
  }
  return result;
}

}  // namespace slamtune::method
