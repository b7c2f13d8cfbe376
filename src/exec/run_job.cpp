#include "exec/run_job.hpp"

#include <unistd.h>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"
#include "core/random.hpp"
#include "dataset/stereo_sequence.hpp"
#include "target/startable_program.hpp"
#include "traj/alignment.hpp"

namespace slamtune::exec {
namespace {

ParamValue infer_value(const std::string& text) {
  if (const auto i = parse_int64(text)) return *i;
  if (const auto d = parse_finite_double(text)) return *d;
  if (text == "true") return true;
  if (text == "false") return false;
  return text;
}

std::filesystem::path default_work_root(const std::string& storage, const std::string& study) {
  constexpr std::string_view scheme = "sqlite:";
  if (storage.starts_with(scheme) && storage != "sqlite::memory:")
    return std::filesystem::path(storage.substr(scheme.size()) + ".runs") / study;
  return std::filesystem::temp_directory_path() / ("slamtune-run-" + std::to_string(::getpid()));
}

}  // namespace

std::pair<std::string, ParamValue> parse_assignment(const std::string& text,
                                                    const std::optional<ParameterListing>& listing,
                                                    const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(option, 0, "'" + text + "' is not name=value");
  const std::string name = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  const ParameterInfo* info = listing ? listing->find(name) : nullptr;
  if (listing && !info) throw InputError(option, 0, "the target has no parameter '" + name + "'");
  if (!info) return {name, infer_value(value)};
  // A value the target does not accept would only fail every run (stored as crashed, the
  // reason in a log); the listing's bounds refuse it here, as a study's space: entries are.
  const auto within_range = [&](double number) {
    if ((info->min && number < *info->min) || (info->max && number > *info->max))
      throw InputError(option, 0,
                       fmt::format("{}={} is outside the range the target accepts, [{}, {}]", name,
                                   value, info->min ? fmt::format("{}", *info->min) : "-inf",
                                   info->max ? fmt::format("{}", *info->max) : "inf"));
  };
  switch (info->type) {
    case ParamType::kInt:
      if (const auto i = parse_int64(value)) {
        within_range(static_cast<double>(*i));
        return {name, *i};
      }
      throw InputError(option, 0, "'" + name + "' is an integer parameter; got '" + value + "'");
    case ParamType::kFloat:
      if (const auto d = parse_finite_double(value)) {
        within_range(*d);
        return {name, *d};
      }
      throw InputError(option, 0, "'" + name + "' is a number parameter; got '" + value + "'");
    case ParamType::kBool:
      if (value == "true" || value == "1") return {name, true};
      if (value == "false" || value == "0") return {name, false};
      throw InputError(option, 0, "'" + name + "' is true or false; got '" + value + "'");
    case ParamType::kCategorical:
      if (!info->choices.empty() &&
          std::find(info->choices.begin(), info->choices.end(), value) == info->choices.end())
        throw InputError(option, 0, "'" + value + "' is not one of the choices of '" + name + "'");
      return {name, value};
  }
  return {name, infer_value(value)};
}

RunJobResult run_job(const RunJobOptions& options) {
  if (options.repeats < 1) throw InputError("--repeats", 0, "must be at least 1");
  target::TargetSpec spec = target::load_target_spec(options.target_file);
  target::require_startable_program(spec, spec.source.string(), spec.executable_line);
  if (!spec.parameters && spec.kind == target::TargetKind::stvo && !options.assignments.empty()) {
    // stvo lists its own parameters: asked once, so that --set is checked before any run.
    spec.parameters = target::import_parameter_listing(
        spec.executable, {"--print-params", "--json"}, spec.source.string());
  }
  const auto target = target::make_target(spec);
  Config config;
  for (const auto& assignment : options.assignments) {
    auto [name, value] = parse_assignment(assignment, spec.parameters);
    config[name] = value;
  }
  const dataset::StereoSequence opened = dataset::open_stereo_sequence(
      options.sequence, dataset::parse_frame_range(options.frames, "--frames"),
      options.sequence_options);
  if (opened.layout != dataset::SequenceLayout::asl &&
      options.sequence_options.rectify_alpha != 0.0)
    throw InputError("--rectify-alpha", 0,
                     "applies to ASL (EuRoC/TUM-VI) sequences only, and " + opened.path.string() +
                         " is a " + dataset::to_string(opened.layout) + " sequence");
  if (options.sequence_options.rectify_alpha != 0.0 && !target::passes_rectify_alpha(spec))
    throw InputError("--rectify-alpha", 0,
                     "cannot reach the target: its command passes no {rectify_alpha}");

  RunJobResult result;
  result.sequence = target::sequence_ref(opened);
  result.sequence.ground_truth_association = options.ground_truth_association;
  result.target_kind = std::string(target::to_string(spec.kind));
  target::ScoreOptions score;
  score.alignment = traj::parse_alignment(options.alignment, "--align");

  auto storage = storage::open_storage(options.storage);
  result.study = storage->open_study(options.study, {{"kind", "run"}});
  result.trial = storage->add_trial(result.study.id, storage::TrialSpec{"run", config, "", {}});
  std::vector<storage::RunSpec> specs;
  for (std::int64_t i = 0; i < options.repeats; ++i)
    specs.push_back(
        storage::RunSpec{result.sequence.name, std::filesystem::absolute(opened.path).string(),
                         static_cast<std::int64_t>(result.sequence.first_frame),
                         static_cast<std::int64_t>(result.sequence.end_frame),
                         derive_seed(options.seed, static_cast<std::uint64_t>(i)), 1.0, i});
  if (!options.resume) {
    const auto existing =
        storage->list_runs(result.study.id, storage::RunFilter{result.trial.id, {}, {}});
    if (!existing.empty())
      throw InputError("--storage", 0,
                       "study '" + options.study + "' in " + storage->url() + " already has " +
                           std::to_string(existing.size()) +
                           " runs of this config; add --resume to continue them or choose "
                           "another --study name");
  }
  const auto ids = storage->enqueue_runs(result.trial.id, specs);

  ExecutorOptions executor_options;
  executor_options.jobs = options.jobs;
  executor_options.work_root = options.work_root.empty()
                                   ? default_work_root(options.storage, options.study)
                                   : options.work_root;
  executor_options.progress = options.progress;
  executor_options.score = score;
  executor_options.step = "run";
  result.work_root = executor_options.work_root;
  Executor executor(*storage, executor_options);
  const target::SequenceRef sequence = result.sequence;
  result.report = executor.drain(
      result.study.id, [&](const storage::RunRecord& run, const storage::TrialRecord& trial) {
        RunContext context;
        context.target = target.get();
        context.config = trial.config;
        context.sequence = sequence;
        if (run.spec.sequence_path != std::filesystem::absolute(opened.path).string() ||
            run.spec.first_frame != static_cast<std::int64_t>(sequence.first_frame) ||
            run.spec.end_frame != static_cast<std::int64_t>(sequence.end_frame)) {
          // A run of another sequence queued in the same study: open its own, as this job's.
          const auto other = dataset::open_stereo_sequence(
              run.spec.sequence_path,
              dataset::FrameRangeSpec{static_cast<std::size_t>(run.spec.first_frame),
                                      static_cast<std::size_t>(run.spec.end_frame)},
              options.sequence_options);
          context.sequence = target::sequence_ref(other, run.spec.sequence);
          context.sequence.ground_truth_association = options.ground_truth_association;
        }
        return context;
      });
  for (const storage::RunId id : ids) result.runs.push_back(storage->run(id));
  result.statistics = summarize_runs(result.runs, 0.95, options.interval);
  // Nothing of an in-memory study outlives the process: its temporary workdirs go with it,
  // unless a failed run's logs are worth reading (the summary names them and the folder).
  result.work_root_is_temporary =
      options.work_root.empty() &&
      executor_options.work_root.string().starts_with(
          (std::filesystem::temp_directory_path() / "slamtune-run-").string());
  if (result.work_root_is_temporary && result.statistics.failed == 0 && !result.report.cancelled) {
    std::error_code ec;
    std::filesystem::remove_all(result.work_root, ec);
  }
  return result;
}

nlohmann::json to_json(const RunJobResult& r) {
  nlohmann::json runs = nlohmann::json::array();
  for (const storage::RunRecord& run : r.runs) {
    nlohmann::json j{{"id", run.id},
                     {"repeat", run.spec.repeat},
                     {"seed", run.spec.seed},
                     {"state", std::string(to_string(run.state))},
                     {"attempts", run.attempts}};
    if (run.result) {
      j["outcome"] = std::string(target::to_string(run.result->outcome));
      j["ate_rmse"] = run.result->ate_rmse() ? nlohmann::json(*run.result->ate_rmse()) : nullptr;
      if (!run.result->cause.empty()) j["cause"] = run.result->cause;
      if (run.result->exit_code) j["exit_code"] = *run.result->exit_code;
      if (run.result->signal) j["signal"] = *run.result->signal;
      j["wall_seconds"] = run.result->wall_seconds;
      j["cpu_seconds"] = run.result->cpu_seconds;
      j["peak_rss_kb"] = run.result->peak_rss_kb;
      j["frames_tracked"] = run.result->metrics.value("frames_tracked", nlohmann::json());
      j["workdir"] = run.result->workdir;
      j["stderr_log"] = run.result->stderr_log;
      if (!run.result->stderr_tail.empty()) j["stderr_tail"] = run.result->stderr_tail;
    }
    runs.push_back(j);
  }
  return {
      {"study", r.study.name},
      {"trial", r.trial.id},
      {"target", r.target_kind},
      {"config", slamtune::to_json(r.trial.config)},
      {"sequence",
       {{"name", r.sequence.name},
        {"path", r.sequence.path.string()},
        {"frames",
         std::to_string(r.sequence.first_frame) + ":" + std::to_string(r.sequence.end_frame)},
        {"ground_truth", r.sequence.ground_truth ? nlohmann::json(r.sequence.ground_truth->string())
                                                 : nlohmann::json()}}},
      {"statistics", to_json(r.statistics)},
      {"interrupted", r.report.cancelled},
      {"seconds", r.report.seconds},
      {"work_root", r.work_root.string()},
      {"runs", runs}};
}

std::string format_summary(const RunJobResult& r) {
  std::string out;
  out += fmt::format("target    {}\n", r.target_kind);
  out += fmt::format("sequence  {} frames {}:{} ({} frames){}\n", r.sequence.path.string(),
                     r.sequence.first_frame, r.sequence.end_frame, r.sequence.frame_count(),
                     r.sequence.ground_truth ? "" : "  (no ground truth: runs are not scored)");
  out += fmt::format("config    {}\n",
                     r.trial.config.empty() ? "(target defaults)" : config_key(r.trial.config));
  const RunStatistics& s = r.statistics;
  std::string outcomes;
  for (const auto& [outcome, count] : s.by_outcome) {
    if (count == 0) continue;
    if (!outcomes.empty()) outcomes += ", ";
    outcomes += fmt::format("{} {}", target::to_string(outcome), count);
  }
  out += fmt::format("runs      {} finished: {}{}\n", s.runs, outcomes.empty() ? "-" : outcomes,
                     s.unfinished ? fmt::format("; {} not finished", s.unfinished) : "");
  if (s.ok > 0) {
    out += fmt::format(
        "ATE RMSE  mean {:.6g} m, std {:.4g}, 95% CI [{:.6g}, {:.6g}] (n = {}, interval {}{})\n",
        s.ate_mean, s.ate_std, s.ate.lower, s.ate.upper, s.ate.n, to_string(s.interval),
        s.interval == IntervalKind::log_t ? fmt::format(", geometric mean {:.6g}", s.ate.mean)
                                          : std::string());
    if (const auto warning = interval_warning(s.ate.n, s.interval); !warning.empty())
      out += "          warning: " + warning + "\n";
    out += fmt::format("          median {:.6g}, min {:.6g}, max {:.6g}\n", s.ate_median, s.ate_min,
                       s.ate_max);
  } else {
    out += "ATE RMSE  none: no run succeeded\n";
  }
  if (s.failed > 0) {
    out += fmt::format("failures  {} of {} ({:.0f} %), never scored:\n", s.failed, s.runs,
                       100.0 * s.failure_rate());
    int shown = 0;
    for (const storage::RunRecord& run : r.runs) {
      if (!run.result || !target::is_failure(run.result->outcome)) continue;
      if (++shown > 5) {
        out += "          ... (--json lists all)\n";
        break;
      }
      // A run that never started wrote no log: name none that does not exist.
      std::error_code ec;
      const bool has_log =
          !run.result->stderr_log.empty() && std::filesystem::exists(run.result->stderr_log, ec);
      out += fmt::format("          repeat {} seed {}: {} - {}{}\n", run.spec.repeat, run.spec.seed,
                         target::to_string(run.result->outcome), run.result->cause,
                         has_log ? " (log " + run.result->stderr_log + ")" : "");
    }
    if (r.work_root_is_temporary)
      out += fmt::format("          their workdirs and logs are kept in {} (delete it when done)\n",
                         r.work_root.string());
  }
  if (r.report.cancelled) out += "interrupted: run again with --resume to finish the rest\n";
  return out;
}

}  // namespace slamtune::exec
