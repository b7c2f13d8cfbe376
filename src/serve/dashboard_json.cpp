#include "serve/dashboard_json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <variant>

#include "core/input_error.hpp"
#include "exec/worker_processes.hpp"
#include "method/recommendation.hpp"
#include "method/study_results.hpp"
#include "serve/html_views.hpp"
#include "serve/run_files.hpp"

namespace slamtune::serve {
namespace {

Json optional_number(const std::optional<double>& value) {
  return value ? Json(*value) : Json(nullptr);
}

// A relative path for a URL: each segment percent-encoded, the slashes kept.
std::string url_path(const std::string& relative) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const auto slash = relative.find('/', at);
    out += url_encode(relative.substr(at, slash == std::string::npos ? slash : slash - at));
    if (slash == std::string::npos) return out;
    out += '/';
    at = slash + 1;
  }
}

Json config_json(const Config& config) {
  return Json::parse(to_json(config).dump());
}

}  // namespace

double now_unix() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Json step_json(const StepProgress& progress, double now) {
  const auto& step = progress.summary;
  const std::int64_t stored = step.queued + step.running + step.finished;
  const std::int64_t runs = std::max(stored, progress.planned_runs.value_or(0));
  const std::int64_t left = runs - step.finished;
  Json eta = nullptr;
  if (left == 0 && runs > 0) {
    eta = 0.0;
  } else if (step.finished > 0 && step.first_started_at > 0.0) {
    // The rate so far, measured up to now: a stalled step's ETA grows instead of freezing.
    const double elapsed = std::max(now, step.last_finished_at) - step.first_started_at;
    if (elapsed > 0.0) {
      eta = static_cast<double>(left) * elapsed / static_cast<double>(step.finished);
    }
  }
  return Json{
      {"step", step.step},
      {"trials", step.trials},
      {"runs", stored},
      {"planned_runs", progress.planned_runs ? Json(*progress.planned_runs) : Json(nullptr)},
      {"queued", step.queued},
      {"running", step.running},
      {"finished", step.finished},
      {"failed", step.failed},
      {"progress", runs > 0 ? static_cast<double>(step.finished) / static_cast<double>(runs) : 0.0},
      {"eta_seconds", eta},
      {"best_objective", optional_number(step.best_objective)},
      {"first_started_at", step.first_started_at},
      {"last_finished_at", step.last_finished_at},
      {"last_activity_at", step.last_activity_at}};
}

namespace {

std::optional<std::int64_t> planned_runs(const studyfile::StepSpec& spec) {
  if (const auto* baseline = std::get_if<studyfile::BaselineStep>(&spec)) {
    return static_cast<std::int64_t>(baseline->sequences.size() * baseline->repeats);
  }
  if (const auto* train = std::get_if<studyfile::TrainStep>(&spec)) {
    if (train->budget.runs) return static_cast<std::int64_t>(*train->budget.runs);
  }
  return std::nullopt;  // the others run as many as their results ask for
}

}  // namespace

std::vector<StepProgress> ordered_steps(storage::Storage& storage, const storage::StudyInfo& info,
                                        const studyfile::StudyFile* file) {
  auto stored = storage.step_summaries(info.id);
  std::vector<StepProgress> steps;
  if (!file) {
    for (auto& s : stored) steps.push_back({std::move(s), std::nullopt});
    return steps;
  }
  std::set<std::string> named;
  for (const auto& spec : file->steps) {
    const auto name = studyfile::step_name(spec);
    named.insert(name);
    const auto it =
        std::find_if(stored.begin(), stored.end(), [&](const auto& s) { return s.step == name; });
    storage::StepSummary summary;
    summary.step = name;
    if (it != stored.end()) summary = *it;
    steps.push_back({std::move(summary), planned_runs(spec)});
  }
  for (const auto& s : stored) {
    if (!named.contains(s.step)) steps.push_back({s, std::nullopt});
  }
  return steps;
}

