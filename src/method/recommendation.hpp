#pragma once
// The one answer a study gives its user: which config to use, or "keep the default: no
// candidate is better with evidence", with the held-out evidence per test sequence.
//
// The candidate is the winner of the last validate step's race (it beat the default on
// validation sequences no tuning step saw, with Holm's correction). A test step after the race
// then measures it on test sequences, paired run by run with the default's baseline runs (same
// sequence, same seed): per sequence the error reduction from the paired log ratios with a
// Student-t 95 % interval and p-value, Holm-adjusted over the test sequences, and a verdict.
// A config whose held-out error is higher than the default's on any test sequence, or that
// failed a test run, is never recommended: the answer is then the default, and says why.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/paired_tests.hpp"
#include "method/study_results.hpp"

namespace slamtune::method {

enum class TestVerdict { better, same, worse };
std::string to_string(TestVerdict verdict);

struct HeldOutSequence {
  std::string sequence;
  std::size_t pairs = 0;     // candidate runs paired with a default run of the same seed
  std::size_t failures = 0;  // candidate runs that failed
  std::optional<PairedReduction> reduction;
  double p_holm = 1.0;
  TestVerdict verdict = TestVerdict::same;
};

struct Recommendation {
  bool use_config = false;                  // false: keep the default
  std::optional<SelectedConfig> candidate;  // the race's winner, if any
  std::string reason;                       // one sentence: why this answer
  std::string validate_step;
  std::string test_step;  // "" when no test step has measured the winner
  std::vector<HeldOutSequence> test;
  double alpha = 0.05;
};

// From what the study holds. InputError (naming the study file) when the file has no validate
// step or its validation has not run: the message says what to run.
Recommendation recommend(const StudyFile& file, const StudyResults& results, double alpha = 0.05);

// {"recommendation": "config"|"default", "config": {...}, "reason": "...", "test": [{"sequence",
//  "error_reduction_percent", "ci_percent": [lo, hi], "p_value", "verdict"}], ...}
nlohmann::ordered_json recommendation_json(const Recommendation& recommendation);
// The lines a person reads first (the CLI's and the report's opening).
std::vector<std::string> recommendation_lines(const Recommendation& recommendation);

}  // namespace slamtune::method
