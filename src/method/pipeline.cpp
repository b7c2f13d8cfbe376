#include "method/pipeline.hpp"

#include "method/objective_values.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "core/input_error.hpp"
#include "core/random.hpp"
#include "method/non_dominated_selection.hpp"
#include "method/objective.hpp"
#include "method/optimizer_check.hpp"
#include "method/recommendation.hpp"
#include "method/score_output.hpp"
#include "method/train_loop.hpp"
#include "method/trial_run_summary.hpp"
#include "optim/factory.hpp"

namespace slamtune::method {

namespace {

// A multi-fidelity run never gets fewer frames than this (or the whole range when shorter):
// a handful of frames gives an ATE of noise.
constexpr std::size_t kMinFidelityFrames = 20;

double value_as_number(const Parameter& parameter, const ParamValue& value) {
  if (std::holds_alternative<std::string>(value)) {
    // Categorical: its position in the list (Spearman needs an order; the list gives one).
    return static_cast<double>(parameter.index_of(value).value_or(0));
  }
  return to_double(value);
}

}  // namespace

std::vector<Parameter> sensitivity_parameters(const studyfile::SensitivityStep& step,
                                              const exec::StudyInputs& setup) {
  std::vector<Parameter> out;
  if (step.parameters.empty()) {
    out = setup.space.parameters();
  } else {
    for (const auto& name : step.parameters) {
      const auto* p = setup.space.find(name);
      if (!p) {
        throw InputError(
            fmt::format("sensitivity parameter '{}' is not in the study's space:", name));
      }
      out.push_back(*p);
    }
  }
  if (!step.placebo.empty()) {
    const bool listed = std::any_of(out.begin(), out.end(),
                                    [&](const auto& p) { return p.name() == step.placebo; });
    if (!listed) {
      if (const auto* p = setup.space.find(step.placebo)) {
        out.push_back(*p);
      } else if (setup.placebo) {
        out.push_back(*setup.placebo);
      }
    }
  }
  return out;
}

Pipeline::Pipeline(const studyfile::StudyFile& file, exec::StudyInputs setup,
                   storage::Storage& storage, exec::RunExecutor& executor, std::ostream& log,
                   bool resume)
    : file_(file), setup_(std::move(setup)), storage_(storage), executor_(executor), log_(log) {
  check_train_optimizers(file_, setup_.space);
  if (const auto existing = storage_.find_study(file_.name)) {
    const auto runs = storage_.counts(existing->id).runs();
    if (!resume && runs > 0) {
      throw InputError(file_.path.string(), 1,
                       fmt::format("study '{}' already holds {} runs in {}: pass --resume to "
                                   "continue it, or change 'study:' to start a new one",
                                   file_.name, runs, storage_.url()));
    }
    const auto seed = existing->attributes.find("seed");
    if (seed != existing->attributes.end() && seed->get<std::uint64_t>() != file_.seed) {
      throw InputError(
          file_.path.string(), 1,
          fmt::format("study '{}' in {} was started with seed {}, the file says {}: "
                      "a resumed study keeps its seed",
                      file_.name, storage_.url(), seed->get<std::uint64_t>(), file_.seed));
    }
  }
  const nlohmann::json attributes = {
      {"seed", file_.seed}, {"study_file", std::filesystem::absolute(file_.path).string()}};
  study_ = storage_.open_study(file_.name, attributes).id;
}

// Each line is flushed: a log piped to a file (or a Slurm job's output) shows the steps as
// they happen, not after the run lines that go to the unbuffered stderr.
void Pipeline::say(const std::string& text) const {
  log_ << text;
  log_.flush();
}

bool Pipeline::done(const std::string& step) const {
  return step_done(storage_, study_, step);
}

void Pipeline::mark_done(const std::string& step, const nlohmann::json& summary) {
  storage_.set_study_value(study_, done_key(step), summary);
}

void Pipeline::execute(const std::string& step) {
  if (!executor_.execute(study_, step)) throw PipelineCancelled();
}

nlohmann::json Pipeline::run_repeats(const std::string& step,
                                     const std::vector<storage::TrialId>& trials,
                                     const std::vector<std::string>& sequences,
                                     std::size_t repeats) {
  const std::size_t pairs = trials.size() * sequences.size();
  const auto queue = [&](const std::map<storage::TrialId, FinishedRuns>& finished) {
    for (const auto trial : trials) {
      std::vector<storage::RunSpec> runs;
      const auto it = finished.find(trial);
      for (const auto& sequence : sequences) {
        const std::size_t n = it == finished.end() ? std::min<std::size_t>(repeats, 2)
                                                   : repeats_needed(it->second, sequence, repeats);
        for (std::size_t r = 0; r < n; ++r) {
          const auto repeat = static_cast<std::int64_t>(r);
          runs.push_back(run_spec(sequence, repeat, run_seed(file_.seed, "baseline", repeat)));
        }
      }
      storage_.enqueue_runs(trial, runs);
    }
  };
  queue({});  // the first two repeats (all of them when repeats <= 2)
  execute(step);
  // One run per config and sequence has no second to compare with.
  if (repeats < 2) return {{"deterministic_pairs", 0}, {"pairs", pairs}};
  std::map<storage::TrialId, FinishedRuns> finished;
  storage::RunFilter filter;
  filter.step = step;
  for (const auto& run : storage_.list_runs(study_, filter)) {
    if (run.state != storage::RunState::finished || !run.result) continue;
    finished[run.trial][{run.spec.sequence, run.spec.repeat}] = {run.result->ate_rmse(),
                                                                 stored_digest(*run.result)};
  }
  std::size_t copies = 0;
  for (const auto trial : trials) {
    for (const auto& sequence : sequences) copies += deterministic_on(finished[trial], sequence);
  }
  // Two repeats were all the step asks for: they still say where the target is deterministic
  // (study status, the summary), but there is no second wave to save.
  if (copies > 0 && repeats > 2) {
    say(
        fmt::format("[{}] {} of {} (config, sequence) pairs gave bit-identical trajectories in "
                    "their first two repeats: deterministic there, so their other {} repeats "
                    "are copies and are not run\n",
                    step, copies, pairs, repeats - 2));
  }
  if (repeats > 2) {
    queue(finished);
    execute(step);
  }
  return {{"deterministic_pairs", copies}, {"pairs", pairs}};
}

storage::RunSpec Pipeline::run_spec(const std::string& sequence, std::int64_t repeat,
                                    std::uint64_t seed, double frames_fraction) const {
  const auto& info = setup_.sequences.at(sequence);
  storage::RunSpec spec;
  spec.sequence = sequence;
  spec.sequence_path = info.path.string();
  spec.first_frame = static_cast<std::int64_t>(info.first_frame);
  const std::size_t count = info.end_frame - info.first_frame;
  std::size_t used = count;
  if (frames_fraction < 1.0) {
    used = static_cast<std::size_t>(std::ceil(frames_fraction * static_cast<double>(count)));
    used = std::min(count, std::max(used, kMinFidelityFrames));
  }
  spec.end_frame = static_cast<std::int64_t>(info.first_frame + used);
  spec.seed = seed;
  spec.fidelity = frames_fraction;
  spec.repeat = repeat;
  return spec;
}

bool Pipeline::continues_with_raised_budget(const studyfile::TrainStep& step,
                                            std::size_t index) const {
  const auto summary = storage_.study_value(study_, done_key(step.name));
  // Summaries from before the stop reason was stored say nothing: such a step stays done.
  if (!summary || summary->value("stopped", "") != "budget") return false;
  const auto runs = summary->at("runs").get<std::size_t>();
  const auto seconds = summary->at("run_seconds").get<double>();
  // The training loop's own stop test, on what the step spent.
  if (step.budget.spent(runs, seconds)) return false;
  // A select that draws on this step, and every test after it (they test its selection), would
  // be stale if stored.
  std::vector<std::string> stale;
  bool selected_from = false;
  for (std::size_t i = index + 1; i < file_.steps.size(); ++i) {
    const auto& later = file_.steps[i];
    if (const auto* select = std::get_if<studyfile::SelectStep>(&later)) {
      selected_from = selected_from || select->from.empty() ||
                      std::ranges::find(select->from, step.name) != select->from.end();
    }
    const bool uses_training = std::holds_alternative<studyfile::SelectStep>(later) ||
                               std::holds_alternative<studyfile::TestStep>(later);
    if (selected_from && uses_training && done(step_name(later))) {
      stale.push_back(step_name(later));
    }
  }
  if (!stale.empty()) {
    throw InputError(
        file_.path.string(), step.line,
        fmt::format("train '{}' stopped at its budget after {} runs ({:.0f} s of run time) and "
                    "the study file's budget now allows more, but {} stored results of those "
                    "{} runs: put the budget back, or start a new study (another 'study:' name)",
                    step.name, runs, seconds, fmt::join(stale, ", "), runs));
  }
  say(
      fmt::format("[{}] stopped at its budget after {} runs; the study file allows more: "
                  "continuing\n",
                  step.name, runs));
  return true;
}

namespace {

// What makes one ablation: stored with its target, compared when it is asked for again.
nlohmann::json ablation_settings(const studyfile::StudyFile& file,
                                 const studyfile::AblationStep& step) {
  return {{"to", step.to_recommended ? nlohmann::json("recommended") : to_json(step.to)},
          {"sequences", ablation_sequences(file, step)},
          {"repeats", step.repeats}};
}

}  // namespace

void Pipeline::refuse_changed_ablation(const studyfile::AblationStep& step) const {
  const auto stored = storage_.study_value(study_, ablation_target_key(step.name));
  // Ablations stored by an older slamtune kept no settings: nothing to compare.
  if (!stored || !stored->contains("settings")) return;
  const auto wanted = ablation_settings(file_, step);
  if (stored->at("settings") == wanted) return;
  throw InputError(file_.path.string(), step.line,
                   fmt::format("ablation '{}' is stored with {}; {} would be another ablation: "
                               "give it another name (slamtune ablation --name NAME)",
                               step.name, stored->at("settings").dump(), wanted.dump()));
}

void Pipeline::refuse_validate_after_stored_tests(std::size_t index) const {
  const auto& validate = std::get<studyfile::ValidateStep>(file_.steps[index]);
  std::vector<std::string> stale;
  for (std::size_t i = index + 1; i < file_.steps.size(); ++i) {
    if (std::holds_alternative<studyfile::TestStep>(file_.steps[i]) &&
        done(step_name(file_.steps[i])))
      stale.push_back(step_name(file_.steps[i]));
  }
  if (stale.empty()) return;
  throw InputError(
      file_.path.string(), file_.step_lines[index],
      fmt::format("validate '{}' is new, but {} stored results of the candidates before any race; "
                  "a race now would leave those results stale: remove the validate step, or start "
                  "a new study (another 'study:' name)",
                  validate.name, fmt::join(stale, ", ")));
}

void Pipeline::run(const std::string& only) {
  bool matched = only.empty();
  for (std::size_t index = 0; index < file_.steps.size(); ++index) {
    const auto& step = file_.steps[index];
    const std::string name = step_name(step);
    if (!only.empty() && name != only) continue;
    matched = true;
    if (const auto* ablation = std::get_if<studyfile::AblationStep>(&step))
      refuse_changed_ablation(*ablation);
    if (std::holds_alternative<studyfile::ValidateStep>(step) && !done(name))
      refuse_validate_after_stored_tests(index);
    if (done(name)) {
      const auto* train = std::get_if<studyfile::TrainStep>(&step);
      if (!train || !continues_with_raised_budget(*train, index)) {
        say(fmt::format("[{}] done (stored in {})\n", name, storage_.url()));
        continue;
      }
    }
    say(fmt::format("[{}] starting\n", name));
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, studyfile::BaselineStep>) run_baseline(s);
          if constexpr (std::is_same_v<T, studyfile::SensitivityStep>) run_sensitivity(s);
          if constexpr (std::is_same_v<T, studyfile::TrainStep>) run_train(s);
          if constexpr (std::is_same_v<T, studyfile::SelectStep>) run_select(s);
          if constexpr (std::is_same_v<T, studyfile::ValidateStep>) run_validate(s);
          if constexpr (std::is_same_v<T, studyfile::AblationStep>) run_ablation(s);
          if constexpr (std::is_same_v<T, studyfile::TestStep>) run_test(s);
        },
        step);
  }
  if (!matched) {
    throw InputError(file_.path.string(), 0, fmt::format("no step named '{}' in the study", only));
  }
}

