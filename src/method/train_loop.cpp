#include "method/train_loop.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/input_error.hpp"
#include "core/random.hpp"
#include "method/objective.hpp"
#include "method/objective_values.hpp"
#include "method/pipeline.hpp"
#include "method/study_results.hpp"
#include "method/trial_run_summary.hpp"
#include "target/outcome.hpp"

namespace slamtune::method {

namespace {

// Trials asked ahead beyond the slots, at most: a grid of a million points is not written to
// storage at once (the workers only need the queue never to run dry).
constexpr std::size_t kMaxTrialsAhead = 1024;

bool all_finished(const std::vector<storage::RunRecord>& runs) {
  return std::ranges::all_of(
      runs, [](const auto& run) { return run.state == storage::RunState::finished; });
}

}  // namespace

TrainLoop::TrainLoop(TrainLoopInputs inputs, optim::Optimizer& optimizer)
    : in_(std::move(inputs)), optimizer_(optimizer) {
  in_.slots = std::max<std::size_t>(in_.slots, 1);
}

TrainTally TrainLoop::run() {
  ask_more();
  std::int64_t queued_since = queue();
  while (!pending_.empty()) {
    if (const auto refilled = tell_finished()) {
      queued_since += *refilled;
      continue;
    }
    // Nothing to tell yet: wait for a run (an older step: for the whole batch).
    const bool ran = in_.whole_batches
                         ? in_.executor->execute(in_.study, in_.step->name)
                         : in_.executor->advance(in_.study, in_.step->name, queued_since);
    if (!ran) throw PipelineCancelled();
    queued_since = 0;
  }
  return tally_;
}

std::size_t TrainLoop::window() const {
  if (in_.whole_batches) return in_.slots;
  const std::size_t ahead =
      std::min(optimizer_.proposals_independent_of_outcomes(), kMaxTrialsAhead);
  return std::max(in_.slots, std::min(pending_.size() + ahead, kMaxTrialsAhead));
}

bool TrainLoop::budget_allows() const {
  const auto& budget = in_.step->budget;
  if (in_.whole_batches) return !budget.spent(tally_.runs, tally_.seconds);
  // Before any run has a wall time, a time budget cannot price the runs out: no more than the
  // slots are asked (as the batch of the earlier loop was).
  if (budget.seconds && timed_runs_ == 0 && pending_.size() >= in_.slots) return false;
  // The pending runs will be spent, at the mean wall time of the runs so far.
  const double mean =
      timed_runs_ == 0 ? 0.0 : tally_.summed_seconds / static_cast<double>(timed_runs_);
  const double pending_seconds =
      static_cast<double>(pending_runs_) * mean / static_cast<double>(in_.slots);
  return !budget.spent(tally_.runs + pending_runs_, tally_.seconds + pending_seconds);
}

void TrainLoop::ask_more() {
  while (!optimizer_.finished() && pending_.size() < window() && budget_allows()) {
    // One at a time, so that the budget is checked before each trial as the sequential loop
    // did; an older step asked its whole batch in one call, and replays so.
    auto requests = optimizer_.ask(in_.whole_batches ? in_.slots : 1);
    if (requests.empty()) break;
    for (auto& request : requests) {
      Pending pending;
      pending.runs = static_cast<std::size_t>(std::max(request.fidelity.repeats, 1)) *
                     in_.step->repeats * in_.step->sequences.size();
      pending.request = std::move(request);
      pending_runs_ += pending.runs;
      pending_.push_back(std::move(pending));
    }
    if (in_.whole_batches) break;
  }
}

std::int64_t TrainLoop::queue() {
  const auto& step = *in_.step;
  std::vector<Pending*> asked;
  for (auto& pending : pending_)
    if (!pending.queued) asked.push_back(&pending);
  if (asked.empty()) return 0;
  // The asked trials are written, and their runs queued, in one storage call each (one round
  // trip on PostgreSQL), not a few per trial: with many workers and quick runs the driver's
  // per-trial round trips, not the runs, set the pace of a study (bench/driver_loop).
  std::vector<storage::TrialSpec> specs;
  specs.reserve(asked.size());
  for (const auto* pending : asked) {
    const auto& request = pending->request;
    const auto repeats = pending->runs / step.sequences.size();
    const nlohmann::json attributes = {
        {"optimizer_id", request.id},  {"group", request.group},
        {"stage", request.stage},      {"frames_fraction", request.fidelity.frames_fraction},
        {"repeats", repeats},          {"resource", request.fidelity.resource},
        {"confirms", request.confirms}};
    specs.push_back({step.name, request.config,
                     train_trial_key(static_cast<std::int64_t>(request.id)), attributes});
  }
  const std::vector<storage::TrialRecord> records = in_.storage->add_trials(in_.study, specs);
  std::vector<storage::TrialRuns> batches;
  batches.reserve(asked.size());
  std::int64_t queued_runs = 0;
  for (std::size_t i = 0; i < asked.size(); ++i) {
    Pending& pending = *asked[i];
    const auto& request = pending.request;
    if (config_key(records[i].config) != config_key(request.config)) {
      throw InputError(in_.file->path.string(), step.line,
                       fmt::format("storage holds another config for trial {} of '{}' (the "
                                   "study file changed since it started): use a new 'study:' "
                                   "name",
                                   request.id, step.name));
    }
    pending.record = records[i];
    pending.queued = true;
    if (const auto told = records[i].attributes.find(kToldAttribute);
        told != records[i].attributes.end())
      pending.told = told->get<std::size_t>();
    const std::size_t repeats = pending.runs / step.sequences.size();
    std::int64_t& earlier = earlier_runs_of_config_[config_key(request.config)];
    std::vector<storage::RunSpec> runs;
    for (const auto& sequence : step.sequences) {
      for (std::size_t r = 0; r < repeats; ++r) {
        const auto repeat = static_cast<std::int64_t>(r);
        runs.push_back(in_.run_spec(sequence, repeat,
                                    run_seed(in_.file->seed, "train", earlier + repeat),
                                    request.fidelity.frames_fraction));
      }
    }
    earlier += static_cast<std::int64_t>(repeats);
    queued_runs += static_cast<std::int64_t>(runs.size());
    batches.push_back({records[i].id, std::move(runs)});
  }
  in_.storage->enqueue_runs_of_trials(batches);
  return queued_runs;
}

std::vector<storage::TrialId> TrainLoop::tellable(
    const std::map<storage::TrialId, std::vector<storage::RunRecord>>& runs) const {
  const auto finished = [&](const Pending& pending) {
    const auto it = runs.find(pending.record.id);
    return it != runs.end() && all_finished(it->second);
  };
  std::vector<storage::TrialId> order;
  // Replaying: the trials in the order an earlier run of the step told them, while the next
  // one told is pending here (the asks replay, so it is once the tells before it are).
  for (std::size_t next = tally_.trials;; ++next) {
    const auto it = std::ranges::find_if(pending_, [&](const auto& p) { return p.told == next; });
    if (it == pending_.end() || !it->queued || !finished(*it)) break;
    order.push_back(it->record.id);
  }
  if (!order.empty()) return order;
  const bool replaying =
      std::ranges::any_of(pending_, [](const auto& p) { return p.told.has_value(); });
  if (replaying) {
    // A trial told later than the next position is pending, the next one is not: the asks did
    // not replay (trials are checked by config, so only the order can differ).
    const bool waiting =
        std::ranges::any_of(pending_, [&](const auto& p) { return p.told == tally_.trials; });
    if (waiting) return {};
    throw InputError(in_.file->path.string(), in_.step->line,
                     fmt::format("train '{}': the stored order of told trials does not replay "
                                 "(the study file changed since it started): use a new "
                                 "'study:' name",
                                 in_.step->name));
  }
  // Live: what has finished, in ask order; an older step waits for its whole batch.
  for (const auto& pending : pending_) {
    if (!pending.queued) continue;
    if (finished(pending)) {
      order.push_back(pending.record.id);
    } else if (in_.whole_batches) {
      return {};
    }
  }
  return order;
}

TrainLoop::Told TrainLoop::score(const Pending& pending,
                                 const std::vector<storage::RunRecord>& runs) const {
  const auto& step = *in_.step;
  std::vector<SequenceScore> scores;
  std::string cause;
  for (const auto& sequence : step.sequences) {
    SequenceScore score{sequence, {}};
    for (const auto& run : runs) {
      if (run.spec.sequence != sequence || !run.result) continue;
      score.ates.push_back(run.result->ate_rmse());
      if (!run.result->ate_rmse() && cause.empty()) {
        cause = fmt::format("{} on {}: {}", target::to_string(run.result->outcome), sequence,
                            run.result->cause);
      }
    }
    scores.push_back(std::move(score));
  }
  Told told;
  told.runs = runs.size();
  for (const auto& run : runs) {
    if (!run.result) continue;
    ++told.timed_runs;
    told.wall_seconds += run.result->wall_seconds;
  }
  // Stored with the trial, so readers of the step need not read its runs.
  TrialRunSummaryBuilder summary;
  for (const auto& run : runs) summary.add(run);
  nlohmann::json attributes = pending.record.attributes;
  const auto finished = summary.finish(step.sequences);
  attributes[kRunsSummaryAttribute] = summary_json(finished);
  const auto objective = training_objective(scores, in_.default_means);
  // Several objectives (issue 34): the trial's accuracy and what its runs cost, and the
  // constraints' violation; the stored value stays the accuracy.
  const std::size_t objectives = in_.file->objective_count();
  std::string missing;
  const auto several =
      objectives > 1 && objective.value
          ? trial_objectives(*in_.file->objectives, *objective.value, finished, missing)
          : std::nullopt;
  if (objective.value && objectives > 1 && !several) {
    told.change = {pending.record.id, storage::TrialState::failed, std::nullopt,
                   std::move(attributes)};
    told.outcome = optim::Outcome::failure(missing);
  } else if (objective.value) {
    told.change = {pending.record.id, storage::TrialState::complete, objective.value,
                   std::move(attributes)};
    told.outcome = several ? optim::Outcome::of_objectives(several->values, several->violation)
                           : optim::Outcome::success(*objective.value);
  } else {
    told.change = {pending.record.id, storage::TrialState::failed, std::nullopt,
                   std::move(attributes)};
    told.outcome = optim::Outcome::failure(cause.empty() ? objective.failure : cause);
  }
  return told;
}

std::optional<std::int64_t> TrainLoop::tell_finished() {
  std::vector<storage::TrialId> ids;
  for (const auto& pending : pending_)
    if (pending.queued) ids.push_back(pending.record.id);
  std::map<storage::TrialId, std::vector<storage::RunRecord>> runs_by_trial;
  for (auto& run : in_.storage->runs_of_trials(in_.study, ids))
    runs_by_trial[run.trial].push_back(std::move(run));
  const auto order = tellable(runs_by_trial);
  if (order.empty()) return std::nullopt;

  const auto pending_of = [&](storage::TrialId id) {
    return std::ranges::find_if(pending_, [&](const auto& p) { return p.record.id == id; });
  };
  // Results are told after the states (with their position in the telling order) are stored,
  // in one write, so that a resumed step finds every trial it tells.
  std::vector<Told> told;
  std::vector<storage::TrialStateChange> changes;
  for (std::size_t k = 0; k < order.size(); ++k) {
    told.push_back(score(*pending_of(order[k]), runs_by_trial[order[k]]));
    (*told.back().change.attributes)[kToldAttribute] = tally_.trials + k;
    changes.push_back(told.back().change);
  }
  in_.storage->set_trial_states(changes);

  const std::size_t every = std::max<std::size_t>(in_.slots * 5, 10);
  const std::size_t trials_before = tally_.trials;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto it = pending_of(order[k]);
    const optim::TrialId request = it->request.id;
    pending_runs_ -= it->runs;
    pending_.erase(it);
    tally_.runs += told[k].runs;
    tally_.summed_seconds += told[k].wall_seconds;
    tally_.seconds += told[k].wall_seconds / static_cast<double>(in_.slots);
    timed_runs_ += told[k].timed_runs;
    ++tally_.trials;
    optimizer_.tell(request, told[k].outcome);
    record_incumbent();
    // The freed slot is asked for at once: the workers never wait for the rest of a batch.
    if (!in_.whole_batches) ask_more();
  }
  if (in_.whole_batches && pending_.empty()) ask_more();
  // Once per pass, not once per change: the list is the whole curve.
  if (incumbent_changed_)
    in_.storage->set_study_value(in_.study, incumbents_key(in_.step->name), incumbents_);
  incumbent_changed_ = false;
  if (trials_before / every != tally_.trials / every) {
    in_.say(fmt::format("[{}] {} trials, {} runs, {}, incumbent {}\n", in_.step->name,
                        tally_.trials, tally_.runs, time_text(), incumbent_text()));
  }
  return queue();
}

