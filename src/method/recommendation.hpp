#pragma once
// The one answer a study gives its user: which config to use, or "keep the default: no
// candidate is better with evidence", with the held-out evidence per test sequence.
//
// The candidate is the winner of the last validate step's race (it beat the default on
// validation sequences no tuning step saw, with Holm's correction). A test step after the race
// then measures it on test sequences, paired run by run with the default's baseline runs (same
// sequence, same seed): per sequence the error reduction from the paired log ratios with a
// Student-t 95 % interval and p-value, Holm-adjusted over the test sequences, and a verdict.
// A test sequence is a claim about that sequence, so there the seeds are the evidence: they
// measure the target's noise on it. Where both the candidate and the default gave copies of one
// run (method/repeat_copies.hpp) there is no noise to test: the error reduction is exact, the
// verdict is its sign, and no p-value or interval is given. Where only one side is
// deterministic, its one value meets every run of the other.
// A config whose held-out error is higher than the default's on any test sequence, or that
// failed a test run, is never recommended: the answer is then the default, and says why.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/paired_tests.hpp"
#include "method/study_results.hpp"
#include "method/trade_off_recommendation.hpp"

namespace slamtune::method {

enum class TestVerdict { better, same, worse };
std::string to_string(TestVerdict verdict);

struct HeldOutSequence {
  std::string sequence;
  std::size_t pairs = 0;     // candidate runs paired with a default run of the same seed
  std::size_t failures = 0;  // candidate runs that failed
  std::optional<PairedReduction> reduction;       // with noise to test
  bool deterministic = false;                     // both gave copies of one run: no noise
  std::optional<double> exact_reduction_percent;  // when deterministic
  double p_holm = 1.0;                            // when not deterministic
  TestVerdict verdict = TestVerdict::same;
  // The error reduction, exact or estimated; nullopt when there is none (failures).
  std::optional<double> reduction_percent() const {
    if (exact_reduction_percent) return exact_reduction_percent;
    if (reduction) return reduction->reduction_percent;
    return std::nullopt;
  }
};

struct Recommendation {
  bool use_config = false;                  // false: keep the default
  std::optional<SelectedConfig> candidate;  // the race's winner, if any
  std::string reason;                       // one sentence: why this answer
  std::string validate_step;
  std::string test_step;  // "" when no test step has measured the winner
  std::vector<HeldOutSequence> test;
  double alpha = 0.05;
  bool deterministic = false;  // the race found every config's repeats copies of one run
  // A study that trades accuracy for speed (its validate step ran the trade-off race): the
  // preference the candidate was chosen by, the margin, and the held-out evidence (verdict and
  // speed-up per test sequence; `test` above stays empty).
  std::optional<Prefer> prefer;
  double margin = 0.0;
  std::optional<ObjectiveMetric> speed;
  std::optional<TradeOffTest> trade_off;
};

// From what the study holds. InputError (naming the study file) when the file has no validate
// step or its validation has not run: the message says what to run. `prefer` overrides the
// validate step's preference in a trade-off study (`recommend --prefer`); InputError when the
// study trades nothing or the preference needs an objective it lacks.
Recommendation recommend(const studyfile::StudyFile& file, const StudyResults& results,
                         double alpha = 0.05, std::optional<Prefer> prefer = std::nullopt);

// {"recommendation": "config"|"default", "config": {...}, "reason": "...", "test": [{"sequence",
//  "error_reduction_percent", "ci_percent": [lo, hi], "p_value", "p_holm", "deterministic",
//  "verdict"}], ...}; ci_percent, p_value and p_holm are null where the sequence is
//  deterministic. A trade-off study's adds "prefer", "margin", "speed_metric", "speedup" and
//  "speedup_ci" over the test sequences, and per test entry "verdict" (better, not_worse,
//  inconclusive, worse), "error_ratio", "speedup", "speedup_ci".
nlohmann::ordered_json recommendation_json(const Recommendation& recommendation);
// The lines a person reads first (the CLI's and the report's opening).
std::vector<std::string> recommendation_lines(const Recommendation& recommendation);

}  // namespace slamtune::method