void Pipeline::run_baseline(const studyfile::BaselineStep& step) {
  // The default config is the empty config: the target's own defaults for everything.
  const auto trial =
      storage_.add_trial(study_, {kBaselineStep, Config{}, kDefaultTrialKey, {{"default", true}}});
  const auto copies = run_repeats(kBaselineStep, {trial.id}, step.sequences, step.repeats);
  const auto result = collect_baseline(file_, storage_, study_);
  nlohmann::json summary = nlohmann::json::object();
  for (const auto& [name, seq] : result.sequences) {
    const auto& s = seq.summary;
    if (s.interval.runs == 0) {
      // No run gave an ATE: there is no mean, std or CI to print, not even zeros.
      say(fmt::format("[baseline] {}: 0 runs, {} failed: no ATE, every default run failed\n", name,
                      s.interval.failures));
    } else {
      say(fmt::format(
          "[baseline] {}: {} runs, {} failed, mean {:.5f}, std {:.5f}, CI [{:.5f}, {:.5f}]\n", name,
          s.interval.runs, s.interval.failures, s.interval.mean, s.std_sample, s.interval.lower,
          s.interval.upper));
    }
    if (s.interval.runs == 0) {
      throw InputError(file_.path.string(), 0,
                       fmt::format("every default run failed on '{}': no reference CI (see the "
                                   "runs' causes with 'slamtune study status')",
                                   name));
    }
    summary[name] = {{"mean", s.interval.mean},
                     {"lower", s.interval.lower},
                     {"upper", s.interval.upper},
                     {"runs", s.interval.runs},
                     {"failures", s.interval.failures}};
  }
  summary["deterministic"] = copies;
  mark_done(kBaselineStep, summary);
}

