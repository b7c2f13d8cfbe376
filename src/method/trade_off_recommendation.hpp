#pragma once
// "As accurate, but faster" (issue 34): which survivor of a trade-off race to hand out, and the
// held-out evidence on each test sequence, in the shape `recommend --json` gives it.
//
// Choosing among the race's survivors (each shown not worse within the margin, or better, and
// faster on the validation sequences): prefer accuracy takes the one with the largest mean log
// ratio of the default's ATE to its own; speed the largest speed-up; balanced the largest sum of
// the two log ratios (ATE and CPU seconds per frame alike, the product of the two gains).
// Ties: the earlier candidate.
//
// On a test sequence the seeds are the evidence, paired run by run with the default's (same
// sequence, same seed), as the single-objective recommendation has it, and tested as it tests
// them, with Student-t: the accuracy verdict is held_out_accuracy of the paired log ratios at
// alpha (better, not_worse, inconclusive, worse);
// when both sides gave one run copied (a deterministic target) the exact ratio decides (better
// above 1, not_worse within the margin, worse beyond). The speed-up is the geometric mean of the
// paired CPU-second ratios with a Student-t 95 % interval. Over all test sequences the speed-up
// takes the sequence as the unit: the geometric mean of the sequences' speed-ups, and its
// interval over the sequences (over the pairs of the one sequence when there is one).
// A config worse beyond the margin, or inconclusive, on any test sequence, or with a failed
// test run, is never recommended.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "method/objective_values.hpp"
#include "method/repeat_copies.hpp"
#include "method/validation_race.hpp"

namespace slamtune::method {

// What `prefer` ranks a survivor by: its mean log ratio of the default's ATE to its own
// (accuracy), the log of its speed-up (speed), or their sum (balanced); -inf without a speed-up.
double trade_off_score(const TradeOffCandidate& candidate, Prefer prefer);

// The verdict on one test sequence from its paired log ratios d = log(ATE_default / ATE_config)
// over the seeds: the one-sided Student-t bounds at alpha of the mean d (a 1 - 2 alpha interval)
// say better when the lower bound is above 0, not_worse when it is above -log(1 + margin) (the
// upper bound of log(ATE_config / ATE_default) below log(1 + margin)), worse when the upper bound
// is below -log(1 + margin), inconclusive otherwise (and with fewer than 2 finite ratios).
AccuracyVerdict held_out_accuracy(const std::vector<double>& log_ratios, double margin,
                                  double alpha = 0.05);

// The survivor to recommend under `prefer`; nullopt when none survived.
std::optional<std::size_t> pick_trade_off(const TradeOffOutcome& race, Prefer prefer);

struct TradeOffTestSequence {
  std::string sequence;
  std::size_t pairs = 0;
  std::size_t failures = 0;
  bool deterministic = false;
  AccuracyVerdict verdict = AccuracyVerdict::inconclusive;
  double error_ratio = 1.0;  // geometric mean ATE_config / ATE_default over the pairs
  std::optional<Speedup> speedup;
};

// One test sequence from the default's and the config's finished runs on it.
TradeOffTestSequence trade_off_test_sequence(const std::string& sequence,
                                             const FinishedRuns& default_runs,
                                             const FinishedRuns& config_runs, double margin,
                                             double alpha = 0.05);

struct TradeOffTest {
  std::vector<TradeOffTestSequence> sequences;
  std::optional<Speedup> speedup;  // over all test sequences
  bool recommendable = false;      // better or not_worse everywhere, no failure
  std::string reason;              // why not, when not
};
TradeOffTest trade_off_test(const std::vector<std::string>& sequences,
                            const FinishedRuns& default_runs, const FinishedRuns& config_runs,
                            double margin, double alpha = 0.05);

// The fields `recommend --json` adds for a trade-off: per test entry "verdict", "speedup",
// "speedup_ci" ([lo, hi]; null without a speed-up), and at the top level "speedup",
// "speedup_ci" over all test sequences and "prefer".
nlohmann::ordered_json trade_off_json(const TradeOffTest& test, Prefer prefer);

}  // namespace slamtune::method
