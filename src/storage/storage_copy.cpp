#include "storage/storage_copy.hpp"

#include <fmt/format.h>

#include <map>

#include "core/input_error.hpp"

namespace slamtune::storage {

std::vector<StudyInfo> studies_to_copy(Storage& from, const std::optional<std::string>& name) {
  std::vector<StudyInfo> studies;
  if (name) {
    const auto found = from.find_study(*name);
    if (!found) {
      throw InputError(from.url(), 0, fmt::format("holds no study '{}' (it has: {})", *name, [&] {
                         std::string names;
                         for (const auto& s : from.list_studies())
                           names += (names.empty() ? "" : ", ") + s.name;
                         return names.empty() ? std::string("none") : names;
                       }()));
    }
    studies.push_back(*found);
  } else {
    studies = from.list_studies();
  }
  return studies;
}

CopyReport copy_studies(Storage& from, Storage& to, const std::optional<std::string>& name) {
  const std::vector<StudyInfo> studies = studies_to_copy(from, name);
  // Every check before the first write: a half-copied set of studies helps nobody.
  for (const auto& study : studies) {
    if (const auto existing = to.find_study(study.name);
        existing && to.counts(existing->id).trials) {
      throw InputError(to.url(), 0,
                       fmt::format("already holds study '{}' with {} trials; copy into another "
                                   "database or rename the study",
                                   study.name, to.counts(existing->id).trials));
    }
  }
  CopyReport report;
  for (const auto& study : studies) {
    const StudyInfo copy = to.open_study(study.name, study.attributes);
    for (const auto& [key, value] : from.study_values(study.id))
      to.set_study_value(copy.id, key, value);
    std::map<TrialId, TrialId> trial_ids;
    for (const auto& trial : from.list_trials(study.id)) {
      const auto added =
          to.add_trial(copy.id, TrialSpec{trial.step, trial.config, trial.key, trial.attributes});
      to.set_trial_state(added.id, trial.state, trial.objective);
      trial_ids[trial.id] = added.id;
      ++report.trials;
    }
    for (const auto& run : from.list_runs(study.id)) {
      to.import_run(trial_ids.at(run.trial), run);
      ++report.runs;
      if (run.state != RunState::finished && run.state != RunState::queued) ++report.requeued;
    }
    report.studies.push_back(study.name);
  }
  return report;
}

}  // namespace slamtune::storage