void Pipeline::run_sensitivity(const studyfile::SensitivityStep& step) {
  const auto parameters = sensitivity_parameters(step, setup_);
  std::size_t queued = 0;
  for (const auto& parameter : parameters) {
    for (const auto& value : parameter.grid_values()) {
      const nlohmann::json attributes = {{"parameter", parameter.name()},
                                         {"value", value_as_number(parameter, value)},
                                         {"text", slamtune::to_string(value)}};
      const auto trial =
          storage_.add_trial(study_, {kSensitivityStep, Config{{parameter.name(), value}},
                                      sensitivity_trial_key(parameter.name(), value), attributes});
      std::vector<storage::RunSpec> runs;
      for (std::size_t r = 0; r < step.repeats; ++r) {
        const auto repeat = static_cast<std::int64_t>(r);
        runs.push_back(
            run_spec(step.sequence, repeat, run_seed(file_.seed, "sensitivity", repeat)));
      }
      queued += storage_.enqueue_runs(trial.id, runs).size();
    }
  }
  say(fmt::format("[sensitivity] {} parameters, {} runs on {}\n", parameters.size(), queued,
                  step.sequence));
  execute(kSensitivityStep);
  const auto result = collect_sensitivity(file_, storage_, study_);
  if (!result || result->influences.empty()) {
    throw InputError(file_.path.string(), 0, "sensitivity: no run succeeded");
  }
  say(sensitivity_text(result->influences));
  if (result->placebo_significant) {
    say(fmt::format("[sensitivity] placebo {}: {}\n", step.placebo,
                    *result->placebo_significant
                        ? "SIGNIFICANT - the sweep is too noisy to trust (more repeats?)"
                        : "not significant, as it must be"));
  }
  say(fmt::format("[sensitivity] selected: {}\n", fmt::join(result->selected, ", ")));
  mark_done(kSensitivityStep,
            {{"selected", result->selected},
             {"placebo_significant", result->placebo_significant.value_or(false)}});
}

