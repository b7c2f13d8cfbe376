#pragma once
// The validation race (the decision part of the validate step), from finished runs alone, so
// the pipeline, a resumed study, the report and `slamtune recommend` replay the same decisions.
//
// The claim a survivor makes is "better on sequences the tuning never saw": a claim about
// sequences, so the validation sequence is the unit of evidence. Seeds within a sequence only
// measure and reduce the target's noise there; they never add sequences. (Pooling sequences x
// seeds into one test, as slamtune once did, counts 12 copies of a deterministic run as 12
// observations, and lets many seeds on a few sequences turn "better on these" into "better
// anywhere": an effect that helps on one street and hurts on another survived such a race in
// 19 % of whole pipelines where 5 % were promised.)
//
// At each look (seeds per sequence: ValidateStep::looks()), for every candidate still in the
// race and every validation sequence s, the sequence's log ratio is
//   d_s = mean_r log ATE_default(s, r) - mean_r log ATE_candidate(s, r),
// over the look's seeds (the same seeds for both, so common noise cancels; a config whose first
// two repeats on s were copies, method/repeat_copies.hpp, contributes its one value). Across the
// m sequences, Wilcoxon's signed-rank test asks whether the d_s lean above zero (the per-sequence
// effects are symmetric about zero under the null: a config no better on average). Then:
// - a candidate with a failed run is out (a config that crashes is never recommended);
// - one significantly worse than the default (one-sided p < alpha), or than the best candidate
//   still in the race (the same test on its sequences' log ratios to the best's), is out:
//   eliminations only save runs, they cannot admit a config;
// - one that beats the default with Holm-adjusted p < alpha / looks survives (Holm over every
//   candidate that entered, Bonferroni over the looks planned, so the chance that a config with
//   no real gain on average over sequences survives is <= alpha in total).
// The smallest p m sequences can give is 2^-m, whatever the seeds: the study file refuses a race
// whose sequences cannot reach its threshold (race_sequences_needed).
// A look that would run nothing new (every config still racing gave copies on every sequence)
// is dropped: its data would be the last look's. The race ends when no candidate is undecided,
// or after the last look. The winner is the survivor with the largest mean log ratio over the
// sequences (the geometric-mean ATE ratio).

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/paired_tests.hpp"
#include "method/repeat_copies.hpp"
#include "studyfile/race_sequences.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::method {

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
  std::size_t runs = 0;             // its validation runs its last test used
  std::size_t failures = 0;
  WilcoxonTest test;    // across the validation sequences, against the default, at its last look
  double p_holm = 1.0;  // Holm-adjusted one-sided p at its last look
  // d_s per validation sequence (the step's order) at its last look; +inf where the default
  // failed and it did not.
  std::vector<double> sequence_log_ratios;
  double mean_log_ratio = 0.0;              // over the sequences' finite d_s
  double reduction_percent = 0.0;           // 100 (1 - exp(-mean_log_ratio))
  std::size_t deterministic_sequences = 0;  // where its first two repeats were copies
  bool in_race() const { return state == RaceState::undecided || state == RaceState::survived; }
};

struct RaceOutcome {
  std::vector<RaceCandidate> candidates;
  std::size_t looks_done = 0;
  std::size_t looks_planned = 0;
  std::size_t looks_dropped = 0;  // left out: they would only have added copies
  bool finished = false;
  std::size_t next_repeats = 0;  // seeds per sequence of the look waiting for runs
  // Runs the waiting look needs: repeats [0, n) per config (index 0 the default, i + 1
  // candidate i; empty for a config out of the race) per validation sequence (the step's
  // order). A config first runs 2 seeds per sequence, and more only where those were not copies.
  std::vector<std::vector<std::size_t>> repeats_needed;
  double threshold = 0.0;  // what a Holm-adjusted p must be below: alpha / looks planned
  std::size_t default_deterministic_sequences = 0;
  std::optional<std::size_t> winner;
  // Whether the default and every candidate that ran gave copies on every validation sequence:
  // a deterministic target, whose seeds add nothing.
  bool deterministic = false;
};

// `eligible[i]`: candidate i may race (false: not_eligible).
RaceOutcome decide_race(const studyfile::ValidateStep& step, const FinishedRuns& default_runs,
                        const std::vector<FinishedRuns>& candidates,
                        const std::vector<bool>& eligible);

