#pragma once
// A study's results as tables, one per step (and its detail), shared by every export format
// and the HTML report: baseline, baseline_runs, sensitivity, sensitivity_points,
// train_<name>, selection, <validate> (the race), <test>_rates, <test>_error_reduction,
// <test>_runs.

#include <vector>

#include "method/study_results.hpp"
#include "report/table.hpp"

namespace slamtune::report {

std::vector<Table> study_tables(const method::StudyResults& results);

Table baseline_table(const method::BaselineResult& baseline);
Table baseline_runs_table(const method::BaselineResult& baseline);
Table sensitivity_table(const method::SensitivityResult& sensitivity);
Table sensitivity_points_table(const method::SensitivityResult& sensitivity);
Table train_table(const method::TrainResult& train);
Table incumbents_table(const method::TrainResult& train);
Table selection_table(const std::vector<method::SelectedConfig>& selection);
Table validation_table(const method::ValidationResult& validation);
Table rates_table(const method::TestResult& test);
Table error_reduction_table(const method::TestResult& test);
Table test_runs_table(const method::TestResult& test);

}  // namespace slamtune::report