SearchSpace Pipeline::train_space(const studyfile::TrainStep& step) const {
  std::vector<std::string> names = step.parameters;
  if (step.parameters_from_sensitivity && step.parameters.empty()) {
    // The sensitivity step's top k; without one (or before it ran), the whole space.
    const auto sensitivity = collect_sensitivity(file_, storage_, study_);
    if (sensitivity && !sensitivity->selected.empty()) names = sensitivity->selected;
  }
  std::string placebo;
  for (const auto& s : file_.steps) {
    if (const auto* sensitivity = std::get_if<studyfile::SensitivityStep>(&s))
      placebo = sensitivity->placebo;
  }
  std::vector<Parameter> chosen;
  if (names.empty()) {
    // The whole space, less the placebo: a control is never tuned.
    for (const auto& p : setup_.space.parameters()) {
      if (p.name() != placebo) chosen.push_back(p);
    }
  }
  for (const auto& name : names) {
    const auto* p = setup_.space.find(name);
    if (!p) {
      throw InputError(
          file_.path.string(), step.line,
          fmt::format("train '{}': parameter '{}' is not in the study's space:", step.name, name));
    }
    chosen.push_back(*p);
  }
  SearchSpace space;
  for (auto& p : chosen) space.add(without_failing_values(p, step));
  return space;
}

Parameter Pipeline::without_failing_values(const Parameter& parameter,
                                           const studyfile::TrainStep& step) const {
  const studyfile::SensitivityStep* sensitivity_step = nullptr;
  for (const auto& s : file_.steps) {
    if (const auto* p = std::get_if<studyfile::SensitivityStep>(&s)) sensitivity_step = p;
  }
  if (!sensitivity_step || !sensitivity_step->drop_failing_values || !parameter.is_numeric())
    return parameter;
  const auto sensitivity = collect_sensitivity(file_, storage_, study_);
  if (!sensitivity) return parameter;
  for (const auto& influence : sensitivity->influences) {
    if (influence.parameter != parameter.name() || influence.failing_values == 0) continue;
    std::vector<ParamValue> kept;
    std::vector<std::string> dropped;
    for (const auto& v : influence.values) {
      const ParamValue value = parameter.type() == ParamType::kInt
                                   ? ParamValue{static_cast<std::int64_t>(std::llround(v.value))}
                                   : ParamValue{v.value};
      if (v.failures == 0) {
        kept.push_back(value);
      } else {
        dropped.push_back(slamtune::to_string(value));
      }
    }
    if (kept.empty()) {
      throw InputError(file_.path.string(), step.line,
                       fmt::format("train '{}': every swept value of '{}' failed in the "
                                   "sensitivity step; nothing is left to tune",
                                   step.name, parameter.name()));
    }
    say(
        fmt::format("[{}] {}: dropped the values whose sensitivity runs failed ({}); tuning {} "
                    "values that never failed\n",
                    step.name, parameter.name(), fmt::join(dropped, ", "), kept.size()));
    std::optional<ParamValue> default_value = parameter.default_value();
    if (default_value && std::find(kept.begin(), kept.end(), *default_value) == kept.end())
      default_value.reset();
    return Parameter::values(parameter.name(), parameter.type(), kept, default_value,
                             parameter.log());
  }
  return parameter;
}

void Pipeline::run_train(const studyfile::TrainStep& step) {
  const SearchSpace space = train_space(step);
  std::vector<std::string> tuned;
  for (const auto& p : space.parameters()) tuned.push_back(p.name());
  say(fmt::format("[{}] tuning {} parameters: {}\n", step.name, space.size(),
                  fmt::join(tuned, ", ")));
  // Readers of the trials (the importance analysis) need the space itself, not only the
  // configs: its bounds, log scales and category order. Rewritten on resume (it is the same).
  storage_.set_study_value(study_, train_space_key(step.name), to_json(space));
  auto optimizer = optim::make_optimizer(step.optimizer, file_.path.string(), space,
                                         derive_seed(file_.seed, 7), file_.objective_count());
  TrainLoopInputs inputs;
  inputs.file = &file_;
  inputs.step = &step;
  inputs.storage = &storage_;
  inputs.study = study_;
  inputs.executor = &executor_;
  inputs.run_spec = [this](const std::string& sequence, std::int64_t repeat, std::uint64_t seed,
                           double frames_fraction) {
    return run_spec(sequence, repeat, seed, frames_fraction);
  };
  inputs.say = [this](const std::string& text) { say(text); };
  inputs.default_means = train_default_means(step);
  std::tie(inputs.slots, inputs.whole_batches) = train_slots(step);
  TrainLoop loop(std::move(inputs), *optimizer);
  const TrainTally tally = loop.run();
  // Stored, so that a raised budget continues the step (continues_with_raised_budget).
  const bool budget_spent = !optimizer->finished() && step.budget.spent(tally.runs, tally.seconds);
  say(fmt::format("[{}] finished: {} trials, {} runs, {}, incumbent {}{}\n", step.name,
                  tally.trials, tally.runs, loop.time_text(), loop.incumbent_text(),
                  budget_spent ? " (budget spent)" : " (optimiser done)"));
  mark_done(step.name, {{"trials", tally.trials},
                        {"runs", tally.runs},
                        {"run_seconds", tally.seconds},
                        {"stopped", budget_spent ? "budget" : "optimiser"}});
}