// The study's answer as `slamtune recommend` gives it: the training's best objective is not
// one (a study whose candidates all lose says "keep the default" whatever training found).
std::string study_answer(storage::Storage& storage, const studyfile::StudyFile* file) {
  if (!file) return "unknown (the study file is not readable here)";
  const bool validates = std::any_of(file->steps.begin(), file->steps.end(), [](const auto& s) {
    return std::holds_alternative<studyfile::ValidateStep>(s);
  });
  if (!validates) return "none (the study has no validate step)";
  try {
    const auto rec = method::recommend(*file, method::collect_results(*file, storage));
    if (!rec.use_config) return "keep the default";
    return fmt::format("use {}#{}", rec.candidate->from, rec.candidate->optimizer_id);
  } catch (const InputError&) {
    return "not yet (validation has not run)";
  }
}

Json study_summary_json(storage::Storage& storage, const storage::StudyInfo& info,
                        const studyfile::StudyFile* file, double now) {
  Json steps = Json::array();
  std::int64_t queued = 0, running = 0, finished = 0, failed = 0, trials = 0;
  std::optional<double> best;
  double last = info.created_at;
  for (const auto& progress : ordered_steps(storage, info, file)) {
    const auto& step = progress.summary;
    steps.push_back(step_json(progress, now));
    queued += step.queued;
    running += step.running;
    finished += step.finished;
    failed += step.failed;
    trials += step.trials;
    last = std::max(last, step.last_activity_at);
    // The study's best is the training's: a baseline or test objective is not a tuned result,
    // but a study without a train step shows its best trial all the same.
    if (step.best_objective && (!best || *step.best_objective < *best)) best = step.best_objective;
  }
  const auto file_attribute = info.attributes.find("study_file");
  return Json{
      {"name", info.name},
      {"answer", study_answer(storage, file)},
      {"id", info.id},
      {"created_at", info.created_at},
      {"study_file", file_attribute != info.attributes.end() && file_attribute->is_string()
                         ? Json(file_attribute->get<std::string>())
                         : Json(nullptr)},
      {"trials", trials},
      {"runs",
       {{"queued", queued}, {"running", running}, {"finished", finished}, {"failed", failed}}},
      {"best_objective", optional_number(best)},
      {"last_activity_at", last},
      {"steps", std::move(steps)}};
}

Json study_detail_json(storage::Storage& storage, const storage::StudyInfo& info,
                       const studyfile::StudyFile* file, double now) {
  Json out = study_summary_json(storage, info, file, now);
  const auto counts = storage.counts(info.id);
  Json outcomes = Json::object();
  for (const auto& [outcome, n] : counts.finished_by_outcome) {
    outcomes[std::string(target::to_string(outcome))] = n;
  }
  out["outcomes"] = std::move(outcomes);
  Json causes = Json::array();
  for (const auto& c : storage.failure_causes(info.id, std::nullopt, 20)) {
    causes.push_back(Json{{"outcome", target::to_string(c.outcome)},
                          {"cause", c.cause},
                          {"runs", c.runs},
                          {"last_finished_at", c.last_finished_at}});
  }
  out["failure_causes"] = std::move(causes);
  Json workers = Json::array();
  // One entry per process: a local run registers once per batch (exec/worker_processes).
  for (const auto& process : exec::worker_processes(storage.list_workers(info.id, 200))) {
    const auto& w = process.row;
    if (workers.size() == 20) break;
    workers.push_back(Json{{"id", w.worker.id},
                           {"host", w.worker.host},
                           {"pid", w.worker.pid},
                           {"job", w.worker.job_id},
                           {"started_at", w.worker.started_at},
                           {"heartbeat_at", w.worker.heartbeat_at},
                           {"stopped_at", optional_number(w.stopped_at)},
                           {"lost", w.lost()},
                           {"running", w.running},
                           {"finished", w.finished},
                           {"batches", process.registrations}});
  }
  out["workers"] = std::move(workers);
  return out;
}

