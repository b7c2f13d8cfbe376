// The PostgreSQL side of Storage's "reads for dashboards" (the same answers as the SQLite
// side, sqlite_dashboard_reads.cpp): aggregates over the runs' indexes, a page of wide rows at
// most, and runs visited in pages by id (keyset), so neither side holds a whole large study.
#include <fmt/format.h>

#include <pqxx/pqxx>

#include "storage/postgres_rows.hpp"
#include "storage/postgres_storage.hpp"
#include "storage/postgres_transact.hpp"

namespace slamtune::storage {
namespace {

using postgres_rows::real;
using postgres_rows::text;

// A failure is every outcome but ok and interrupted (target::is_failure); `r` names the table.
std::string failed(std::string_view r) {
  return fmt::format("({0}state='finished' AND {0}outcome NOT IN ('ok','interrupted'))", r);
}

constexpr const char* kTrialColumnsT =
    "t.id, t.study_id, t.number, t.step, t.key, t.config, t.state, t.objective, t.attributes";

// $1 study, $2 step, $3 state, $4 config text; a filter not asked for is left out.
std::string trial_filter(const TrialQuery& query) {
  return fmt::format(
      " WHERE t.study_id=$1{}{}{}", query.step ? " AND t.step=$2" : " AND $2::text IS NULL",
      query.state ? " AND t.state=$3" : " AND $3::text IS NULL",
      query.config_contains.empty() ? " AND $4::text = ''"
                                    : " AND (strpos(t.config, $4) > 0 OR strpos(t.key, $4) > 0)");
}

std::optional<std::string> state_word(const TrialQuery& query) {
  if (!query.state) return std::nullopt;
  return std::string(to_string(*query.state));
}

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

std::vector<StepSummary> PostgresStorage::step_summaries(StudyId study) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::work>("summarising steps", [&](pqxx::transaction_base& tx, bool) {
    std::vector<StepSummary> steps;
    // Runs are summed by step directly (a step's counts are sums over its trials anyway), not
    // grouped by trial first: at 1,000,000 trials the per-trial groups were most of the time.
    // The join reads every run of the study once; the memory lets its hash of the trials stay
    // in memory instead of spilling to disk in batches (the server's default is 4 MB).
    // MATERIALIZED: each CTE runs once. The planner guesses one step, joins the two with a
    // nested loop and, inlined, would read the runs again for every step (4.1 s instead of
    // 1.9 s for three steps of 1,000,000 runs).
    tx.exec("SET LOCAL work_mem TO '256MB'");
    for (const auto& row : tx.exec_params(fmt::format(R"sql(
WITH run_steps AS MATERIALIZED (
  SELECT r.step,
         count(*) FILTER (WHERE r.state IN ('queued','interrupted')) AS queued,
         count(*) FILTER (WHERE r.state='running') AS running,
         count(*) FILTER (WHERE r.state='finished') AS finished,
         count(*) FILTER (WHERE {0}) AS failed,
         min(CASE WHEN r.started_at > 0 THEN r.started_at END) AS first_started,
         max(r.finished_at) AS last_finished,
         max(greatest(r.queued_at, r.started_at, r.finished_at)) AS last_activity
  FROM runs r WHERE r.study_id=$1 GROUP BY r.step),
trial_steps AS MATERIALIZED (
  SELECT step, count(*) AS trials, min(objective) AS best, max(created_at) AS last_created,
         min(number) AS first_number
  FROM trials WHERE study_id=$1 GROUP BY step)
SELECT s.step, s.trials, coalesce(r.queued, 0), coalesce(r.running, 0), coalesce(r.finished, 0),
       coalesce(r.failed, 0), s.best, coalesce(r.first_started, 0), coalesce(r.last_finished, 0),
       greatest(coalesce(r.last_activity, 0), s.last_created), s.first_number
FROM trial_steps s LEFT JOIN run_steps r ON r.step = s.step ORDER BY s.first_number)sql",
                                                      failed("r.")),
                                          study)) {
      StepSummary s;
      s.step = text(row[0]);
      s.trials = row[1].as<std::int64_t>();
      s.queued = row[2].as<std::int64_t>();
      s.running = row[3].as<std::int64_t>();
      s.finished = row[4].as<std::int64_t>();
      s.failed = row[5].as<std::int64_t>();
      if (!row[6].is_null()) s.best_objective = postgres_rows::number(row[6]);
      s.first_started_at = real(row[7]);
      s.last_finished_at = real(row[8]);
      s.last_activity_at = real(row[9]);
      steps.push_back(std::move(s));
    }
    return steps;
  });
}