std::pair<std::size_t, bool> Pipeline::train_slots(const studyfile::TrainStep& step) {
  // The slots (how many trials are out at least; a time budget divides wall time by them)
  // shape some optimisers' order (Hyperband starts brackets as workers free up), so they are
  // fixed when the step first starts; a resumed step replays the same asks even with another
  // worker count. External workers (Slurm tasks, `slamtune worker`s) are counted too: a file
  // without `workers:` must not queue one trial at a time for a cluster.
  const std::string slots_key = "slots:" + step.name;
  if (const auto stored = storage_.study_value(study_, slots_key))
    return {stored->get<std::size_t>(), false};
  // A step started by an older slamtune stored its batch: it asked whole batches and told each
  // after it had finished, and is resumed so, to replay.
  if (const auto stored = storage_.study_value(study_, "batch:" + step.name))
    return {std::max<std::size_t>(stored->get<std::size_t>(), 1), true};
  const std::size_t slots = std::max({file_.workers, executor_.slots(study_), std::size_t{1}});
  storage_.set_study_value(study_, slots_key, slots);
  return {slots, false};
}

std::vector<double> Pipeline::train_default_means(const studyfile::TrainStep& step) const {
  // One sequence: the objective is the mean ATE itself, no default to divide by.
  std::vector<double> default_means;
  if (step.sequences.size() <= 1) return default_means;
  const auto baseline = collect_baseline(file_, storage_, study_);
  for (const auto& sequence : step.sequences) {
    const auto it = baseline.sequences.find(sequence);
    if (it == baseline.sequences.end() || it->second.summary.interval.runs == 0) {
      throw InputError(file_.path.string(), step.line,
                       fmt::format("train '{}' needs the default's mean on '{}': run the "
                                   "baseline step first",
                                   step.name, sequence));
    }
    default_means.push_back(it->second.summary.interval.mean);
  }
  return default_means;
}

std::vector<SelectedConfig> Pipeline::current_selection() const {
  const auto baseline = collect_baseline(file_, storage_, study_);
  std::vector<TrainResult> trains;
  const studyfile::SelectStep* select = nullptr;
  for (const auto& s : file_.steps) {
    if (const auto* t = std::get_if<studyfile::TrainStep>(&s))
      trains.push_back(collect_train(*t, storage_, study_));
    if (const auto* p = std::get_if<studyfile::SelectStep>(&s)) select = p;
  }
  if (!select) return {};
  return select_configs(file_, *select, baseline, trains);
}

void Pipeline::run_select(const studyfile::SelectStep& step) {
  const auto selection = current_selection();
  nlohmann::json list = nlohmann::json::array();
  // A study of several objectives selects its front without eq. 4.1 (study_results.hpp).
  const bool front = file_.objectives.has_value();
  const bool fell_back = !front && !selection.empty() && !selection.front().passed;
  if (front) {
    say(fmt::format("[select] the trained front: {} configs no other beats in every objective{}\n",
                    selection.size(),
                    step.require_eq_4_1 ? ", among the configs that pass eq. 4.1 (require_eq_4_1)"
                                        : " (eq. 4.1 is not asked of a trade-off)"));
  }
  if (!front && (fell_back || selection.empty())) {
    // Why nothing passed, when the reference itself is the reason: an l_d below zero can never
    // be met, and one from a handful of runs is mostly noise.
    const auto baseline = collect_baseline(file_, storage_, study_);
    IntervalKind rule = IntervalKind::student_t;
    for (const auto& s : file_.steps) {
      if (const auto* b = std::get_if<studyfile::BaselineStep>(&s)) rule = b->interval;
    }
    for (const auto& t : file_.steps) {
      const auto* train = std::get_if<studyfile::TrainStep>(&t);
      if (!train) continue;
      for (const auto& sequence : train->sequences) {
        const auto it = baseline.sequences.find(sequence);
        if (it == baseline.sequences.end()) continue;
        const auto& ci = it->second.summary.interval;
        if (ci.lower <= 0.0) {
          say(
              fmt::format("[select] l_d of '{}' is {:.5f} <= 0 ({} interval over {} baseline "
                          "runs): no ATE can pass eq. 4.1 there; use 'interval: log-t' in the "
                          "baseline step (an interval that stays positive)\n",
                          sequence, ci.lower, to_string(rule), ci.runs));
        } else if (const auto warning = interval_warning(ci.runs, rule); !warning.empty()) {
          say(fmt::format("[select] l_d of '{}' is {:.5f} from {} baseline runs: {}\n", sequence,
                          ci.lower, ci.runs, warning));
        }
      }
    }
  }
  if (fell_back) {
    say("[select] no trained config passed eq. 4.1 (training ATE <= l_d, no failure); "
        "fallback: best -> testing the best trained configs, marked as not passed\n");
  }
  for (const auto& s : selection) {
    list.push_back({{"config", to_json(s.config)},
                    {"objective", s.objective},
                    {"from", s.from},
                    {"trial", s.optimizer_id},
                    {"passed_eq_4_1", s.passed}});
    say(fmt::format("[select] {}#{}  objective {:.5f}  {}{}\n", s.from, s.optimizer_id, s.objective,
                    s.key, s.passed || front ? "" : "  (did not pass eq. 4.1)"));
  }
  if (selection.empty() && !front) {
    say(fmt::format(
        "[select] no trained config passed eq. 4.1 (training ATE <= l_d, no failure): nothing "
        "to test; a longer training budget may find one, or `fallback: best` tests the best {} "
        "anyway\n",
        step.top > 0 ? step.top : step.fallback_count));
  }
  mark_done("select", {{"selected", list}});
}

