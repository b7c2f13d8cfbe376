#pragma once
// Which parameters influence ATE (thesis 3.2.3-3.2.5): for each parameter of a one-at-a-time
// sweep, average ATE per value, then Spearman's rho between value and mean ATE. Rule: rank by
// |rho| (the thesis ranked by signed rho), report the sign, a p-value and a bootstrap CI, so a
// rho that is only noise says so.
//
// Failures are outcomes, never numbers: the thesis's rho uses successful runs only, so a
// parameter whose values crash the SLAM can look insensitive ("undefined" when only one value
// ran). Each parameter therefore also counts the values at which a run failed, and carries a
// failure-aware rho: Spearman over every run with failed runs ranked worst (tied among
// themselves), which `rank_by: failure_aware` ranks by.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/significance.hpp"

namespace slamtune::analysis {

// One run of the sweep: the parameter varied, its value, the ATE (nullopt = failed run).
struct SweepObservation {
  std::string parameter;
  double value = 0.0;
  std::optional<double> ate;
};

struct SensitivityOptions {
  double significance_level = 0.05;  // p below this is "significant"
  std::size_t bootstrap_resamples = 2000;
  double interval_level = 0.95;
  std::uint64_t seed = 1;
  std::size_t top_k = 0;               // 0: keep every parameter
  bool rank_by_failure_aware = false;  // rank by the failure-aware rho instead of the thesis's
};

struct ValuePoint {
  double value = 0.0;
  double mean_ate = 0.0;
  std::size_t runs = 0;      // successful runs averaged
  std::size_t failures = 0;  // failed runs at this value (excluded from the mean)
};

struct ValueFailures {
  double value = 0.0;
  std::size_t runs = 0;  // every finished run at this value
  std::size_t failures = 0;
  double failure_rate() const {
    return runs ? static_cast<double>(failures) / static_cast<double>(runs) : 0.0;
  }
};

struct ParameterInfluence {
  std::string parameter;
  std::vector<ValuePoint> points;     // ascending by value; values whose runs all failed are absent
  std::vector<ValueFailures> values;  // every value swept, ascending, with its failure count
  std::size_t failing_values = 0;     // values with at least one failed run
  SpearmanTest failure_aware;         // over every run, failures ranked worst
  SpearmanTest test;
  BootstrapInterval interval;
  bool significant = false;
  bool selected = false;  // within the top k
  std::size_t rank = 0;   // 1 = largest |rho|
  int sign() const { return test.rho > 0 ? 1 : (test.rho < 0 ? -1 : 0); }
  // A rank correlation of fewer than 3 points says nothing (rho of 2 points is +-1 or 0 by
  // construction, with no p-value): then it is undefined, and shown as such, not as 0.
  bool rho_defined() const { return points.size() >= 3; }
  // "significant", "not significant", or "fails at 2 of 5 values" when a value failed: a
  // parameter that breaks the SLAM is sensitive whatever rho says.
  std::string verdict() const;
};

// Parameters in order of decreasing |rho| (ties by name). Throws std::invalid_argument on no
// observations.
std::vector<ParameterInfluence> analyse_sensitivity(const std::vector<SweepObservation>& runs,
                                                    const SensitivityOptions& options = {});

}  // namespace slamtune::analysis