std::vector<FailureCause> PostgresStorage::failure_causes(StudyId study,
                                                          std::optional<std::string> step,
                                                          std::int64_t limit) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>(
      "reading failure causes", [&](pqxx::transaction_base& tx, bool) {
        std::vector<FailureCause> causes;
        for (const auto& row : tx.exec_params(
                 fmt::format(R"sql(
SELECT r.outcome, coalesce(r.cause, ''), count(*), max(r.finished_at)
FROM runs r
WHERE r.study_id=$1 AND {1} AND {0}
GROUP BY r.outcome, coalesce(r.cause, '') ORDER BY count(*) DESC, max(r.finished_at) DESC
LIMIT $3)sql",
                             failed("r."),
                             step ? postgres_rows::runs_of_step("$2") : "$2::text IS NULL"),
                 study, step, limit)) {
          FailureCause c;
          c.outcome = target::parse_outcome(text(row[0])).value_or(target::Outcome::crashed);
          c.cause = text(row[1]);
          c.runs = row[2].as<std::int64_t>();
          c.last_finished_at = real(row[3]);
          causes.push_back(std::move(c));
        }
        return causes;
      });
}

TrialPage PostgresStorage::trial_page(StudyId study, const TrialQuery& query) {
  std::lock_guard lock(mutex_);
  const auto state = state_word(query);
  // One snapshot for the count and the page (REPEATABLE READ).
  return transact<pqxx::transaction<pqxx::isolation_level::repeatable_read>>(
      "reading a page of trials", [&](pqxx::transaction_base& tx, bool) {
        TrialPage page;
        page.total = tx.exec_params1("SELECT count(*) FROM trials t" + trial_filter(query), study,
                                     query.step, state, query.config_contains)[0]
                         .as<std::int64_t>();
        const bool by_finish = query.sort == TrialSort::finished_at;
        const auto select_ids = [&](const std::string& extra, std::int64_t limit,
                                    std::int64_t offset, std::vector<TrialId>& out) {
          const std::string sql = fmt::format(
              "{}SELECT t.id FROM trials t{}{}{} ORDER BY {} LIMIT $5 OFFSET $6",
              by_finish ? "WITH p AS (SELECT trial_id, max(finished_at) AS last_finished FROM "
                          "runs WHERE study_id=$1 GROUP BY trial_id) "
                        : "",
              by_finish ? " LEFT JOIN p ON p.trial_id = t.id" : "", trial_filter(query), extra,
              order_by(query));
          for (const auto& row :
               tx.exec_params(sql, study, query.step, state, query.config_contains, limit, offset))
            out.push_back(row[0].as<std::int64_t>());
        };
        std::vector<TrialId> ids;
        if (query.sort != TrialSort::objective) {
          select_ids("", query.limit, query.offset, ids);
        } else {
          // Trials without an objective come last in both directions.
          const auto ranked =
              tx.exec_params1("SELECT count(*) FROM trials t" + trial_filter(query) +
                                  " AND t.objective IS NOT NULL",
                              study, query.step, state, query.config_contains)[0]
                  .as<std::int64_t>();
          if (query.offset < ranked)
            select_ids(" AND t.objective IS NOT NULL", query.limit, query.offset, ids);
          const auto left = query.limit - static_cast<std::int64_t>(ids.size());
          if (left > 0)
            select_ids(" AND t.objective IS NULL", left,
                       std::max<std::int64_t>(0, query.offset - ranked), ids);
        }
        for (const TrialId id : ids) {
          const auto rows = tx.exec_params(
              std::string("SELECT ") + kTrialColumnsT + " FROM trials t WHERE t.id=$1", id);
          if (rows.empty()) continue;
          TrialRow r;
          r.trial = postgres_rows::read_trial(rows[0]);
          const auto counts = tx.exec_params1(
              fmt::format("SELECT count(*), count(*) FILTER (WHERE state IN "
                          "('queued','interrupted')), count(*) FILTER (WHERE state='running'), "
                          "count(*) FILTER (WHERE state='finished'), count(*) FILTER (WHERE {}), "
                          "coalesce(max(finished_at), 0) FROM runs WHERE trial_id=$1",
                          failed("")),
              id);
          r.runs = counts[0].as<std::int64_t>();
          r.queued = counts[1].as<std::int64_t>();
          r.running = counts[2].as<std::int64_t>();
          r.finished = counts[3].as<std::int64_t>();
          r.failed = counts[4].as<std::int64_t>();
          r.last_finished_at = real(counts[5]);
          page.rows.push_back(std::move(r));
        }
        return page;
      });
}

