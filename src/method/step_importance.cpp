#include "method/step_importance.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <variant>

#include "core/input_error.hpp"

namespace slamtune::method {

analysis::TrialTable trial_table(const TrainResult& train) {
  analysis::TrialTable table;
  table.step = train.name;
  table.optimizer = train.optimizer;
  table.space = train.space ? &*train.space : nullptr;
  table.rows.reserve(train.trials.size());
  for (const auto& trial : train.trials) {
    table.rows.push_back({&trial.config, trial.objective, trial.finished, trial.full_fidelity()});
  }
  return table;
}

analysis::StepImportance train_step_importance(const TrainResult& train,
                                               const analysis::ImportanceOptions& options) {
  return analysis::trial_importance(trial_table(train), options);
}

const std::vector<analysis::ParameterInfluence>& sensitivity_influences(
    const StudyResults& results) {
  static const std::vector<analysis::ParameterInfluence> none;
  return results.sensitivity ? results.sensitivity->influences : none;
}

analysis::StepImportance study_importance(const studyfile::StudyFile& file,
                                          const StudyResults& results, const std::string& step,
                                          const analysis::ImportanceOptions& options) {
  std::vector<const studyfile::TrainStep*> steps;
  for (const auto& s : file.steps) {
    if (const auto* t = std::get_if<studyfile::TrainStep>(&s)) steps.push_back(t);
  }
  if (steps.empty()) {
    throw InputError(file.path.string(), 0,
                     "the study has no train step: importance decomposes a train step's trials");
  }
  const std::string wanted = step.empty() ? steps.front()->name : step;
  const auto named = std::find_if(steps.begin(), steps.end(),
                                  [&](const studyfile::TrainStep* t) { return t->name == wanted; });
  const auto train = std::find_if(results.trains.begin(), results.trains.end(),
                                  [&](const TrainResult& t) { return t.name == wanted; });
  if (named == steps.end()) {
    std::vector<std::string> names;
    for (const auto* t : steps) names.push_back(t->name);
    throw InputError("--step", 0,
                     fmt::format("'{}' is not a train step of {}; its train steps: {}", wanted,
                                 file.path.string(), fmt::join(names, ", ")));
  }
  // A study that has not started holds no train result at all: no trial either.
  analysis::StepImportance importance;
  if (train != results.trains.end()) importance = train_step_importance(*train, options);
  if (importance.trials < options.min_trials) {
    throw InputError(
        file.path.string(), (*named)->line,
        fmt::format("train step '{}' has {} finished full-fidelity trials{}; importance needs at "
                    "least {}: run the step further (`slamtune study run {} --resume`, with a "
                    "larger budget if it stopped at its budget)",
                    wanted, importance.trials,
                    importance.left_out
                        ? fmt::format(" ({} more at a lower fidelity or outside the space)",
                                      importance.left_out)
                        : "",
                    options.min_trials, file.path.string()));
  }
  return importance;
}

}  // namespace slamtune::method