std::vector<SelectedConfig> Pipeline::candidates_for_test(const studyfile::TestStep& step) const {
  const studyfile::ValidateStep* validate = nullptr;
  for (const auto& s : file_.steps) {
    if (const auto* t = std::get_if<studyfile::TestStep>(&s); t && t->name == step.name) break;
    if (const auto* v = std::get_if<studyfile::ValidateStep>(&s)) validate = v;
  }
  if (!validate) return current_selection();
  return survivors(collect_validation(*validate, storage_, study_, trade_off_speed(file_)));
}

void Pipeline::run_validate(const studyfile::ValidateStep& step) {
  const auto speed = trade_off_speed(file_);
  auto selection = current_selection();
  if (selection.size() > step.candidates) {
    if (speed && !selection.front().objectives.empty()) {
      // The race's entrants spread along the trained front (its extremes always), not its
      // most accurate end only.
      std::vector<ConfigObjectives> front;
      for (const auto& s : selection) front.push_back({s.objectives, s.violation, false, true});
      std::vector<SelectedConfig> spread;
      for (const auto i : select_non_dominated(front, false, step.candidates))
        spread.push_back(selection[i]);
      selection = std::move(spread);
    } else {
      selection.resize(step.candidates);
    }
  }
  storage_.add_trial(study_, {step.name, Config{}, kDefaultTrialKey, {{"default", true}}});
  for (std::size_t i = 0; i < selection.size(); ++i) {
    const auto& s = selection[i];
    // A trade-off race tests accuracy for non-inferiority itself: eq. 4.1, which asks for
    // better accuracy, is not its entry rule.
    const bool eligible = speed || !step.require_eq_4_1 || s.passed;
    storage_.add_trial(study_, {step.name,
                                s.config,
                                s.key,
                                {{"rank", i},
                                 {"from", s.from},
                                 {"optimizer_id", s.optimizer_id},
                                 {"objective", s.objective},
                                 {"passed_eq_4_1", s.passed},
                                 {"eligible", eligible}}});
    if (!eligible) {
      say(fmt::format("[{}] {}#{} did not pass eq. 4.1: not raced (require_eq_4_1)\n", step.name,
                      s.from, s.optimizer_id));
    }
  }
  const double threshold = step.alpha / static_cast<double>(step.looks().size());
  if (speed) {
    say(fmt::format(
        "[{}] racing {} candidates against the default on {}: a survivor is as accurate within "
        "{:g} % (or better) and faster in {}, each shown with Holm-adjusted p < {:.3g} (alpha {} "
        "over {} looks); the sequence is the unit of evidence\n",
        step.name, selection.size(), fmt::join(step.sequences, ", "), 100.0 * step.margin,
        studyfile::to_string(*speed), threshold, step.alpha, step.looks().size()));
  } else {
    say(fmt::format(
        "[{}] racing {} candidates against the default on {}; the sequence is the unit of "
        "evidence, and a survivor needs Holm-adjusted p < {:.3g} (alpha {} over {} looks)\n",
        step.name, selection.size(), fmt::join(step.sequences, ", "), threshold, step.alpha,
        step.looks().size()));
  }
  ValidationResult result = collect_validation(step, storage_, study_, speed);
  std::size_t announced_look = 0;
  for (auto progress = result.progress(); !progress.finished; progress = result.progress()) {
    // The default and every candidate still in the race run the same seeds of the validation
    // family on every validation sequence: repeat r of each is paired with the default's. A
    // config runs its first two seeds first, and more only where those were not copies.
    const auto& needed = progress.repeats_needed;
    const auto queue = [&](storage::TrialId trial, const std::vector<std::size_t>& repeats) {
      std::vector<storage::RunSpec> runs;
      for (std::size_t s = 0; s < step.sequences.size(); ++s) {
        for (std::size_t r = 0; r < repeats[s]; ++r) {
          const auto repeat = static_cast<std::int64_t>(r);
          runs.push_back(
              run_spec(step.sequences[s], repeat, run_seed(file_.seed, "validate", repeat)));
        }
      }
      storage_.enqueue_runs(trial, runs);
    };
    queue(*result.default_trial, needed.at(0));
    std::size_t racing = 0;
    for (std::size_t i = 0; i < result.candidates.size(); ++i) {
      // No repeats asked: the race needs nothing more of it (out of the race, or a trade-off
      // survivor whose two claims are shown and waits for the others).
      if (needed.at(i + 1).empty()) continue;
      queue(result.candidates[i].trial, needed.at(i + 1));
      ++racing;
    }
    if (announced_look != progress.looks_done + 1) {
      announced_look = progress.looks_done + 1;
      say(fmt::format("[{}] look {} of {}: {} candidates in the race, {} seeds per sequence\n",
                      step.name, announced_look, progress.looks_planned, racing,
                      progress.next_repeats));
    }
    execute(step.name);
    result = collect_validation(step, storage_, study_, speed);
  }
  if (result.trade_off) {
    finish_trade_off_race(step, result);
  } else {
    finish_race(step, result);
  }
}