void TrainLoop::record_incumbent() {
  // Estimates live as long as the optimiser, so the pointer names the config.
  const auto* incumbent = optimizer_.incumbent();
  if (!incumbent || (incumbent == last_incumbent_ && incumbent->mean() == last_incumbent_mean_))
    return;
  last_incumbent_ = incumbent;
  last_incumbent_mean_ = incumbent->mean();
  incumbents_.push_back({{"runs", tally_.runs},
                         {"trials", tally_.trials},
                         {"config", to_json(incumbent->config)},
                         {"mean", incumbent->mean()},
                         {"config_runs", incumbent->runs}});
  incumbent_changed_ = true;
}

std::string TrainLoop::time_text() const {
  if (in_.slots <= 1)
    return fmt::format("{:.0f} s of run time summed over the runs", tally_.summed_seconds);
  return fmt::format(
      "{:.0f} s of run time summed over the runs ({:.0f} s with {} in parallel, "
      "as the time budget counts it)",
      tally_.summed_seconds, tally_.seconds, in_.slots);
}

std::string TrainLoop::incumbent_text() const {
  const auto* incumbent = optimizer_.incumbent();
  return incumbent ? fmt::format("{:.5f} ({} runs)", incumbent->mean(), incumbent->runs)
                   : std::string("-");
}

}  // namespace slamtune::method
