#pragma once
// Text and JSON renderings of rates and sensitivity results, shared by the CLI verbs and the
// study steps so that `slamtune rates` and a study's test step print the same thing.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/sensitivity_analysis.hpp"
#include "method/rates.hpp"

namespace slamtune::method {

// Rates table (config, Do, Dp, Du, Ds, Df) and the error-reduction table (0.00 inside the CI,
// "failed" for failed runs).
std::string rates_text(const std::vector<CandidateScore>& scores,
                       const std::vector<DefaultInterval>& references);
nlohmann::json rates_json(const std::vector<CandidateScore>& scores,
                          const std::vector<DefaultInterval>& references);

std::string sensitivity_text(const std::vector<analysis::ParameterInfluence>& influences);
nlohmann::json sensitivity_json(const std::vector<analysis::ParameterInfluence>& influences);

}  // namespace slamtune::method
