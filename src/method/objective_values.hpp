#pragma once
// The values of a multi-objective study's metrics (studyfile/study_objectives.hpp) from what a
// run or a training trial recorded (issue 34).

#include <optional>
#include <string>
#include <vector>

#include "method/trial_run_summary.hpp"
#include "storage/storage.hpp"
#include "studyfile/study_objectives.hpp"

namespace slamtune::method {

using studyfile::ObjectiveMetric;
using studyfile::ObjectiveSpec;
using studyfile::Prefer;
using studyfile::StudyObjectives;

// One finished run's value of a metric: its ATE (nullopt when it failed), its CPU or wall
// seconds over the frames it was given, its peak resident memory in MiB; nullopt for a run
// without frames and for failure_rate (a rate over runs, not a run's value).
std::optional<double> run_metric(ObjectiveMetric metric, const storage::RunSpec& spec,
                                 const storage::RunResultRecord& result);

// What a training trial tells a multi-objective optimiser: each objective's value, minimised
// (`better: higher` negated), in the file's order, and the constraints' violation
// (constraint_violation in method/non_dominated_selection.hpp). `accuracy` is the trial's
// training objective (its ATE, or its ATE over the default's on several sequences); the others
// come from its runs. A trial is only told this when none of its runs failed, so its failure
// rate is 0. nullopt, with `missing` set, when a value is unknown (runs without frames).
struct TrialObjectives {
  std::vector<double> values;
  double violation = 0.0;
};
std::optional<TrialObjectives> trial_objectives(const StudyObjectives& objectives, double accuracy,
                                                const TrialRunSummary& summary,
                                                std::string& missing);

}  // namespace slamtune::method
