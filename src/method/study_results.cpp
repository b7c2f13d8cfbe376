#include "method/study_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <thread>

#include "core/distinct_configs.hpp"
#include "core/random.hpp"
#include "method/non_dominated_selection.hpp"
#include "method/objective_values.hpp"
#include "method/selection.hpp"
#include "method/trade_off_recommendation.hpp"
#include "method/train_trial_reader.hpp"
#include "method/trial_run_summary.hpp"
#include "storage/parallel_trial_reads.hpp"

namespace slamtune::method {

std::string train_trial_key(std::int64_t optimizer_id) {
  return fmt::format("trial/{}", optimizer_id);
}

std::string incumbents_key(const std::string& train_step) {
  return "incumbents:" + train_step;
}

std::string train_space_key(const std::string& train_step) {
  return "space:" + train_step;
}

std::string done_key(const std::string& step) {
  return "done:" + step;
}

bool step_done(storage::Storage& storage, storage::StudyId study, const std::string& step) {
  const auto marker = storage.study_value(study, done_key(step));
  return marker && !marker->is_null();
}

std::string sensitivity_trial_key(const std::string& parameter, const ParamValue& value) {
  return parameter + "=" + slamtune::to_string(value);
}

std::uint64_t run_seed(std::uint64_t study_seed, const std::string& family, std::int64_t repeat) {
  std::uint64_t stream = 0;
  if (family == "train") stream = 1;
  if (family == "sensitivity") stream = 2;
  return derive_seed(derive_seed(study_seed, stream), static_cast<std::uint64_t>(repeat));
}

RunView run_view(const storage::RunRecord& run) {
  RunView view;
  view.sequence = run.spec.sequence;
  view.repeat = run.spec.repeat;
  view.first_frame = run.spec.first_frame;
  view.end_frame = run.spec.end_frame;
  view.finished_at = run.finished_at;
  if (run.result) {
    view.ate = run.result->ate_rmse();
    view.outcome = std::string(target::to_string(run.result->outcome));
    view.cause = run.result->cause;
    view.wall_seconds = run.result->wall_seconds;
    view.trajectory = run.result->trajectory;
    view.digest = stored_digest(*run.result);
    view.cpu_seconds = run.result->cpu_seconds;
  }
  return view;
}

std::optional<ObjectiveMetric> trade_off_speed(const studyfile::StudyFile& file) {
  return file.objectives ? file.objectives->speed_objective() : std::nullopt;
}

std::optional<double> per_frame_cost(const RunView& run, ObjectiveMetric speed) {
  const auto frames = static_cast<double>(run.end_frame - run.first_frame);
  if (frames <= 0.0 || !run.ate) return std::nullopt;
  return (speed == ObjectiveMetric::wall_seconds_per_frame ? run.wall_seconds : run.cpu_seconds) /
         frames;
}

bool deterministic_runs(const std::vector<RunView>& runs) {
  FinishedRuns by_repeat;
  for (const auto& run : runs) by_repeat[{run.sequence, run.repeat}] = {run.ate, run.digest};
  return !runs.empty() && deterministic_on(by_repeat, runs.front().sequence);
}

namespace {

const studyfile::BaselineStep* baseline_step(const studyfile::StudyFile& file) {
  for (const auto& s : file.steps) {
    if (const auto* b = std::get_if<studyfile::BaselineStep>(&s)) return b;
  }
  return nullptr;
}

// Runs of a study grouped by trial id.
std::map<storage::TrialId, std::vector<storage::RunRecord>> runs_by_trial(storage::Storage& storage,
                                                                          storage::StudyId study,
                                                                          const std::string& step) {
  std::map<storage::TrialId, std::vector<storage::RunRecord>> out;
  storage::RunFilter filter;
  filter.step = step;
  for (auto& run : storage.list_runs(study, filter)) out[run.trial].push_back(std::move(run));
  return out;
}

double number_or(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

}  // namespace

BaselineResult collect_baseline(const studyfile::StudyFile& file, storage::Storage& storage,
                                storage::StudyId study) {
  BaselineResult result;
  const auto* step = baseline_step(file);
  if (!step) return result;
  const auto runs = runs_by_trial(storage, study, kBaselineStep);
  std::map<std::string, std::vector<std::optional<double>>> ates;
  std::map<std::string, std::vector<RunView>> views;
  for (const auto& [trial, list] : runs) {
    for (const auto& run : list) {
      if (!run_counts(run)) {
        ++result.queued;
        continue;
      }
      ates[run.spec.sequence].push_back(run.result->ate_rmse());
      views[run.spec.sequence].push_back(run_view(run));
    }
  }
  for (const auto& sequence : step->sequences) {
    BaselineSequence entry;
    entry.summary = summarize_repeats(sequence, ates[sequence], step->level, step->interval);
    for (const auto& a : ates[sequence]) {
      if (a) entry.ates.push_back(*a);
    }
    entry.runs = views[sequence];
    entry.deterministic = deterministic_runs(entry.runs);
    result.sequences.emplace(sequence, std::move(entry));
  }
  return result;
}

std::optional<SensitivityResult> collect_sensitivity(const studyfile::StudyFile& file,
                                                     storage::Storage& storage,
                                                     storage::StudyId study) {
  const studyfile::SensitivityStep* step = nullptr;
  for (const auto& s : file.steps) {
    if (const auto* p = std::get_if<studyfile::SensitivityStep>(&s)) step = p;
  }
  if (!step) return std::nullopt;
  SensitivityResult result;
  result.sequence = step->sequence;
  result.placebo = step->placebo;
  const auto runs = runs_by_trial(storage, study, kSensitivityStep);
  std::vector<analysis::SweepObservation> observations;
  for (const auto& trial : storage.list_trials(study, std::string(kSensitivityStep))) {
    const auto parameter = trial.attributes.value("parameter", std::string());
    const double value = number_or(trial.attributes, "value", 0.0);
    const auto it = runs.find(trial.id);
    if (it == runs.end()) continue;
    for (const auto& run : it->second) {
      if (!run_counts(run)) {
        ++result.queued;
        continue;
      }
      observations.push_back({parameter, value, run.result->ate_rmse()});
    }
  }
  if (observations.empty()) return result;
  analysis::SensitivityOptions options;
  options.significance_level = step->alpha;
  options.bootstrap_resamples = step->resamples;
  options.seed = file.seed;
  options.rank_by_failure_aware = step->rank_by_failure_aware;
  result.influences = analysis::analyse_sensitivity(observations, options);
  // Top k among the real parameters: the placebo is a control, never tuned.
  for (auto& influence : result.influences) {
    influence.selected = false;
    if (influence.parameter == step->placebo) {
      result.placebo_significant = influence.significant;
      continue;
    }
    if (step->top == 0 || result.selected.size() < step->top) {
      influence.selected = true;
      result.selected.push_back(influence.parameter);
    }
  }
  return result;
}

TrainResult collect_train(const studyfile::TrainStep& step, storage::Storage& storage,
                          storage::StudyId study, std::int64_t min_trials_per_part) {
  TrainResult result;
  result.name = step.name;
  result.optimizer = step.optimizer["kind"] ? step.optimizer["kind"].as<std::string>() : "";
  result.sequences = step.sequences;
  // A train step can hold a million trials: each is read from its row with the summary of its
  // runs the pipeline stored when it told the trial, so reading a step costs its trials, not
  // its runs. Only trials without one (running, or stored by an older slamtune) read runs.
  const std::size_t width = step.sequences.size();  // means per trial
  // What each part of the step's read holds (storage::visit_stored_trials_in_parts: a big step is
  // read on a thread per core), joined in order after.
  struct Part {
    TrainTrialReader reader;
    std::vector<TrainTrialView> trials;
    std::vector<std::optional<double>> means;                            // `width` per trial
    std::vector<std::pair<storage::TrialId, std::size_t>> unsummarised;  // trial -> its view
    double started_at = 0.0;  // the part's earliest run start, 0 while none started
  };
  const auto note_start = [](double& earliest, double start) {
    if (start > 0 && (earliest == 0.0 || start < earliest)) earliest = start;
  };
  // Each part reserves room for the whole step (at most the span of the study's trial numbers):
  // pages never filled are never touched, and the first part's vectors then take the others'
  // rows without moving.
  const auto bound = static_cast<std::size_t>(storage.trials_upper_bound(study));
  const std::size_t max_parts = std::clamp<std::size_t>(
      bound / static_cast<std::size_t>(std::max<std::int64_t>(min_trials_per_part, 1)), 1,
      std::max(1u, std::thread::hardware_concurrency()));
  std::vector<Part> parts(max_parts);
  for (auto& part : parts) {
    part.trials.reserve(bound);
    part.means.reserve(bound * width);
  }
  const std::size_t used = storage::visit_stored_trials_in_parts(
      storage, study, step.name, max_parts,
      [&](std::size_t p, const storage::StoredTrial& row) {
        Part& part = parts[p];
        auto read = part.reader.read(row);
        const std::size_t at = part.trials.size();
        part.means.resize((at + 1) * width);
        if (read.summary) {
          note_start(part.started_at, read.summary->started_at);
          apply_summary(read.view, std::move(*read.summary), step.sequences,
                        part.means.data() + at * width);
        } else {
          part.unsummarised.emplace_back(row.id, at);
        }
        part.trials.push_back(std::move(read.view));
      },
      min_trials_per_part);
  std::map<storage::TrialId, std::size_t> view_of;  // trials stored without a summary -> view
  double started_at = 0.0;  // the step's earliest run start, 0 while none started
  {
    result.trials = std::move(parts.front().trials);
    result.sequence_means = std::move(parts.front().means);
    for (std::size_t p = 0; p < std::max<std::size_t>(used, 1); ++p) {
      Part& part = parts[p];
      const std::size_t base = p == 0 ? 0 : result.trials.size();
      if (p > 0) {
        std::move(part.trials.begin(), part.trials.end(), std::back_inserter(result.trials));
        result.sequence_means.insert(result.sequence_means.end(), part.means.begin(),
                                     part.means.end());
      }
      for (const auto& [trial, at] : part.unsummarised) view_of[trial] = base + at;
      note_start(started_at, part.started_at);
    }
  }
  const auto means_of = [&](std::size_t at) { return result.sequence_means.data() + at * width; };
  std::map<storage::TrialId, TrialRunSummaryBuilder> builders;
  const auto add = [&](const storage::RunRecord& run) {
    if (view_of.contains(run.trial)) builders[run.trial].add(run);
  };
  // A few trials (a batch in flight): their runs by id. Many (an older study): one pass over
  // the step's runs, streamed.
  constexpr std::size_t kByIdUpTo = 2'000;
  if (view_of.size() <= kByIdUpTo) {
    if (!view_of.empty()) {
      std::vector<storage::TrialId> ids;
      for (const auto& [trial, at] : view_of) ids.push_back(trial);
      for (const auto& run : storage.runs_of_trials(study, ids)) add(run);
    }
  } else {
    storage::RunFilter filter;
    filter.step = step.name;
    storage.visit_runs(study, filter, [&](storage::RunRecord&& run) { add(run); });
  }
  for (const auto& [trial, at] : view_of) {
    auto summary = builders[trial].finish(step.sequences);
    note_start(started_at, summary.started_at);
    apply_summary(result.trials[at], std::move(summary), step.sequences, means_of(at));
  }
  result.started_at = started_at;
  for (const auto& view : result.trials) {
    result.runs += view.runs;
    result.run_seconds += view.run_seconds;
  }
  // Rows come in creation order, which is the optimiser's order unless trials were imported.
  const auto by_id = [](const auto& a, const auto& b) { return a.optimizer_id < b.optimizer_id; };
  if (!std::is_sorted(result.trials.begin(), result.trials.end(), by_id)) {
    // Trials and their rows of means move together.
    std::vector<std::size_t> order(result.trials.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return result.trials[a].optimizer_id < result.trials[b].optimizer_id;
    });
    std::vector<TrainTrialView> trials;
    std::vector<std::optional<double>> means;
    trials.reserve(order.size());
    means.reserve(order.size() * width);
    for (const std::size_t i : order) {
      trials.push_back(std::move(result.trials[i]));
      means.insert(means.end(), means_of(i), means_of(i) + width);
    }
    result.trials = std::move(trials);
    result.sequence_means = std::move(means);
  }
  if (const auto stored = storage.study_value(study, incumbents_key(step.name))) {
    for (const auto& j : *stored) {
      result.incumbents.push_back({j.at("runs").get<std::size_t>(),
                                   j.at("trials").get<std::size_t>(),
                                   config_from_json(j.at("config")), j.at("mean").get<double>(),
                                   j.at("config_runs").get<std::int64_t>()});
    }
  }
  if (const auto stored = storage.study_value(study, train_space_key(step.name))) {
    try {
      result.space = search_space_from_json(*stored);
    } catch (const std::invalid_argument&) {
      // A record this version cannot read: readers fall back on the trials' own values.
    }
  }
  return result;
}

namespace {

// Each config once, at its best trial, in the order first met: a step of a million trials
// is one pass, then best_of_each_config's sort of their hashes (no key text per trial). A
// config is its best trial's view until it is chosen; only the chosen few are copied out.
struct Entry {
  const TrainTrialView* trial;
  const std::string* from;  // train step
  bool passed = true;       // thesis eq. 4.1 on every training sequence
  double objective() const { return *trial->objective; }
  SelectedConfig selected(bool passed_eq_4_1) const {
    SelectedConfig out;
    out.key = config_key(trial->config);
    out.config = trial->config;
    out.objective = objective();
    out.from = *from;
    out.optimizer_id = trial->optimizer_id;
    out.passed = passed_eq_4_1;
    return out;
  }
};
struct Offers {
  std::vector<Entry> offered;
  std::vector<const Config*> configs;
  std::vector<double> objectives;
  void offer(const TrainTrialView& trial, const std::string& from, bool passed) {
    offered.push_back({&trial, &from, passed});
    configs.push_back(&trial.config);
    objectives.push_back(*trial.objective);
  }
  std::vector<Entry> best_of_each() const {
    std::vector<Entry> entries;
    for (const auto& d : best_of_each_config(configs, objectives))
      entries.push_back(offered[d.best]);
    return entries;
  }
};

// A multi-objective study's selection (method/non_dominated_selection.hpp): the configs no
// other beats in every objective, among those that ran without failure. Thesis eq. 4.1 (better
// accuracy than the default's interval) is asked only with `require_eq_4_1`: a config that
// trades accuracy for speed is not more accurate, and the trade-off race's non-inferiority
// test is its accuracy check.
std::vector<SelectedConfig> select_non_dominated_configs(
    const studyfile::StudyObjectives& objectives, const studyfile::SelectStep& step,
    const std::vector<Entry>& ran) {
  std::vector<const Entry*> entries;
  std::vector<ConfigObjectives> values;
  std::vector<TrialObjectives> told;
  for (const auto& e : ran) {
    TrialRunSummary summary;
    summary.runs = e.trial->runs;
    summary.run_seconds = e.trial->run_seconds;
    summary.cpu_seconds = e.trial->cpu_seconds;
    summary.frames = e.trial->frames;
    summary.peak_rss_kb = e.trial->peak_rss_kb;
    std::string missing;
    const auto o = trial_objectives(objectives, e.objective(), summary, missing);
    if (!o) continue;  // a value unknown (no frames): it cannot be placed on the front
    entries.push_back(&e);
    values.push_back({o->values, o->violation, false, e.passed});
    told.push_back(*o);
  }
  std::vector<SelectedConfig> out;
  for (const std::size_t i : select_non_dominated(values, step.require_eq_4_1, step.top)) {
    out.push_back(entries[i]->selected(values[i].passed_eq_4_1));
    out.back().objectives = told[i].values;
    out.back().violation = told[i].violation;
  }
  return out;
}

}  // namespace

std::vector<SelectedConfig> select_configs(const studyfile::StudyFile& file,
                                           const studyfile::SelectStep& step,
                                           const BaselineResult& baseline,
                                           const std::vector<TrainResult>& trains) {
  Offers passing_offers;
  // Configs that ran without failure but missed eq. 4.1, their best trial each: for
  // `fallback: best`.
  Offers not_passing_offers;
  // Every config that ran without failure (a multi-objective study selects among these).
  Offers ran_offers;
  for (const auto& train : trains) {
    if (!step.from.empty() &&
        std::find(step.from.begin(), step.from.end(), train.name) == step.from.end()) {
      continue;
    }
    // l_d of each training sequence, looked up once per step (nullopt: no baseline for it).
    std::vector<std::optional<double>> lower;
    for (const auto& sequence : train.sequences) {
      const auto it = baseline.sequences.find(sequence);
      lower.push_back(it == baseline.sequences.end()
                          ? std::nullopt
                          : std::optional<double>(it->second.summary.interval.lower));
    }
    for (std::size_t t = 0; t < train.trials.size(); ++t) {
      const auto& trial = train.trials[t];
      // A partial-fidelity ATE (a prefix of the frames) is not comparable with l_d.
      if (!trial.full_fidelity() || !trial.objective) continue;
      bool passes = true;
      bool trial_failed = false;
      for (std::size_t s = 0; s < train.sequences.size(); ++s) {
        const auto mean_ate = train.sequence_mean(t, s);
        if (!mean_ate) trial_failed = true;
        if (!mean_ate || !lower[s] || *mean_ate > *lower[s]) passes = false;
      }
      if (passes) {
        passing_offers.offer(trial, train.name, true);
      } else if (!trial_failed) {
        not_passing_offers.offer(trial, train.name, false);
      }
      if (!trial_failed && file.objectives) ran_offers.offer(trial, train.name, passes);
    }
  }
  if (file.objectives) {
    return select_non_dominated_configs(*file.objectives, step, ran_offers.best_of_each());
  }
  const std::vector<Entry> passing = passing_offers.best_of_each();
  // Objectives of several training sequences are ratios; eq. 4.1 was checked per sequence.
  std::vector<double> objectives;
  objectives.reserve(passing.size());
  for (const auto& e : passing) objectives.push_back(e.objective());
  std::vector<SelectedConfig> out;
  for (const std::size_t i : best_first(objectives, step.top))
    out.push_back(passing[i].selected(true));
  if (out.empty() && step.fallback == studyfile::SelectFallback::best) {
    // Nothing passed: the best configs that ran without failure, best first, marked as such;
    // equal objectives in the order of their keys.
    const std::size_t keep = step.top > 0 ? step.top : step.fallback_count;
    const std::vector<Entry> not_passing = not_passing_offers.best_of_each();
    std::vector<std::size_t> order(not_passing.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    // Keys are built for ties only: a step where nothing passed can hold a million configs.
    const auto better = [&](std::size_t a, std::size_t b) {
      const double x = not_passing[a].objective(), y = not_passing[b].objective();
      return x < y || (x == y && config_key(not_passing[a].trial->config) <
                                     config_key(not_passing[b].trial->config));
    };
    const auto end = order.begin() + static_cast<std::ptrdiff_t>(std::min(keep, order.size()));
    std::partial_sort(order.begin(), end, order.end(), better);
    for (auto it = order.begin(); it != end; ++it) out.push_back(not_passing[*it].selected(false));
  }
  return out;
}

TestResult collect_test(const studyfile::StudyFile& file, const studyfile::TestStep& step,
                        const BaselineResult& baseline,
                        const std::vector<SelectedConfig>& selection, storage::Storage& storage,
                        storage::StudyId study) {
  (void)file;
  TestResult result;
  result.name = step.name;
  result.repeats = step.repeats;
  for (const auto& sequence : step.sequences) {
    const auto it = baseline.sequences.find(sequence);
    result.references.push_back(it != baseline.sequences.end() ? it->second.summary.interval
                                                               : DefaultInterval{sequence});
  }
  const auto runs = runs_by_trial(storage, study, step.name);
  std::map<std::string, const storage::TrialRecord*> trial_of;
  const auto trials = storage.list_trials(study, step.name);
  for (const auto& t : trials) trial_of[t.key] = &t;
  for (const auto& selected : selection) {
    TestCandidate candidate;
    candidate.config = selected;
    std::vector<Measurement> measurements;
    const auto t = trial_of.find(selected.key);
    for (std::size_t i = 0; i < step.sequences.size(); ++i) {
      const auto& sequence = step.sequences[i];
      std::vector<double> ok;
      std::size_t failures = 0;
      std::vector<RunView> views;
      if (t != trial_of.end()) {
        if (const auto r = runs.find(t->second->id); r != runs.end()) {
          for (const auto& run : r->second) {
            if (run.spec.sequence != sequence) continue;
            if (!run_counts(run)) {
              ++result.queued;
              continue;
            }
            views.push_back(run_view(run));
            if (const auto ate = run.result->ate_rmse()) {
              ok.push_back(*ate);
            } else {
              ++failures;
            }
          }
        }
      }
      if (ok.empty()) {
        measurements.push_back(Measurement::failure());
      } else if (step.repeats == 1) {
        measurements.push_back(Measurement::single(ok.front()));
      } else {
        const auto ci = mean_confidence_interval(ok, step.level, step.interval);
        measurements.push_back(Measurement::with_interval(ci.mean, ci.lower, ci.upper));
      }
      std::optional<double> p;
      const auto b = baseline.sequences.find(sequence);
      if (ok.size() >= 2 && b != baseline.sequences.end() && b->second.ates.size() >= 2) {
        p = welch_t_test(ok, b->second.ates).p_value;
      }
      candidate.runs.push_back(ok.size());
      candidate.failures.push_back(failures);
      candidate.welch_p.push_back(p);
      candidate.deterministic.push_back(deterministic_runs(views));
      candidate.run_views.push_back(std::move(views));
    }
    candidate.score = score_candidate(fmt::format("{}#{}", selected.from, selected.optimizer_id),
                                      std::move(measurements), result.references);
    result.candidates.push_back(std::move(candidate));
  }
  return result;
}

StudyResults collect_results(const studyfile::StudyFile& file, storage::Storage& storage) {
  StudyResults results;
  results.name = file.name;
  results.storage = storage.url();
  const auto info = storage.find_study(file.name);
  if (!info) return results;
  BaselineResult baseline = collect_baseline(file, storage, info->id);
  results.sensitivity = collect_sensitivity(file, storage, info->id);
  // What a test step tests: the selection, or the survivors of a validate step before it.
  std::vector<SelectedConfig> candidates;
  for (const auto& step : file.steps) {
    if (const auto* t = std::get_if<studyfile::TrainStep>(&step)) {
      results.trains.push_back(collect_train(*t, storage, info->id));
      results.trains.back().done = step_done(storage, info->id, t->name);
    } else if (const auto* s = std::get_if<studyfile::SelectStep>(&step)) {
      results.selection = select_configs(file, *s, baseline, results.trains);
      candidates = *results.selection;
    } else if (const auto* v = std::get_if<studyfile::ValidateStep>(&step)) {
      results.validations.push_back(
          collect_validation(*v, storage, info->id, trade_off_speed(file)));
      candidates = survivors(results.validations.back());
    } else if (const auto* test = std::get_if<studyfile::TestStep>(&step)) {
      results.tests.push_back(collect_test(file, *test, baseline, candidates, storage, info->id));
    } else if (const auto* a = std::get_if<studyfile::AblationStep>(&step)) {
      results.ablations.push_back(collect_ablation(file, *a, storage, info->id));
    }
  }
  for (const auto& step : file.steps) {
    if (std::holds_alternative<studyfile::BaselineStep>(step))
      results.baseline = std::move(baseline);
  }
  return results;
}

ValidationResult collect_validation(const studyfile::ValidateStep& step, storage::Storage& storage,
                                    storage::StudyId study, std::optional<ObjectiveMetric> speed) {
  ValidationResult result;
  result.name = step.name;
  result.speed = speed;
  result.prefer = step.prefer.value_or(Prefer::balanced);
  result.sequences = step.sequences;
  result.done = step_done(storage, study, step.name);
  std::map<storage::TrialId, std::size_t> index_of;  // candidate trial -> position
  for (const auto& trial : storage.list_trials(study, step.name)) {
    if (trial.key == kDefaultTrialKey) {
      result.default_trial = trial.id;
      continue;
    }
    ValidationCandidate c;
    c.trial = trial.id;
    c.config.key = trial.key;
    c.config.config = trial.config;
    c.config.from = trial.attributes.value("from", "");
    c.config.optimizer_id = trial.attributes.value("optimizer_id", std::int64_t{0});
    c.config.objective = trial.attributes.value("objective", 0.0);
    c.config.passed = trial.attributes.value("passed_eq_4_1", true);
    c.eligible = trial.attributes.value("eligible", true);
    index_of[trial.id] = result.candidates.size();
    result.candidates.push_back(std::move(c));
  }
  FinishedRuns default_runs;
  std::vector<FinishedRuns> candidate_runs(result.candidates.size());
  storage::RunFilter filter;
  filter.step = step.name;
  for (const auto& run : storage.list_runs(study, filter)) {
    if (run.state != storage::RunState::finished || !run.result) {
      ++result.queued;
      continue;
    }
    ++result.runs;
    const auto key = std::make_pair(run.spec.sequence, run.spec.repeat);
    // The cost a trade-off race weighs against accuracy: the speed objective's, per frame.
    const FinishedRun finished{
        run.result->ate_rmse(), stored_digest(*run.result),
        run_metric(speed.value_or(ObjectiveMetric::cpu_seconds_per_frame), run.spec, *run.result)};
    if (result.default_trial && run.trial == *result.default_trial) {
      default_runs[key] = finished;
    } else if (const auto it = index_of.find(run.trial); it != index_of.end()) {
      candidate_runs[it->second][key] = finished;
    }
  }
  std::vector<bool> eligible;
  for (const auto& c : result.candidates) eligible.push_back(c.eligible);
  if (speed) {
    result.trade_off =
        decide_trade_off_race(step, step.margin, default_runs, candidate_runs, eligible);
  } else {
    result.race = decide_race(step, default_runs, candidate_runs, eligible);
  }
  return result;
}

RaceProgress ValidationResult::progress() const {
  RaceProgress p;
  const auto fill = [&](const auto& outcome) {
    p.finished = outcome.finished;
    p.looks_done = outcome.looks_done;
    p.looks_planned = outcome.looks_planned;
    p.next_repeats = outcome.next_repeats;
    p.repeats_needed = outcome.repeats_needed;
  };
  if (trade_off) {
    fill(*trade_off);
  } else {
    fill(race);
  }
  return p;
}

std::vector<SelectedConfig> survivors(const ValidationResult& validation,
                                      std::optional<Prefer> prefer) {
  std::vector<std::size_t> order;
  if (validation.trade_off) {
    // By the preference's score (the winner first), ties in the selection's order.
    const auto& race = *validation.trade_off;
    const Prefer by = prefer.value_or(validation.prefer);
    std::vector<double> score(race.candidates.size(), 0.0);
    for (std::size_t i = 0; i < race.candidates.size(); ++i) {
      if (race.candidates[i].state != RaceState::survived) continue;
      score[i] = trade_off_score(race.candidates[i], by);
      order.push_back(i);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
    std::vector<SelectedConfig> out;
    for (const auto i : order) out.push_back(validation.candidates[i].config);
    return out;
  }
  for (std::size_t i = 0; i < validation.candidates.size(); ++i) {
    if (validation.race.candidates[i].state == RaceState::survived) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return validation.race.candidates[a].mean_log_ratio >
           validation.race.candidates[b].mean_log_ratio;
  });
  std::vector<SelectedConfig> out;
  for (const auto i : order) out.push_back(validation.candidates[i].config);
  return out;
}

std::string ablation_target_key(const std::string& step) {
  return "ablation_target:" + step;
}

std::vector<std::string> ablation_sequences(const studyfile::StudyFile& file,
                                            const studyfile::AblationStep& step) {
  if (!step.sequences.empty()) return step.sequences;
  std::vector<std::string> sequences;
  for (const auto& s : file.steps) {
    if (const auto* v = std::get_if<studyfile::ValidateStep>(&s)) sequences = v->sequences;
  }
  return sequences;
}

AblationResult collect_ablation(const studyfile::StudyFile& file,
                                const studyfile::AblationStep& step, storage::Storage& storage,
                                storage::StudyId study) {
  AblationResult result;
  result.name = step.name;
  result.sequences = ablation_sequences(file, step);
  result.done = step_done(storage, study, step.name);
  const auto stored = storage.study_value(study, ablation_target_key(step.name));
  if (!stored) return result;
  result.target_from = stored->value("from", "");
  const Config target = config_from_json(stored->at("config"));
  std::map<std::string, analysis::RaceRuns> runs;
  std::map<storage::TrialId, std::string> key_of;
  for (const auto& trial : storage.list_trials(study, step.name)) key_of[trial.id] = trial.key;
  storage::RunFilter filter;
  filter.step = step.name;
  for (const auto& run : storage.list_runs(study, filter)) {
    if (run.state != storage::RunState::finished || !run.result) continue;
    runs[key_of[run.trial]][{run.spec.sequence, run.spec.repeat}] = run.result->ate_rmse();
  }
  result.path = analysis::decide_ablation({}, target, result.sequences, step.repeats, step.alpha,
                                          runs, step.racing);
  return result;
}

}  // namespace slamtune::method
