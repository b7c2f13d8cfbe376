// The SQLite side of Storage's "reads for dashboards": aggregate queries over the indexes of
// kDashboardIndexes (sqlite_storage.cpp), so a page of a study of 300,000 runs reads a few
// index ranges and at most a page of wide rows.
#include <fmt/format.h>

#include <algorithm>
#include <future>
#include <map>
#include <utility>
#include <vector>

#include "storage/sqlite_rows.hpp"
#include "storage/sqlite_storage.hpp"
#include "target/outcome.hpp"

namespace slamtune::storage {
namespace {

using sqlite::ReadTransaction;
using sqlite::Statement;

// A failure is every outcome but ok and interrupted (target::is_failure); `r` names the runs
// table ("" or "r.").
std::string failed(std::string_view r) {
  return fmt::format("({0}state='finished' AND {0}outcome NOT IN ('ok','interrupted'))", r);
}

constexpr const char* kTrialColumnsT =
    "t.id, t.study_id, t.number, t.step, t.key, t.config, t.state, t.objective, t.attributes";

// The WHERE clause of a trial query; ?1 study, ?2 step, ?3 state, ?4 config text. A filter
// that is not asked for becomes "?N IS NULL" (always true, and every parameter is still there
// to bind) rather than "(?N IS NULL OR column=?N)", which would keep SQLite off the indexes.
std::string trial_filter(const TrialQuery& query) {
  return fmt::format(
      " WHERE t.study_id=?1 AND {} AND {} AND {}", query.step ? "t.step=?2" : "?2 IS NULL",
      query.state ? "t.state=?3" : "?3 IS NULL",
      query.config_contains.empty() ? "?4 = ''"
                                    : "(instr(t.config, ?4) > 0 OR instr(t.key, ?4) > 0)");
}

void bind_trial_filter(Statement& s, StudyId study, const TrialQuery& query) {
  s.bind(1, study).bind(2, query.step);
  if (query.state) {
    s.bind(3, to_string(*query.state));
  } else {
    s.bind_null(3);
  }
  s.bind(4, query.config_contains);
}

// Ties always go by number in the sort's direction, so that the indexes
// (study_id, [step,] objective, number) and (study_id, state, number) give the order as they are.
std::string order_by(const TrialQuery& query) {
  const char* d = query.descending ? "DESC" : "ASC";
  switch (query.sort) {
    case TrialSort::number:
      return fmt::format("t.number {}", d);
    case TrialSort::objective:
      return fmt::format("t.objective {0}, t.number {0}", d);
    case TrialSort::state:
      return fmt::format("t.state {0}, t.number {0}", d);
    case TrialSort::finished_at:
      return fmt::format("coalesce(p.last_finished, 0) {0}, t.number {0}", d);
  }
  return "t.number";
}

}  // namespace

std::vector<StepSummary> SqliteStorage::step_summaries(StudyId study) {
  std::lock_guard lock(mutex_);
  // Two passes: the trials grouped by step, then the runs, each counted for its trial's step
  // (runs_by_study_trial holds every run column read). The trials' pass runs on a second
  // connection of its own while this one makes the runs' pass. (Each pass reads its own snapshot: a
  // trial added between them shows in neither's totals or in both, and its runs are left out until
  // the next call; a file that cannot be opened twice, ":memory:", makes the passes in turn.)
  const auto trial_pass = [&](sqlite::Connection& connection) {
    ReadTransaction snapshot(connection);
    // Through trials_by_step: its rows come in number order, so the table rows it points at
    // are read in the file's order. SQLite's own choice, trials_by_step_objective, points at
    // them in the order of their objectives, a random read each: 4.5 s against 0.96 s for a
    // step of a million trials with distinct objectives (bench/read_scale.sh).
    Statement trials(connection, fmt::format("SELECT step, count(*), min(objective), "
                                             "max(created_at), min(number) FROM trials{} WHERE "
                                             "study_id=?1 GROUP BY step ORDER BY min(number)",
                                             indexed_by("trials_by_step")));
    trials.bind(1, study);
    std::vector<StepSummary> steps;
    while (trials.step()) {
      StepSummary s;
      s.step = trials.text(0);
      s.trials = trials.int64(1);
      s.best_objective = trials.optional_real(2);
      s.last_activity_at = trials.real(3);
      steps.push_back(std::move(s));
    }
    return steps;
  };
  // The runs' pass groups in C++, not with GROUP BY: SQLite sorts a million runs to group them
  // by step (or by state), 1.9 s of a study's 2 s status, where reading them in the order of
  // runs_by_study_trial (by trial id, every column read in the index) takes 0.3 s. Each run
  // finds its trial's step by walking the trials' ids, sorted, alongside.
  const auto run_pass = [&](sqlite::Connection& connection) {
    ReadTransaction snapshot(connection);
    std::vector<std::string> step_names;
    std::vector<std::pair<TrialId, std::size_t>> step_of_trial;  // (trial id, step_names index)
    {
      // trials_by_step gives the trials step by step, so the map is consulted once per step.
      std::map<std::string, std::size_t, std::less<>> index_of;
      std::size_t last = 0;
      Statement trials(connection, fmt::format("SELECT id, step FROM trials{} WHERE study_id=?1",
                                               indexed_by("trials_by_step")));
      trials.bind(1, study);
      while (trials.step()) {
        const std::string_view step = trials.text_view(1);
        if (step_names.empty() || step_names[last] != step) {
          auto found = index_of.find(step);
          if (found == index_of.end()) {
            found = index_of.emplace(std::string(step), step_names.size()).first;
            step_names.emplace_back(step);
          }
          last = found->second;
        }
        step_of_trial.emplace_back(trials.int64(0), last);
      }
    }
    std::sort(step_of_trial.begin(), step_of_trial.end());
    std::vector<StepSummary> of_step(step_names.size());  // only the run fields are filled
    Statement runs(connection, fmt::format("SELECT trial_id, state, outcome, queued_at, "
                                           "started_at, finished_at FROM runs{} WHERE "
                                           "study_id=?1 ORDER BY trial_id",
                                           indexed_by("runs_by_study_trial")));
    runs.bind(1, study);
    auto trial = step_of_trial.begin();
    while (runs.step()) {
      const TrialId id = runs.int64(0);
      while (trial != step_of_trial.end() && trial->first < id) ++trial;
      // A trial added after the trials were read: its runs wait for the next call.
      if (trial == step_of_trial.end() || trial->first != id) continue;
      StepSummary& summary = of_step[trial->second];
      const std::string_view state = runs.text_view(1);
      if (state == "queued" || state == "interrupted") {
        ++summary.queued;
      } else if (state == "running") {
        ++summary.running;
      } else if (state == "finished") {
        ++summary.finished;
        // As failed() says in SQL: a word that is no outcome counts as a failure too.
        if (!runs.is_null(2)) {
          const auto outcome = target::parse_outcome(runs.text_view(2));
          if (!outcome || target::is_failure(*outcome)) ++summary.failed;
        }
      }
      const double queued_at = runs.real(3), started_at = runs.real(4), finished_at = runs.real(5);
      if (started_at > 0 &&
          (summary.first_started_at == 0 || started_at < summary.first_started_at))
        summary.first_started_at = started_at;
      summary.last_finished_at = std::max(summary.last_finished_at, finished_at);
      summary.last_activity_at =
          std::max({summary.last_activity_at, queued_at, started_at, finished_at});
    }
    std::map<std::string, StepSummary> by_name;
    for (std::size_t i = 0; i < step_names.size(); ++i)
      by_name.emplace(std::move(step_names[i]), std::move(of_step[i]));
    return by_name;
  };
  std::vector<StepSummary> steps;
  std::map<std::string, StepSummary> runs_of_step;
  if (path_ == ":memory:") {
    steps = trial_pass(db_);
    runs_of_step = run_pass(db_);
  } else {
    auto trials = std::async(std::launch::async, [&] {
      sqlite::Connection other(path_, sqlite::Access::read_only);
      other.exec(sqlite::kMapTheFile);
      return trial_pass(other);
    });
    runs_of_step = run_pass(db_);
    steps = trials.get();
  }
  for (auto& s : steps) {
    const auto it = runs_of_step.find(s.step);
    if (it == runs_of_step.end()) continue;
    const StepSummary& r = it->second;
    s.queued = r.queued;
    s.running = r.running;
    s.finished = r.finished;
    s.failed = r.failed;
    s.first_started_at = r.first_started_at;
    s.last_finished_at = r.last_finished_at;
    s.last_activity_at = std::max(s.last_activity_at, r.last_activity_at);
  }
  return steps;
}

std::vector<FailureCause> SqliteStorage::failure_causes(StudyId study,
                                                        std::optional<std::string> step,
                                                        std::int64_t limit) {
  std::lock_guard lock(mutex_);
  Statement select(db_, fmt::format(R"sql(
SELECT r.outcome, coalesce(r.cause, ''), count(*), max(r.finished_at)
FROM runs r{2}
WHERE r.study_id=?1 AND {1} AND {0}
GROUP BY r.outcome, coalesce(r.cause, '') ORDER BY count(*) DESC, max(r.finished_at) DESC
LIMIT ?3)sql",
                                    failed("r."), step ? "t.step=?2" : "?2 IS NULL",
                                    // The join only when a step is asked for.
                                    step ? " JOIN trials t ON t.id = r.trial_id" : ""));
  select.bind(1, study).bind(2, step).bind(3, limit);
  std::vector<FailureCause> causes;
  while (select.step()) {
    FailureCause c;
    c.outcome = target::parse_outcome(select.text(0)).value_or(target::Outcome::crashed);
    c.cause = select.text(1);
    c.runs = select.int64(2);
    c.last_finished_at = select.real(3);
    causes.push_back(std::move(c));
  }
  return causes;
}