std::optional<TrialRecord> PostgresStorage::trial_by_number(StudyId study, std::int64_t number) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>(
      "reading a trial", [&](pqxx::transaction_base& tx, bool) -> std::optional<TrialRecord> {
        const auto rows = tx.exec_params(std::string("SELECT ") + kTrialColumnsT +
                                             " FROM trials t WHERE t.study_id=$1 AND t.number=$2",
                                         study, number);
        if (rows.empty()) return std::nullopt;
        return postgres_rows::read_trial(rows[0]);
      });
}

std::string PostgresStorage::change_token(StudyId study) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::transaction<pqxx::isolation_level::repeatable_read>>(
      "reading the change token", [&](pqxx::transaction_base& tx, bool) {
        std::string token;
        for (const auto& row : tx.exec_params(
                 "SELECT state, count(*), count(objective), coalesce(sum(objective), 0) FROM "
                 "trials WHERE study_id=$1 GROUP BY state ORDER BY state",
                 study))
          token += fmt::format("{}={}:{}:{:.17g}|", text(row[0]), row[1].as<std::int64_t>(),
                               row[2].as<std::int64_t>(), real(row[3]));
        const auto r = tx.exec_params1(R"sql(
SELECT (SELECT coalesce(max(id), 0) FROM runs WHERE study_id=$1),
       (SELECT coalesce(max(started_at), 0) FROM runs WHERE study_id=$1),
       (SELECT coalesce(max(finished_at), 0) FROM runs WHERE study_id=$1),
       (SELECT count(*) FROM runs WHERE study_id=$1 AND state='queued'),
       (SELECT count(*) FROM runs WHERE study_id=$1 AND state='running'),
       (SELECT count(*) FROM runs WHERE study_id=$1 AND state='interrupted'),
       (SELECT coalesce(max(id), 0) FROM trials WHERE study_id=$1),
       (SELECT count(*) FROM study_values WHERE study_id=$1),
       (SELECT coalesce(sum(length(value)), 0) FROM study_values WHERE study_id=$1))sql",
                                       study);
        token += fmt::format("r{}|s{:.6f}|f{:.6f}|q{}|u{}|i{}|t{}|v{}:{}", text(r[0]), real(r[1]),
                             real(r[2]), text(r[3]), text(r[4]), text(r[5]), text(r[6]), text(r[7]),
                             text(r[8]));
        return token;
      });
}

void PostgresStorage::visit_runs(StudyId study, const RunFilter& filter,
                                 const std::function<void(RunRecord&&)>& visit) {
  std::lock_guard lock(mutex_);
  const std::optional<std::string> state =
      filter.state ? std::optional<std::string>(std::string(to_string(*filter.state)))
                   : std::nullopt;
  // Pages of 10,000 by id: memory stays at a page whatever the study's size.
  constexpr std::int64_t kPage = 10'000;
  std::int64_t after = 0;
  for (;;) {
    const auto rows =
        transact<pqxx::nontransaction>("listing runs", [&](pqxx::transaction_base& tx, bool) {
          return tx.exec_params(
              fmt::format("SELECT {} FROM runs r WHERE {} AND r.id > $5 ORDER BY r.id LIMIT $6",
                          postgres_rows::kRunColumns, postgres_rows::run_filter_conditions(filter)),
              study, filter.trial, filter.step, state, after, kPage);
        });
    for (const auto& row : rows) {
      RunRecord run = postgres_rows::read_run(row);
      after = run.id;
      visit(std::move(run));
    }
    if (static_cast<std::int64_t>(rows.size()) < kPage) break;
  }
}

}  // namespace slamtune::storage
