#pragma once
// The validation race (the decision part of the validate step), from finished runs alone, so
// the pipeline, a resumed study, the report and `slamtune recommend` replay the same decisions.
//
// At each look (seeds per sequence: ValidateStep::looks()), for every candidate still in the
// race, the paired log ratios d = log(ATE_default / ATE_candidate) over validation sequences x
// seeds (same seed, same sequence: the pair shares its noise) are tested with Wilcoxon's
// signed-rank test:
// - a candidate with a failed run is out (a config that crashes is never recommended);
// - one significantly worse than the default (one-sided p < alpha), or than the best candidate
//   still in the race, is out: eliminations only save runs, they cannot admit a config;
// - one that beats the default with Holm-adjusted p < alpha / looks survives (Holm over every
//   candidate that entered, Bonferroni over the looks, so the chance that a config with no real
//   gain survives is <= alpha in total).
// The race ends when no candidate is undecided, or after the last look. The winner is the
// survivor with the largest mean log ratio (the geometric-mean ATE ratio) on the last look.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/paired_tests.hpp"
#include "method/study_file.hpp"

namespace slamtune::method {

// Finished runs of one config: (sequence, repeat) -> ATE, nullopt when the run failed.
using RaceRuns = std::map<std::pair<std::string, std::int64_t>, std::optional<double>>;

enum class RaceState {
  undecided,           // still racing, or the race ended without evidence either way
  survived,            // better than the default with evidence
  worse_than_default,  // eliminated
  worse_than_best,     // eliminated: another candidate is significantly better
  failed,              // eliminated: a validation run failed
  not_eligible,        // did not pass thesis eq. 4.1 (require_eq_4_1): not raced
};
std::string to_string(RaceState state);

struct RaceCandidate {
  RaceState state = RaceState::undecided;
  std::size_t decided_at_look = 0;  // 1-based look of the decision (0: none)
  std::size_t pairs = 0;            // pairs in its last test
  std::size_t failures = 0;
  WilcoxonTest test;               // against the default, at its last look
  double p_holm = 1.0;             // Holm-adjusted one-sided p at its last look
  double mean_log_ratio = 0.0;     // over pairs where both runs succeeded
  double reduction_percent = 0.0;  // 100 (1 - exp(-mean_log_ratio))
  bool in_race() const { return state == RaceState::undecided || state == RaceState::survived; }
};

struct RaceOutcome {
  std::vector<RaceCandidate> candidates;
  std::size_t looks_done = 0;
  std::size_t looks_planned = 0;
  bool finished = false;
  std::size_t next_repeats = 0;  // seeds per sequence the next look needs (when not finished)
  double threshold = 0.0;        // what a Holm-adjusted p must be below: alpha / looks
  std::optional<std::size_t> winner;
};

// `eligible[i]`: candidate i may race (false: not_eligible).
RaceOutcome decide_race(const ValidateStep& step, const RaceRuns& default_runs,
                        const std::vector<RaceRuns>& candidates, const std::vector<bool>& eligible);

}  // namespace slamtune::method