Json trial_row_json(const storage::TrialRow& row) {
  const auto& t = row.trial;
  return Json{{"number", t.number},
              {"id", t.id},
              {"step", t.step},
              {"key", t.key},
              {"state", storage::to_string(t.state)},
              {"objective", optional_number(t.objective)},
              {"config", config_json(t.config)},
              {"runs", row.runs},
              {"queued", row.queued},
              {"running", row.running},
              {"finished", row.finished},
              {"failed", row.failed},
              {"last_finished_at", row.last_finished_at}};
}

Json trials_json(storage::Storage& storage, const storage::StudyInfo& info,
                 const storage::TrialQuery& query) {
  const auto page = storage.trial_page(info.id, query);
  Json rows = Json::array();
  for (const auto& row : page.rows) rows.push_back(trial_row_json(row));
  return Json{{"study", info.name},
              {"total", page.total},
              {"offset", query.offset},
              {"limit", query.limit},
              {"step", query.step ? Json(*query.step) : Json(nullptr)},
              {"state", query.state ? Json(storage::to_string(*query.state)) : Json(nullptr)},
              {"q", query.config_contains},
              {"sort", storage::to_string(query.sort)},
              {"order", query.descending ? "desc" : "asc"},
              {"rows", std::move(rows)}};
}

Json run_json(const storage::RunRecord& run) {
  Json out{{"id", run.id},
           {"trial_id", run.trial},
           {"sequence", run.spec.sequence},
           {"sequence_path", run.spec.sequence_path},
           {"first_frame", run.spec.first_frame},
           {"end_frame", run.spec.end_frame},
           {"seed", run.spec.seed},
           {"fidelity", run.spec.fidelity},
           {"repeat", run.spec.repeat},
           {"state", storage::to_string(run.state)},
           {"attempts", run.attempts},
           {"worker", run.worker ? Json(*run.worker) : Json(nullptr)},
           {"queued_at", run.queued_at},
           {"started_at", run.started_at},
           {"finished_at", run.finished_at},
           {"result", nullptr},
           {"files", Json::array()}};
  if (run.result) {
    const auto& r = *run.result;
    out["result"] = Json{{"outcome", target::to_string(r.outcome)},
                         {"cause", r.cause},
                         {"exit_code", r.exit_code ? Json(*r.exit_code) : Json(nullptr)},
                         {"signal", r.signal ? Json(*r.signal) : Json(nullptr)},
                         {"ate_rmse", optional_number(r.ate_rmse())},
                         {"metrics", Json::parse(r.metrics.dump())},
                         {"wall_seconds", r.wall_seconds},
                         {"cpu_seconds", r.cpu_seconds},
                         {"peak_rss_kb", r.peak_rss_kb},
                         {"workdir", r.workdir},
                         {"stdout_log", r.stdout_log},
                         {"stderr_log", r.stderr_log},
                         {"trajectory", r.trajectory},
                         {"stderr_tail", r.stderr_tail}};
    for (const auto& file : run_files(run)) {
      out["files"].push_back(
          Json{{"role", file.role},
               {"path", file.relative},
               {"url", "/runs/" + std::to_string(run.id) + "/files/" + url_path(file.relative)}});
    }
  }
  return out;
}

Json trial_json(storage::Storage& storage, const storage::TrialRecord& trial) {
  storage::RunFilter filter;
  filter.trial = trial.id;
  Json runs = Json::array();
  for (const auto& run : storage.list_runs(trial.study, filter)) runs.push_back(run_json(run));
  return Json{{"number", trial.number},
              {"id", trial.id},
              {"step", trial.step},
              {"key", trial.key},
              {"state", storage::to_string(trial.state)},
              {"objective", optional_number(trial.objective)},
              {"config", config_json(trial.config)},
              {"attributes", Json::parse(trial.attributes.dump())},
              {"runs", std::move(runs)}};
}

}  // namespace slamtune::serve
