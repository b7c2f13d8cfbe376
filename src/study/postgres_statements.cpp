#include "study/postgres_statements.hpp"

#include <fmt/format.h>

#include <string>

#include "study/postgres_rows.hpp"
#include "study/postgres_transact.hpp"

namespace slamtune::study {

PostgresConnection::PostgresConnection(const std::string& conninfo) : connection(conninfo) {
  postgres_statements::prepare_all(connection);
}

namespace postgres_statements {

namespace {

// One UPDATE of the picked rows, committed on its own: a round trip per claim, not four
// (BEGIN ... COMMIT). ARRAY(...) makes the pick an init plan, run once: the planner may not
// turn it into a join that reads more queued rows than the limit. The pick reads runs_queued,
// the partial index of queued runs by id.
std::string claim_statement(const char* pick) {
  return fmt::format(
      "UPDATE runs r SET state='running', worker_id=$2, attempts=r.attempts+1, started_at={}, "
      "claim_token=$3 WHERE r.id = ANY(ARRAY({})) RETURNING {}",
      kNow, pick, postgres_rows::kRunColumns);
}

// set_config(..., true) lasts until the end of the statement's own transaction, which commits
// with it: one round trip for a durable result, where SET LOCAL needs a transaction block
// (BEGIN, SET, UPDATE, COMMIT). It sits in the WHERE clause so that it runs with the update.
std::string result_statement(const char* finished_at, bool durable) {
  return fmt::format(
      "UPDATE runs SET state=$1, finished_at={}, outcome=$2, cause=$3, exit_code=$4, signal=$5, "
      "metrics=$6, wall_seconds=$7, cpu_seconds=$8, peak_rss_kb=$9, workdir=$10, "
      "stdout_log=$11, stderr_log=$12, trajectory=$13, stderr_tail=$14 WHERE id=$15 AND "
      "state='running' AND worker_id=$16{}",
      finished_at, durable ? " AND set_config('synchronous_commit', 'on', true) IS NOT NULL" : "");
}

}  // namespace

void prepare_all(pqxx::connection& connection) {
  connection.prepare(kClaim, claim_statement("SELECT q.id FROM runs q WHERE q.study_id=$1 AND "
                                             "q.state='queued' ORDER BY q.id LIMIT $4 FOR "
                                             "UPDATE SKIP LOCKED"));
  connection.prepare(kClaimOfStep,
                     claim_statement("SELECT q.id FROM runs q WHERE q.study_id=$1 AND "
                                     "q.state='queued' AND q.step=$5 ORDER BY q.id LIMIT $4 FOR "
                                     "UPDATE SKIP LOCKED"));
  connection.prepare(kClaimedWithToken,
                     fmt::format("SELECT {} FROM runs r WHERE r.worker_id=$1 AND "
                                 "r.state='running' AND r.claim_token=$2 ORDER BY r.id",
                                 postgres_rows::kRunColumns));
  connection.prepare(kFinish, result_statement(kNow, true));
  connection.prepare(kInterrupt, result_statement("0", false));
  connection.prepare(kHeartbeat,
                     fmt::format("UPDATE workers SET heartbeat_at={} WHERE id=$1", kNow));
  connection.prepare(
      kTrialById, fmt::format("SELECT {} FROM trials WHERE id=$1", postgres_rows::kTrialColumns));
}

}  // namespace postgres_statements

}  // namespace slamtune::study