TrialPage SqliteStorage::trial_page(StudyId study, const TrialQuery& query) {
  std::lock_guard lock(mutex_);
  ReadTransaction snapshot(db_);
  TrialPage page;
  Statement total(db_, "SELECT count(*) FROM trials t" + trial_filter(query));
  bind_trial_filter(total, study, query);
  total.step();
  page.total = total.int64(0);

  // The page's ids first: the sort carries two columns per trial, not its config text. Only
  // the finished_at order needs every trial's latest run, grouped from the index.
  const bool by_finish = query.sort == TrialSort::finished_at;
  const auto select_ids = [&](const std::string& extra, std::int64_t limit, std::int64_t offset,
                              std::vector<TrialId>& out) {
    const std::string sql = fmt::format(
        "{}SELECT t.id FROM trials t{}{}{} ORDER BY {} LIMIT ?5 OFFSET ?6",
        by_finish ? "WITH p AS (SELECT trial_id, max(finished_at) AS last_finished FROM runs" +
                        indexed_by("runs_by_study_trial") + " WHERE study_id=?1 GROUP BY trial_id) "
                  : std::string(),
        by_finish ? " LEFT JOIN p ON p.trial_id = t.id" : "", trial_filter(query), extra,
        order_by(query));
    Statement ids(db_, sql);
    bind_trial_filter(ids, study, query);
    ids.bind(5, limit).bind(6, offset);
    while (ids.step()) out.push_back(ids.int64(0));
  };
  std::vector<TrialId> page_ids;
  if (query.sort != TrialSort::objective) {
    select_ids("", query.limit, query.offset, page_ids);
  } else {
    // Trials without an objective come last in both directions: the ones with an objective in
    // index order, then the others by number (two index ranges instead of a sort of them all).
    Statement with_objective(
        db_, "SELECT count(*) FROM trials t" + trial_filter(query) + " AND t.objective NOT NULL");
    bind_trial_filter(with_objective, study, query);
    with_objective.step();
    const std::int64_t ranked = with_objective.int64(0);
    if (query.offset < ranked) {
      select_ids(" AND t.objective NOT NULL", query.limit, query.offset, page_ids);
    }
    const auto left = query.limit - static_cast<std::int64_t>(page_ids.size());
    if (left > 0) {
      select_ids(" AND t.objective IS NULL", left, std::max<std::int64_t>(0, query.offset - ranked),
                 page_ids);
    }
  }

  Statement row(db_, std::string("SELECT ") + kTrialColumnsT + " FROM trials t WHERE t.id=?");
  // Not by study_id: left to itself the planner may walk runs_by_finish from the latest run
  // down to the trial's (all runs of the study for an early trial).
  // Trial ids are unique across studies: trial_id alone picks runs_by_trial (schema v1).
  Statement counts(db_, fmt::format(R"sql(
SELECT count(*), total(state IN ('queued','interrupted')), total(state='running'),
       total(state='finished'), total({0}), coalesce(max(finished_at), 0)
FROM runs WHERE trial_id=?)sql",
                                    failed("")));
  for (const TrialId id : page_ids) {
    row.reset();
    row.bind(1, id);
    if (!row.step()) continue;
    TrialRow r;
    r.trial = sqlite_rows::read_trial(row);
    counts.reset();
    counts.bind(1, id);
    counts.step();
    r.runs = counts.int64(0);
    r.queued = static_cast<std::int64_t>(counts.real(1));
    r.running = static_cast<std::int64_t>(counts.real(2));
    r.finished = static_cast<std::int64_t>(counts.real(3));
    r.failed = static_cast<std::int64_t>(counts.real(4));
    r.last_finished_at = counts.real(5);
    page.rows.push_back(std::move(r));
  }
  return page;
}

