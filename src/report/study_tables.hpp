#pragma once
// A study's results as tables, one per step (and its detail), shared by every export format
// and the HTML report: baseline, baseline_runs, sensitivity, sensitivity_points,
// train_<name>, importance_<name> (fANOVA main and pairwise effects of a train step with
// enough trials), selection, <validate> (the race), <test>_rates, <test>_error_reduction,
// <test>_runs.

#include <vector>

#include "method/step_importance.hpp"
#include "method/study_results.hpp"
#include "report/table.hpp"

namespace slamtune::report {

std::vector<Table> study_tables(const method::StudyResults& results);

Table baseline_table(const method::BaselineResult& baseline);
Table baseline_runs_table(const method::BaselineResult& baseline);
Table sensitivity_table(const method::SensitivityResult& sensitivity);
Table sensitivity_points_table(const method::SensitivityResult& sensitivity);
// Every trial in the optimiser's order. Its rows are made on demand (a step can hold a million
// trials), from `train`, which must outlive the table.
Table train_table(const method::TrainResult& train);
// The `count` best trials, lowest objective first (then those without one, in order).
Table best_trials_table(const method::TrainResult& train, std::size_t count);
Table incumbents_table(const method::TrainResult& train);
// Every main effect, then every pair, largest ATE share first: fraction of the variance (mean
// and std over trees) of log ATE and of the failures; empty cells where nothing was decomposed.
Table importance_table(const analysis::StepImportance& importance);
Table selection_table(const std::vector<method::SelectedConfig>& selection);
Table validation_table(const method::ValidationResult& validation);
Table ablation_table(const method::AblationResult& ablation);
Table rates_table(const method::TestResult& test);
Table error_reduction_table(const method::TestResult& test);
Table test_runs_table(const method::TestResult& test);

}  // namespace slamtune::report
