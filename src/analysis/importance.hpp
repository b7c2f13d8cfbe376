#pragma once
// Which parameters, and which pairs of parameters, explain what a table of trials did (a train
// step's, filled by method/step_importance.hpp): fANOVA (analysis/forest_anova.hpp) on
// random-forest surrogates (analysis/regression_forest.hpp) of the finished full-fidelity trials,
// each config mapped onto the unit cube by the space the step tuned (numeric values by
// Parameter::to_unit, on the log scale when log-scaled; a category or bool k of n at the centre of
// the k-th of n equal cells, so each value has the same measure). Spearman's rho (the sensitivity
// step) moves one parameter with the others at default; fANOVA averages over the whole space the
// optimiser searched, so a parameter can matter only through another one, or not at all where the
// optimiser looked.
//
// Failures are failures, never a number: the ATE forest is fitted on the successful trials
// only (log of the objective: a config changes an ATE by a factor, and one diverging run must
// not own the variance), and a second forest decomposes the failure indicator (1 for a failed
// trial, 0 for a successful one) over every trial, so "which parameters make it crash" has
// its own importances.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/forest_anova.hpp"
#include "analysis/regression_forest.hpp"
#include "analysis/sensitivity_analysis.hpp"
#include "analysis/trial_table.hpp"

namespace slamtune::analysis {

struct ImportanceOptions {
  std::size_t min_trials = 10;  // fewer points say nothing a forest could split on
  // A forest is fitted on at most this many trials, a random subset of a larger step (seeded by
  // forest.seed): fitting grows faster than linearly (bench/importance_speed: 0.57 s for 8,871
  // trials), and a step of a million trials would take minutes for fractions that a 20,000-point
  // sample of the same space already fixes to about a hundredth.
  std::size_t max_points = 20'000;
  // The same default seed everywhere, so the verb, the report and the exports agree.
  ForestOptions forest;
};

// One main effect (`with` empty) or one pairwise interaction, as a fraction of the variance.
struct EffectShare {
  std::string parameter;
  std::string with;
  FractionSpread fraction;
  bool is_pair() const { return !with.empty(); }
  std::string label() const;  // "a" or "a x b"
};

struct VarianceShares {
  std::string response;     // what was decomposed, in words
  std::size_t points = 0;   // trials the forest was fitted on (at most max_points of them)
  std::size_t trees = 0;    // trees with a variance (their fractions are averaged)
  std::string unavailable;  // why nothing was decomposed; empty when it was
  // In the step's parameter order and pair_index order (empty when not decomposed);
  // largest_first() ranks them.
  std::vector<EffectShare> main_effects;
  std::vector<EffectShare> interactions;

  bool decomposed() const { return unavailable.empty(); }
  // Main effects and pairs together; the rest is higher-order interactions and noise.
  double explained() const;
  const EffectShare* main_effect(const std::string& parameter) const;
  // The largest pair that `parameter` is part of, or nullptr.
  const EffectShare* strongest_interaction(const std::string& parameter) const;
  // Sum of the main effect and every pair `parameter` is part of.
  double share_with_interactions(const std::string& parameter) const;
};

std::vector<const EffectShare*> largest_first(const std::vector<EffectShare>& effects);

struct StepImportance {
  std::string step;
  std::string optimizer;
  std::vector<std::string> parameters;
  std::size_t trials = 0;    // finished full-fidelity trials with every parameter
  std::size_t failed = 0;    // of those, failed
  std::size_t left_out = 0;  // finished trials at a lower fidelity, or without every parameter
  // false: a step stored before its space was recorded; bounds and categories were taken from
  // the trials' own values (linear, no log scale).
  bool recorded_space = true;
  bool log_objective = true;  // false when an objective was <= 0 (decomposed as it is)
  VarianceShares ate;
  VarianceShares failure;
};

// From the table alone; a share that cannot be decomposed (too few trials, no failure) says
// why in `unavailable`.
StepImportance trial_importance(const TrialTable& trials, const ImportanceOptions& options = {});

// Where Spearman's one-at-a-time test and fANOVA disagree, one sentence per parameter: no
// significant rho but a large main effect or interaction ("matters through an interaction with
// X"), a significant rho but almost no share of the variance, no failure in the sweep but a
// large share of the failures. Empty without influences or an ATE decomposition.
inline constexpr double kLargeShare = 0.10;
inline constexpr double kSmallShare = 0.02;
// `influences`: the sensitivity step's, empty when the study has none.
std::vector<std::string> importance_verdicts(const StepImportance& importance,
                                             const std::vector<ParameterInfluence>& influences);

// A text table: main effects and the pairs of at least `min_pair_share` (the rest counted),
// fraction of the variance with its std over trees, for ATE and for failures.
std::vector<std::string> importance_lines(const StepImportance& importance,
                                          double min_pair_share = 0.01);
// {"step", "optimizer", "parameters", "trials", "failed", "left_out", "space", "ate": {...},
//  "failure": {...}}; each share {"response", "points", "trees", "explained", "unavailable",
//  "main_effects": [{"parameter", "mean", "std"}], "interactions": [{"parameters": [a, b],
//  "mean", "std"}]}, every effect listed, largest first.
nlohmann::ordered_json to_json(const StepImportance& importance);

}  // namespace slamtune::analysis