std::optional<TrialRecord> SqliteStorage::trial_by_number(StudyId study, std::int64_t number) {
  std::lock_guard lock(mutex_);
  Statement select(db_, std::string("SELECT ") + kTrialColumnsT +
                            " FROM trials t WHERE t.study_id=? AND t.number=?");
  select.bind(1, study).bind(2, number);
  if (!select.step()) return std::nullopt;
  return sqlite_rows::read_trial(select);
}

std::vector<WorkerRow> SqliteStorage::list_workers(StudyId study, std::int64_t limit) {
  std::lock_guard lock(mutex_);
  Statement select(db_, fmt::format(R"sql(
SELECT w.id, w.host, w.pid, w.started_at, w.heartbeat_at, w.stopped_at,
       (SELECT count(*) FROM runs r{0} WHERE r.worker_id=w.id AND r.state='running'),
       (SELECT count(*) FROM runs r{0} WHERE r.worker_id=w.id AND r.state='finished'), w.job_id
FROM workers w WHERE w.study_id=? ORDER BY w.id DESC LIMIT ?)sql",
                                    indexed_by("runs_by_worker")));
  select.bind(1, study).bind(2, limit);
  std::vector<WorkerRow> workers;
  while (select.step()) {
    WorkerRow w;
    w.worker = WorkerInfo{select.int64(0), select.text(1), select.int64(2),
                          select.text(8),  select.real(3), select.real(4)};
    w.stopped_at = select.optional_real(5);
    w.running = select.int64(6);
    w.finished = select.int64(7);
    workers.push_back(std::move(w));
  }
  return workers;
}

