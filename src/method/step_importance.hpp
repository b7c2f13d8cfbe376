#pragma once
// A stored train step's importance: its trials as the analysis layer's table of trials
// (analysis/trial_table.hpp), decomposed by analysis/importance.hpp, and the study file's
// train step found by name for `slamtune importance`, the report and the exports.

#include <string>
#include <vector>

#include "analysis/importance.hpp"
#include "analysis/trial_table.hpp"
#include "method/study_results.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::method {

// Rows point into `train`, which must outlive the table.
analysis::TrialTable trial_table(const TrainResult& train);

// From the step's trials alone; a share that cannot be decomposed (too few trials, no failure)
// says why in `unavailable`.
analysis::StepImportance train_step_importance(const TrainResult& train,
                                               const analysis::ImportanceOptions& options = {});

// The train step named `step` (the first train step when empty). InputError naming the study
// file when there is no such step or when it has fewer than options.min_trials finished
// full-fidelity trials; the message says what to run.
analysis::StepImportance study_importance(const studyfile::StudyFile& file,
                                          const StudyResults& results, const std::string& step,
                                          const analysis::ImportanceOptions& options = {});

// The sensitivity step's influences, empty when the study has none (for importance_verdicts).
const std::vector<analysis::ParameterInfluence>& sensitivity_influences(
    const StudyResults& results);

}  // namespace slamtune::method
