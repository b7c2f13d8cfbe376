#include "python/study_handle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <unordered_map>

#include "analysis/importance.hpp"
#include "core/input_error.hpp"
#include "method/recommendation.hpp"
#include "method/step_importance.hpp"
#include "method/study_commands.hpp"
#include "method/study_results.hpp"
#include "method/train_trial_reader.hpp"
#include "python/json_to_python.hpp"
#include "python/study_columns.hpp"
#include "target/outcome.hpp"

namespace py = pybind11;

namespace slamtune::python {
namespace {

bool is_storage_url(const std::string& text) {
  return text.starts_with("sqlite:") || text.starts_with("postgresql://") ||
         text.starts_with("postgres://");
}

std::string study_names(storage::Storage& storage) {
  std::string names;
  for (const auto& info : storage.list_studies())
    names += (names.empty() ? "'" : ", '") + info.name + "'";
  return names.empty() ? "none" : names;
}

// A cell of a parameter value.
Cell cell_of(const ParamValue& value) {
  return std::visit([](const auto& v) -> Cell { return v; }, value);
}

Cell seconds_or_missing(double unix_seconds) {
  return unix_seconds > 0 ? Cell(unix_seconds) : Cell();
}

// Metric values of a run: numbers, bools and text (nested values are left out).
Cell json_cell(const nlohmann::json& value) {
  if (value.is_boolean()) return value.get<bool>();
  if (value.is_number_integer()) return value.get<std::int64_t>();
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) return value.get<std::string>();
  return {};
}

std::vector<std::size_t> order_by(const std::vector<std::int64_t>& keys) {
  std::vector<std::size_t> order(keys.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  return order;
}

}  // namespace

std::shared_ptr<StudyHandle> StudyHandle::open(const std::string& target,
                                               const std::optional<std::string>& name,
                                               const std::optional<std::string>& storage_override) {
  auto handle = std::make_shared<StudyHandle>();
  py::gil_scoped_release release;
  std::string wanted;
  if (is_storage_url(target)) {
    if (storage_override)
      throw InputError("storage", 0,
                       fmt::format("'{}' is a storage already; give storage= with a study file "
                                   "only",
                                   target));
    handle->url_ = target;
  } else {
    studyfile::StudyFile file = studyfile::load_study_file(target);
    handle->url_ = storage_override ? *storage_override : file.storage;
    if (name && *name != file.name)
      throw InputError(target, 1,
                       fmt::format("the study file names study '{}', not '{}'; leave name= out",
                                   file.name, *name));
    wanted = file.name;
    handle->file_ = std::move(file);
  }
  handle->storage_ = storage::open_storage_read_only(handle->url_);
  if (name) wanted = *name;
  if (wanted.empty()) {
    const auto studies = handle->storage_->list_studies();
    if (studies.size() != 1)
      throw InputError(target, 0,
                       fmt::format("holds {} studies ({}); name one with name=", studies.size(),
                                   study_names(*handle->storage_)));
    wanted = studies.front().name;
  }
  const auto info = handle->storage_->find_study(wanted);
  if (!info)
    throw InputError(target, 0,
                     fmt::format("storage {} holds no study '{}' (its studies: {})",
                                 handle->storage_->url(), wanted, study_names(*handle->storage_)));
  handle->info_ = *info;
  if (!handle->file_) {
    // The pipeline records its study file; a study of ask/tell has none.
    const auto file = info->attributes.find("study_file");
    if (file != info->attributes.end() && file->is_string()) {
      const std::string path = file->get<std::string>();
      if (std::filesystem::exists(path)) {
        handle->file_ = studyfile::load_study_file(path);
      } else {
        handle->no_file_reason_ = fmt::format("its study file {} is not there any more", path);
      }
    } else {
      handle->no_file_reason_ = "it was not made from a study file";
    }
  }
  return handle;
}

py::object StudyHandle::attributes() const {
  return to_python(nlohmann::ordered_json(info_.attributes));
}

std::optional<std::string> StudyHandle::study_file() const {
  if (!file_) return std::nullopt;
  return std::filesystem::absolute(file_->path).string();
}

const studyfile::StudyFile& StudyHandle::require_study_file(const std::string& what) const {
  if (!file_)
    throw InputError(info_.name, 0,
                     fmt::format("{} needs the study's file, but {}; open it with "
                                 "slamtune.Study.open(\"STUDY.yaml\")",
                                 what, no_file_reason_));
  return *file_;
}

py::dict StudyHandle::trials_columns() {
  ColumnTable table;
  std::vector<std::int64_t> numbers;
  {
    py::gil_scoped_release release;
    method::TrainTrialReader reader;
    for (const auto& summary : storage_->step_summaries(info_.id)) {
      storage_->visit_stored_trials(info_.id, summary.step, [&](const storage::StoredTrial& row) {
        method::ReadTrainTrial read = reader.read(row);
        const std::size_t r = table.add_row();
        numbers.push_back(row.number);
        table.set("number", r, row.number);
        table.set("step", r, summary.step);
        table.set("state", r, std::string(storage::to_string(row.state)));
        table.set("value", r, row.objective ? Cell(*row.objective) : Cell());
        // The state and value first, as Optuna's columns: then the parameters.
        for (const auto& [parameter, value] : read.view.config)
          table.set("params_" + parameter, r, cell_of(value));
        table.set("key", r, std::string(row.key));
        // What an optimiser asked (train steps only: their trials carry an optimizer_id).
        if (read.view.optimizer_id >= 0) {
          table.set("optimizer_id", r, read.view.optimizer_id);
          table.set("frames_fraction", r, read.view.frames_fraction);
          table.set("repeats", r, read.view.repeats);
          if (read.view.group >= 0) table.set("group", r, std::int64_t{read.view.group});
          if (read.view.stage >= 0) table.set("stage", r, std::int64_t{read.view.stage});
          table.set("confirms", r, read.view.confirms);
        }
        // What the trial's runs came to, where the pipeline stored it with the trial.
        if (read.summary) {
          table.set("runs", r, static_cast<std::int64_t>(read.summary->runs));
          table.set("run_seconds", r, read.summary->run_seconds);
          table.set("datetime_start", r, seconds_or_missing(read.summary->started_at));
          table.set("datetime_complete", r, seconds_or_missing(read.summary->finished_at));
          table.set("failure", r,
                    read.summary->failure.empty() ? Cell() : Cell(read.summary->failure));
          for (const auto& [sequence, mean] : read.summary->sequence_means)
            table.set("mean_ate_" + sequence, r, mean ? Cell(*mean) : Cell());
        }
      });
    }
  }
  return table.to_python(order_by(numbers));
}

py::dict StudyHandle::runs_columns() {
  ColumnTable table;
  std::vector<std::int64_t> ids;
  {
    py::gil_scoped_release release;
    struct TrialOf {
      std::int64_t number;
      std::string step;
    };
    std::unordered_map<storage::TrialId, TrialOf> trials;
    for (const auto& summary : storage_->step_summaries(info_.id))
      storage_->visit_stored_trials(info_.id, summary.step, [&](const storage::StoredTrial& row) {
        trials.emplace(row.id, TrialOf{row.number, summary.step});
      });
    storage_->visit_runs(info_.id, {}, [&](storage::RunRecord&& run) {
      const std::size_t r = table.add_row();
      ids.push_back(run.id);
      table.set("run", r, run.id);
      const auto trial = trials.find(run.trial);
      table.set("trial", r, trial != trials.end() ? Cell(trial->second.number) : Cell());
      table.set("step", r, trial != trials.end() ? Cell(trial->second.step) : Cell());
      table.set("sequence", r, run.spec.sequence);
      table.set("first_frame", r, run.spec.first_frame);
      table.set("end_frame", r, run.spec.end_frame);
      table.set("seed", r, run.spec.seed);
      table.set("fidelity", r, run.spec.fidelity);
      table.set("repeat", r, run.spec.repeat);
      table.set("state", r, std::string(storage::to_string(run.state)));
      table.set("attempts", r, run.attempts);
      table.set("datetime_queued", r, seconds_or_missing(run.queued_at));
      table.set("datetime_start", r, seconds_or_missing(run.started_at));
      table.set("datetime_complete", r, seconds_or_missing(run.finished_at));
      if (!run.result) return;
      const storage::RunResultRecord& result = *run.result;
      table.set("outcome", r, std::string(target::to_string(result.outcome)));
      table.set("cause", r, result.cause.empty() ? Cell() : Cell(result.cause));
      table.set("ate_rmse", r, result.ate_rmse() ? Cell(*result.ate_rmse()) : Cell());
      table.set("wall_seconds", r, result.wall_seconds);
      table.set("cpu_seconds", r, result.cpu_seconds);
      table.set("peak_rss_kb", r, result.peak_rss_kb);
      if (result.exit_code) table.set("exit_code", r, std::int64_t{*result.exit_code});
      if (result.signal) table.set("signal", r, std::int64_t{*result.signal});
      table.set("trajectory", r, result.trajectory.empty() ? Cell() : Cell(result.trajectory));
      for (const auto& [key, value] : result.metrics.items())
        if (key != "ate_rmse") table.set("metrics_" + key, r, json_cell(value));
    });
  }
  return table.to_python(order_by(ids));
}

py::list StudyHandle::steps() {
  std::vector<storage::StepSummary> summaries;
  {
    py::gil_scoped_release release;
    summaries = storage_->step_summaries(info_.id);
  }
  py::list out;
  for (const auto& s : summaries) {
    py::dict d;
    d["step"] = s.step;
    d["trials"] = s.trials;
    d["queued"] = s.queued;
    d["running"] = s.running;
    d["finished"] = s.finished;
    d["failed"] = s.failed;
    d["best_value"] = s.best_objective ? py::object(py::float_(*s.best_objective)) : py::none();
    d["first_started_at"] = s.first_started_at;
    d["last_finished_at"] = s.last_finished_at;
    out.append(d);
  }
  return out;
}

py::object StudyHandle::recommendation() {
  const studyfile::StudyFile& file = require_study_file("recommendation()");
  nlohmann::ordered_json json;
  {
    py::gil_scoped_release release;
    const auto results = method::load_study_results(file, url_);
    json = method::recommendation_json(method::recommend(file, results));
  }
  return to_python(json);
}

py::object StudyHandle::importance(const std::string& step) {
  const studyfile::StudyFile& file = require_study_file("importance()");
  nlohmann::ordered_json json;
  {
    py::gil_scoped_release release;
    const auto results = method::load_study_results(file, url_);
    const auto importance = method::study_importance(file, results, step);
    json = analysis::to_json(importance);
    json["against_spearman"] =
        analysis::importance_verdicts(importance, method::sensitivity_influences(results));
  }
  return to_python(json);
}

}  // namespace slamtune::python