// --- Accuracy and speed together (issue 34): "as accurate, but faster"
//
// A config that trades accuracy for speed claims two things, each about sequences, so the
// validation sequence stays the unit:
// - accuracy non-inferior with a margin (`margin: 10%`): with d_s as above, the claim is that
//   the config's ATE is at most (1 + margin) times the default's, i.e. d_s + log(1 + margin)
//   leans above zero. One-sided: Wilcoxon's signed-rank test of d_s + log(1 + margin), whose
//   inversion is the upper confidence bound of the log ratio log(ATE_config / ATE_default)
//   lying below log(1 + margin);
// - speed superior: e_s = mean_r log cost_default(s, r) - mean_r log cost_config(s, r) (cost:
//   CPU seconds per frame) leans above zero, by the same test.
// Each claim is Holm-adjusted over the candidates and Bonferroni over the looks, as survival
// is, so the chance that a config truly worse than the margin is called not_worse is <= alpha.

enum class AccuracyVerdict {
  better,        // shown better than the default
  not_worse,     // shown within the margin (not better)
  inconclusive,  // neither shown
  worse,         // shown worse beyond the margin
};
std::string to_string(AccuracyVerdict verdict);  // "better", "not_worse", "inconclusive", "worse"

struct MarginTest {
  AccuracyVerdict verdict = AccuracyVerdict::inconclusive;
  WilcoxonTest superiority;    // of the d_s
  WilcoxonTest within_margin;  // of the d_s + log(1 + margin)
};
// The verdict of one look at level alpha (per-test p-values, no adjustment): better when the
// d_s lean above 0 (p_greater < alpha), else not_worse when d_s + log(1 + margin) lean above 0,
// worse when they lean below 0, inconclusive otherwise. +inf/-inf d_s (one side failed) count
// as the test counts them. Throws std::invalid_argument for a margin outside (0, 1).
MarginTest accuracy_within_margin(const std::vector<double>& log_ratios, double margin,
                                  double alpha);

// The speed-up over sequences from e_s: exp(mean e_s) (the geometric mean of cost_default /
// cost_config) with a 95 % Student-t interval of the mean, transformed back, and the signed-rank
// test of the e_s. nullopt for fewer than 2 finite e_s.
struct Speedup {
  double speedup = 1.0;
  double lower = 1.0;
  double upper = 1.0;
  WilcoxonTest test;
};
std::optional<Speedup> speedup_over_sequences(const std::vector<double>& log_cost_ratios,
                                              double level = 0.95);

enum class SpeedState { undecided, faster, slower, unknown };
std::string to_string(SpeedState state);

struct TradeOffCandidate {
  RaceState state = RaceState::undecided;  // survived: both claims shown; out: failed or worse
  AccuracyVerdict accuracy = AccuracyVerdict::inconclusive;
  SpeedState speed = SpeedState::undecided;
  std::size_t decided_at_look = 0;
  std::size_t runs = 0;
  std::size_t failures = 0;
  std::vector<double> sequence_log_ratios;       // d_s
  std::vector<double> sequence_log_cost_ratios;  // e_s (NaN where a run's cost is unknown)
  MarginTest margin_test;
  std::optional<Speedup> speedup;
  double p_holm_better = 1.0;     // Holm-adjusted superiority of accuracy
  double p_holm_not_worse = 1.0;  // Holm-adjusted non-inferiority
  double p_holm_faster = 1.0;     // Holm-adjusted superiority of speed
  double mean_log_ratio = 0.0;
  bool in_race() const { return state == RaceState::undecided || state == RaceState::survived; }
};

struct TradeOffOutcome {
  std::vector<TradeOffCandidate> candidates;
  double margin = 0.1;
  std::size_t looks_done = 0;
  std::size_t looks_planned = 0;
  double threshold = 0.0;  // alpha / looks planned
  bool finished = false;
  std::size_t next_repeats = 0;
  // As RaceOutcome's; also empty for a survivor whose two claims are shown (it runs no more).
  std::vector<std::vector<std::size_t>> repeats_needed;
};

// The race of candidates that may trade accuracy for speed, on the looks of `step`: at each
// look every candidate still racing gets its accuracy verdict (Holm over the candidates, the
// threshold alpha / looks) and its speed state (faster: Holm-adjusted p_greater below the
// threshold; slower: p_less < alpha; unknown: a run without a cost). A failed run or a
// worse-beyond-the-margin verdict puts it out; it survives once its accuracy is better or
// not_worse and it is faster; the race ends when every candidate's two claims are decided or
// after the last look. Which survivor to recommend (accuracy, speed, balanced) is the caller's.
TradeOffOutcome decide_trade_off_race(const studyfile::ValidateStep& step, double margin,
                                      const FinishedRuns& default_runs,
                                      const std::vector<FinishedRuns>& candidates,
                                      const std::vector<bool>& eligible);

}  // namespace slamtune::method