void Pipeline::finish_race(const studyfile::ValidateStep& step, const ValidationResult& result) {
  if (result.race.deterministic) {
    say(
        fmt::format("[{}] the target is deterministic: every config's first two repeats on every "
                    "validation sequence were bit-identical, so each sequence is one "
                    "observation and no further seeds were run\n",
                    step.name));
  } else if (result.race.looks_dropped > 0) {
    say(
        fmt::format("[{}] {} look(s) dropped: they would only have added copies of deterministic "
                    "runs\n",
                    step.name, result.race.looks_dropped));
  }
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < result.candidates.size(); ++i) {
    const auto& c = result.candidates[i].config;
    const auto& race = result.race.candidates[i];
    say(fmt::format(
        "[{}] {}#{}: {}{}, {} sequences ({} runs), error reduction {:.1f} %, "
        "p {:.3g}, Holm p {:.3g}\n",
        step.name, c.from, c.optimizer_id, to_string(race.state),
        race.decided_at_look > 0 ? fmt::format(" (look {})", race.decided_at_look)
                                 : fmt::format(" after {} looks", result.race.looks_done),
        race.sequence_log_ratios.size(), race.runs, race.reduction_percent, race.test.p_greater,
        race.p_holm));
    list.push_back({{"config", to_json(c.config)},
                    {"from", c.from},
                    {"trial", c.optimizer_id},
                    {"state", to_string(race.state)},
                    {"sequences", race.sequence_log_ratios.size()},
                    {"runs", race.runs},
                    {"deterministic_sequences", race.deterministic_sequences},
                    {"p_value", race.test.p_greater},
                    {"p_holm", race.p_holm},
                    {"error_reduction_percent", race.reduction_percent}});
  }
  const auto winners = survivors(result);
  say(winners.empty()
          ? fmt::format("[{}] no candidate beats the default with evidence: keep the default\n",
                        step.name)
          : fmt::format("[{}] {} survived; best {}#{}\n", step.name, winners.size(),
                        winners.front().from, winners.front().optimizer_id));
  std::size_t copies = result.race.default_deterministic_sequences, raced = 1;
  for (const auto& c : result.race.candidates) {
    copies += c.deterministic_sequences;
    raced += c.state != RaceState::not_eligible;
  }
  mark_done(step.name,
            {{"candidates", list},
             {"looks", result.race.looks_done},
             {"deterministic_target", result.race.deterministic},
             {"deterministic",
              {{"deterministic_pairs", copies}, {"pairs", raced * step.sequences.size()}}}});
}

void Pipeline::finish_trade_off_race(const studyfile::ValidateStep& step,
                                     const ValidationResult& result) {
  const auto& race = *result.trade_off;
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t i = 0; i < result.candidates.size(); ++i) {
    const auto& c = result.candidates[i].config;
    const auto& t = race.candidates[i];
    const std::string speedup = t.speedup
                                    ? fmt::format("{:.2f}x ({:.2f}-{:.2f})", t.speedup->speedup,
                                                  t.speedup->lower, t.speedup->upper)
                                    : std::string("unknown");
    say(fmt::format("[{}] {}#{}: {}{}, accuracy {} (error ratio {:.3f}), speed {} {}, {} runs\n",
                    step.name, c.from, c.optimizer_id, to_string(t.state),
                    t.decided_at_look > 0 ? fmt::format(" (look {})", t.decided_at_look)
                                          : fmt::format(" after {} looks", race.looks_done),
                    to_string(t.accuracy), std::exp(-t.mean_log_ratio), to_string(t.speed), speedup,
                    t.runs));
    list.push_back({{"config", to_json(c.config)},
                    {"from", c.from},
                    {"trial", c.optimizer_id},
                    {"state", to_string(t.state)},
                    {"accuracy", to_string(t.accuracy)},
                    {"speed", to_string(t.speed)},
                    {"error_ratio", std::exp(-t.mean_log_ratio)},
                    {"speedup", t.speedup ? nlohmann::json(t.speedup->speedup) : nlohmann::json()},
                    {"runs", t.runs},
                    {"p_holm_not_worse", t.p_holm_not_worse},
                    {"p_holm_faster", t.p_holm_faster}});
  }
  const auto winners = survivors(result);
  say(winners.empty()
          ? fmt::format("[{}] no candidate is shown as accurate within {:g} % and faster: keep "
                        "the default\n",
                        step.name, 100.0 * race.margin)
          : fmt::format("[{}] {} survived; preferred ({}) {}#{}\n", step.name, winners.size(),
                        studyfile::to_string(result.prefer), winners.front().from,
                        winners.front().optimizer_id));
  mark_done(step.name, {{"candidates", list},
                        {"looks", race.looks_done},
                        {"margin", race.margin},
                        {"prefer", studyfile::to_string(result.prefer)}});
}

