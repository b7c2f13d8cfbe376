#pragma once
// The statements workers send most (claim, finish, heartbeat, the trial of a run), prepared on
// every connection of the PostgreSQL backend: parsed and planned once per connection instead
// of once per call. Their names are the constants below; their parameters are listed with each.

#include <pqxx/pqxx>

#include <string>
#include <string_view>

namespace slamtune::storage::postgres_statements {

// The database's clock, not the caller's: heartbeats written by one host and judged stale by
// another must not depend on the two hosts' clocks agreeing.
inline constexpr const char* kNow = "extract(epoch from clock_timestamp())";

// $1 study, $2 worker, $3 claim token, $4 how many, $5 a run id: up to $4 of the oldest queued
// runs after run $5 (0: of all queued runs).
inline constexpr const char* kClaim = "slamtune_claim";
// The same, of one step: $6 the step.
inline constexpr const char* kClaimOfStep = "slamtune_claim_of_step";
// $1 worker, $2 claim token: the runs an earlier attempt of this claim took (after a lost
// connection, that attempt may have committed).
inline constexpr const char* kClaimedWithToken = "slamtune_claimed_with_token";
// $1..$14 the result's columns (state, outcome, cause, exit_code, signal, metrics,
// wall_seconds, cpu_seconds, peak_rss_kb, workdir, stdout_log, stderr_log, trajectory,
// stderr_tail), $15 run, $16 worker. Only a run the worker still holds is updated. A finished
// result commits synchronously (it must survive a server crash, see use_asynchronous_commits);
// an interrupted one need not.
inline constexpr const char* kFinish = "slamtune_finish";
inline constexpr const char* kInterrupt = "slamtune_interrupt";
// $1 worker.
inline constexpr const char* kHeartbeat = "slamtune_heartbeat";
// $1 trial.
inline constexpr const char* kTrialById = "slamtune_trial_by_id";

// The SQL of the statement named `name` (one of the above), as prepared: for tests that look
// at its plan. libpqxx sends a PREPARE only when a statement is first executed.
std::string text_of(std::string_view name);

// Prepares all of the above on `connection`.
void prepare_all(pqxx::connection& connection);

}  // namespace slamtune::storage::postgres_statements
