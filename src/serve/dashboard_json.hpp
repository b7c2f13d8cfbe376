#pragma once
// The dashboard's data, as the JSON of /api/ (docs/usage/serve.md): every HTML page is drawn
// from the same objects, so a page never shows what the API would not say.

#include <nlohmann/json.hpp>

#include "storage/storage.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::serve {

using Json = nlohmann::ordered_json;

// A step as the pages show it: its stored counts and, when the study file tells, how many runs
// it plans (baseline: sequences x repeats; train: its budget of runs).
struct StepProgress {
  storage::StepSummary summary;
  std::optional<std::int64_t> planned_runs;
};

// A step's counts with progress (finished / the larger of planned and stored runs) and an ETA
// in seconds from its rate so far (finished runs over the time since its first start) for the
// runs left; null while it cannot be told.
Json step_json(const StepProgress& step, double now);

// Steps of the study in pipeline order: those of the study file (if known) first, with zeros
// until they have trials, then any other step storage holds.
std::vector<StepProgress> ordered_steps(storage::Storage& storage, const storage::StudyInfo& info,
                                        const studyfile::StudyFile* file);

// {name, id, created_at, study_file, steps: [...], runs: {queued, running, finished, failed},
//  trials, best_objective, last_activity_at}
Json study_summary_json(storage::Storage& storage, const storage::StudyInfo& info,
                        const studyfile::StudyFile* file, double now);

// The summary plus outcome counts, failure causes (top 20) and workers (latest 20).
Json study_detail_json(storage::Storage& storage, const storage::StudyInfo& info,
                       const studyfile::StudyFile* file, double now);

// {total, offset, limit, sort, order, rows: [{number, step, key, state, objective, config, runs,
//  queued, running, finished, failed, last_finished_at}]}
Json trial_row_json(const storage::TrialRow& row);
Json trials_json(storage::Storage& storage, const storage::StudyInfo& info,
                 const storage::TrialQuery& query);

// One run, every stored field, and the files that may be fetched (run_files).
Json run_json(const storage::RunRecord& run);
// A trial with its config and its runs.
Json trial_json(storage::Storage& storage, const storage::TrialRecord& trial);

double now_unix();

}  // namespace slamtune::serve