void Pipeline::run_ablation(const studyfile::AblationStep& step) {
  // The target config is fixed when the step first starts, so a resumed path is the same one.
  if (!storage_.study_value(study_, ablation_target_key(step.name))) {
    Config target = step.to;
    std::string from = "study file";
    if (step.to_recommended) {
      const auto rec = recommend(file_, collect_results(file_, storage_));
      if (!rec.candidate) {
        say(fmt::format("[{}] no candidate survived the race: nothing to ablate ({})\n", step.name,
                        rec.reason));
        mark_done(step.name, {{"stages", 0}});
        return;
      }
      target = rec.candidate->config;
      from =
          fmt::format("{} {}#{}", rec.use_config ? "recommended" : "race winner (not recommended)",
                      rec.candidate->from, rec.candidate->optimizer_id);
    }
    for (auto& [name, value] : target) {
      const auto* parameter = setup_.space.find(name);
      if (!parameter) {
        throw InputError(
            file_.path.string(), step.line,
            fmt::format("ablation '{}': '{}' is not in the study's space", step.name, name));
      }
      // A whole number written for a float parameter is that float.
      if (parameter->type() == ParamType::kFloat && std::holds_alternative<std::int64_t>(value))
        value = static_cast<double>(std::get<std::int64_t>(value));
    }
    storage_.set_study_value(study_, ablation_target_key(step.name),
                             {{"config", to_json(target)},
                              {"from", from},
                              {"settings", ablation_settings(file_, step)}});
  }
  const auto sequences = ablation_sequences(file_, step);
  say(fmt::format("[{}] greedy path from the default on {}, {} seeds each\n", step.name,
                  fmt::join(sequences, ", "), step.repeats));
  auto result = collect_ablation(file_, step, storage_, study_);
  while (!result.path->finished) {
    for (const auto& request : result.path->to_run) {
      const auto trial =
          storage_.add_trial(study_, {step.name, request.config, config_key(request.config), {}});
      std::vector<storage::RunSpec> runs;
      for (const auto& sequence : sequences) {
        for (std::size_t r = 0; r < request.repeats; ++r) {
          const auto repeat = static_cast<std::int64_t>(r);
          runs.push_back(run_spec(sequence, repeat, run_seed(file_.seed, "ablation", repeat)));
        }
      }
      storage_.enqueue_runs(trial.id, runs);
    }
    execute(step.name);
    result = collect_ablation(file_, step, storage_, study_);
  }
  const auto& path = *result.path;
  for (std::size_t i = 0; i < path.stages.size(); ++i) {
    const auto& stage = path.stages[i];
    if (!std::isfinite(stage.mean_ate)) {
      // Failed runs are outcomes, never numbers: no mean, gain or p-value for this config.
      say(fmt::format(
          "[{}] stage {}: {}={} (of {} tried): every run of this config failed, no "
          "ATE\n",
          step.name, i + 1, stage.parameter, slamtune::to_string(stage.value), stage.candidates));
      continue;
    }
    say(fmt::format(
        "[{}] stage {}: {}={} (of {} tried, {} raced out), mean ATE {:.5f}, gain {:+.1f} %, "
        "Holm p {:.3g}{}\n",
        step.name, i + 1, stage.parameter, slamtune::to_string(stage.value), stage.candidates,
        stage.raced_out, stage.mean_ate, stage.gain ? stage.gain->reduction_percent : 0.0,
        stage.p_holm, stage.passenger ? "  (passenger)" : ""));
  }
  if (path.without_passengers_vs_target) {
    say(
        fmt::format("[{}] without its passengers: {} (mean ATE {:.5f}; {:+.1f} % against the "
                    "target)\n",
                    step.name, config_key(*path.without_passengers),
                    path.without_passengers_mean_ate.value_or(0.0),
                    path.without_passengers_vs_target->reduction_percent));
  }
  const bool target_fails = !path.stages.empty() && !std::isfinite(path.stages.back().mean_ate);
  if (target_fails) {
    target_config_failed_ = true;
    say(
        fmt::format("[{}] the target config {} fails: every run of it failed, so there is no "
                    "gain to ablate (see the runs' causes with 'slamtune study status')\n",
                    step.name, config_key(path.target)));
  }
  mark_done(step.name, {{"stages", path.stages.size()}, {"target_fails", target_fails}});
}

void Pipeline::run_test(const studyfile::TestStep& step) {
  const auto selection = candidates_for_test(step);
  std::vector<storage::TrialId> trials;
  for (const auto& selected : selection) {
    trials.push_back(
        storage_
            .add_trial(study_, {step.name,
                                selected.config,
                                selected.key,
                                {{"from", selected.from}, {"optimizer_id", selected.optimizer_id}}})
            .id);
  }
  // The baseline's seeds: repeat r of a candidate meets the noise of the default's run r.
  const auto copies = run_repeats(step.name, trials, step.sequences, step.repeats);
  const auto baseline = collect_baseline(file_, storage_, study_);
  const auto result = collect_test(file_, step, baseline, selection, storage_, study_);
  std::vector<CandidateScore> scores;
  for (const auto& c : result.candidates) scores.push_back(c.score);
  if (!scores.empty()) say(rates_text(scores, result.references));
  auto summary = rates_json(scores, result.references);
  summary["deterministic"] = copies;
  mark_done(step.name, summary);
}

}  // namespace slamtune::method
