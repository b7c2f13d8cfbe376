#pragma once
// Which parameters influence ATE (thesis 3.2.3-3.2.5): for each parameter of a one-at-a-time
// sweep, average ATE per value, then Spearman's rho between value and mean ATE. Rule: rank by
// |rho| (the thesis ranked by signed rho), report the sign, a p-value and a bootstrap CI, so a
// rho that is only noise says so.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/significance.hpp"

namespace slamtune::method {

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
  std::size_t top_k = 0;  // 0: keep every parameter
};

struct ValuePoint {
  double value = 0.0;
  double mean_ate = 0.0;
  std::size_t runs = 0;      // successful runs averaged
  std::size_t failures = 0;  // failed runs at this value (excluded from the mean)
};

struct ParameterInfluence {
  std::string parameter;
  std::vector<ValuePoint> points;  // ascending by value; values whose runs all failed are absent
  SpearmanTest test;
  BootstrapInterval interval;
  bool significant = false;
  bool selected = false;  // within the top k
  std::size_t rank = 0;   // 1 = largest |rho|
  int sign() const { return test.rho > 0 ? 1 : (test.rho < 0 ? -1 : 0); }
};

// Parameters in order of decreasing |rho| (ties by name). Throws std::invalid_argument on no
// observations.
std::vector<ParameterInfluence> analyse_sensitivity(const std::vector<SweepObservation>& runs,
                                                    const SensitivityOptions& options = {});

}  // namespace slamtune::method
