#include "storage/postgres_statements.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <string_view>

#include "storage/postgres_rows.hpp"
#include "storage/postgres_transact.hpp"

namespace slamtune::storage {

PostgresConnection::PostgresConnection(const std::string& conninfo) : connection(conninfo) {
  postgres_statements::prepare_all(connection);
}

namespace postgres_statements {

namespace {

// One UPDATE of the picked rows, committed on its own: a round trip per claim, not four
// (BEGIN ... COMMIT). ARRAY(...) makes the pick an init plan, run once: the planner may not
// turn it into a join that reads more queued rows than the limit. The pick orders by id + 0,
// which only runs_queued (the partial index of queued runs by study and id + 0) gives in order:
// the planner can neither walk the primary key through the finished runs nor sort the queue.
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

std::string text_of(std::string_view name) {
  if (name == kClaim)
    return claim_statement(
        "SELECT q.id FROM runs q WHERE q.study_id=$1 AND q.state='queued' AND q.id + 0 > $5 "
        "ORDER BY q.id + 0 LIMIT $4 FOR UPDATE SKIP LOCKED");
  if (name == kClaimOfStep)
    return claim_statement(
        "SELECT q.id FROM runs q WHERE q.study_id=$1 AND q.state='queued' AND q.id + 0 > $5 AND "
        "q.step=$6 ORDER BY q.id + 0 LIMIT $4 FOR UPDATE SKIP LOCKED");
  if (name == kClaimedWithToken)
    return fmt::format(
        "SELECT {} FROM runs r WHERE r.worker_id=$1 AND r.state='running' AND r.claim_token=$2 "
        "ORDER BY r.id",
        postgres_rows::kRunColumns);
  if (name == kFinish) return result_statement(kNow, true);
  if (name == kInterrupt) return result_statement("0", false);
  if (name == kHeartbeat)
    return fmt::format("UPDATE workers SET heartbeat_at={}, stopped_at=NULL WHERE id=$1", kNow);
  if (name == kTrialById)
    return fmt::format("SELECT {} FROM trials WHERE id=$1", postgres_rows::kTrialColumns);
  throw std::logic_error(fmt::format("no prepared statement is named '{}'", name));
}

void prepare_all(pqxx::connection& connection) {
  for (const char* name :
       {kClaim, kClaimOfStep, kClaimedWithToken, kFinish, kInterrupt, kHeartbeat, kTrialById})
    connection.prepare(name, text_of(name));
}

}  // namespace postgres_statements

}  // namespace slamtune::storage