std::string SqliteStorage::change_token(StudyId study) {
  std::lock_guard lock(mutex_);
  ReadTransaction snapshot(db_);
  std::string token;
  // Trials: a new one raises max(id); a state or objective change moves its state's count or
  // objective sum (one pass over the covering index trials_by_state, no table rows).
  Statement trials(db_, "SELECT state, count(*), count(objective), total(objective) FROM trials" +
                            indexed_by("trials_by_state") +
                            " WHERE study_id=?1 GROUP BY state ORDER BY state");
  trials.bind(1, study);
  while (trials.step()) {
    token += fmt::format("{}={}:{}:{:.17g}|", trials.text(0), trials.int64(1), trials.int64(2),
                         trials.real(3));
  }
  // Runs, each from an index in O(log n) or over the runs waiting or running only: a queued run
  // raises max(id), a claim max(started_at), a finish max(finished_at); a re-queue or an
  // interrupt moves the counts of queued, running and interrupted runs. Finished runs are never
  // counted (they are most of a large study's runs).
  Statement runs(db_, R"sql(
SELECT (SELECT coalesce(max(id), 0) FROM runs WHERE study_id=?1),
       (SELECT coalesce(max(started_at), 0) FROM runs WHERE study_id=?1),
       (SELECT coalesce(max(finished_at), 0) FROM runs WHERE study_id=?1),
       (SELECT count(*) FROM runs WHERE study_id=?1 AND state='queued'),
       (SELECT count(*) FROM runs WHERE study_id=?1 AND state='running'),
       (SELECT count(*) FROM runs WHERE study_id=?1 AND state='interrupted'),
       (SELECT coalesce(max(id), 0) FROM trials WHERE study_id=?1),
       (SELECT count(*) FROM study_values WHERE study_id=?1),
       (SELECT total(length(value)) FROM study_values WHERE study_id=?1))sql");
  runs.bind(1, study);
  runs.step();
  token += fmt::format("r{}|s{:.6f}|f{:.6f}|q{}|u{}|i{}|t{}|v{}:{:.0f}", runs.int64(0),
                       runs.real(1), runs.real(2), runs.int64(3), runs.int64(4), runs.int64(5),
                       runs.int64(6), runs.int64(7), runs.real(8));
  return token;
}

}  // namespace slamtune::storage
