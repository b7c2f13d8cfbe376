// What only the PostgreSQL backend has to get right: clear refusals (a wrong URL, no server, a
// database of somebody else's), reconnecting after a lost connection, many concurrent claimers
// (FOR UPDATE SKIP LOCKED), and a server restart in the middle of a study.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <bit>

#include <atomic>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "../target/fixture.hpp"
#include "core/input_error.hpp"
#include "postgres_server.hpp"
#include "storage/postgres_connection_hint.hpp"
#include "storage/postgres_statements.hpp"
#include "storage/postgres_storage.hpp"
#include "storage/storage.hpp"

namespace slamtune::storage {
namespace {

using slamtune::testing::PostgresServer;
using slamtune::testing::TempDir;

std::vector<RunSpec> specs(int n) {
  std::vector<RunSpec> runs;
  for (int i = 0; i < n; ++i)
    runs.push_back(RunSpec{"seq", "/data/seq", 0, 10, static_cast<std::uint64_t>(i), 1.0, i});
  return runs;
}

RunResultRecord ok(double ate) {
  RunResultRecord result;
  result.outcome = target::Outcome::ok;
  result.metrics = {{"ate_rmse", ate}};
  return result;
}

std::string message_of(const std::string& url) {
  try {
    open_storage(url);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The private test server trusts every local user, so the password cases are libpq's own
// messages.
TEST(PostgresStorage, AMissingOrWrongPasswordIsToldWhereToKeepIt) {
  const auto missing = slamtune::storage::connection_hint(
      "connection to server at \"db\" (10.0.0.1), port 5432 failed: fe_sendauth: no password "
      "supplied");
  EXPECT_NE(missing.find(".pgpass"), std::string::npos) << missing;
  EXPECT_NE(missing.find("PGPASSWORD"), std::string::npos) << missing;
  const auto wrong = slamtune::storage::connection_hint(
      "connection to server at \"db\", port 5432 failed: FATAL:  password authentication "
      "failed for user \"me\"");
  EXPECT_NE(wrong.find("check the user and password"), std::string::npos) << wrong;
  EXPECT_NE(wrong.find(".pgpass"), std::string::npos) << wrong;
}

TEST(PostgresStorage, RefusesWhatIsNotAUsableSlamtuneDatabase) {
  const std::string base = PostgresServer::base_url();
  ASSERT_FALSE(base.empty());
  const std::string server = base.substr(0, base.rfind('/') + 1);

  // Nobody listens on port 1.
  const auto refused = message_of("postgresql://slamtune@127.0.0.1:1/slamtune");
  EXPECT_NE(refused.find("cannot connect"), std::string::npos) << refused;
  // The hint is said once: libpq asks "Is the server running ...?" itself.
  std::string lower = refused;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto asked = lower.find("is the server running");
  EXPECT_NE(asked, std::string::npos) << refused;
  EXPECT_EQ(lower.find("is the server running", asked + 1), std::string::npos) << refused;
  EXPECT_NE(refused.find("postgres-private.sh up"), std::string::npos) << refused;

  // An unknown role is told to create a role, not a database.
  const auto role =
      message_of("postgresql://no_such_role@" + server.substr(server.find('@') + 1) + "slamtune");
  EXPECT_NE(role.find("does not exist"), std::string::npos) << role;
  EXPECT_NE(role.find("createuser"), std::string::npos) << role;
  EXPECT_EQ(role.find("createdb"), std::string::npos) << role;

  const auto missing = message_of(server + "no_such_database");
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
  EXPECT_NE(missing.find("createdb"), std::string::npos) << missing;

  const auto malformed = message_of("postgresql://slamtune@127.0.0.1:notaport/x");
  EXPECT_NE(malformed.find("check the URL"), std::string::npos) << malformed;

  // A database with tables of its own is not taken over.
  const std::string foreign = PostgresServer::fresh_database();
  ASSERT_FALSE(foreign.empty());
  PostgresServer::psql(foreign, "CREATE TABLE photos(id integer)");
  const auto taken = message_of(foreign);
  EXPECT_NE(taken.find("not a slamtune one"), std::string::npos) << taken;

  // One written by a newer slamtune is refused rather than misread.
  const std::string newer = PostgresServer::fresh_database();
  ASSERT_FALSE(newer.empty());
  { auto storage = open_storage(newer); }
  PostgresServer::psql(newer, "UPDATE slamtune_schema SET version = 99");
  const auto future = message_of(newer);
  EXPECT_NE(future.find("schema version 99"), std::string::npos) << future;

  // The password never shows in the storage's name.
  const std::string with_password = PostgresServer::fresh_database();
  const std::string secret =
      "postgresql://slamtune:hunter2@" + with_password.substr(with_password.find('@') + 1);
  EXPECT_EQ(open_storage(secret)->url().find("hunter2"), std::string::npos);
}

// A database of schema version 2 (before runs had their step) is upgraded when it is opened:
// the runs it holds get their trials' steps, and the step summary, failure causes and claims
// of a step, which read runs.step, answer as they would have.
TEST(PostgresStorage, UpgradesASchemaVersion2DatabaseWithItsRuns) {
  const std::string url = PostgresServer::fresh_database();
  ASSERT_FALSE(url.empty());
  StudyId study_id = 0;
  {
    PostgresStorage storage(url);
    const auto study = storage.open_study("a", {});
    study_id = study.id;
    const auto baseline = storage.add_trial(study.id, TrialSpec{"baseline", {}, "", {}});
    const auto train = storage.add_trial(study.id, TrialSpec{"rs", {}, "", {}});
    storage.enqueue_runs(baseline.id, specs(2));
    storage.enqueue_runs(train.id, specs(3));
    const auto worker = storage.register_worker(study.id);
    const auto first = storage.claim_run(study.id, worker.id, std::string("baseline"));
    ASSERT_TRUE(first.has_value());
    RunResultRecord crash;
    crash.outcome = target::Outcome::crashed;
    crash.cause = "segfault";
    ASSERT_TRUE(storage.finish_run(first->id, worker.id, crash));
  }
  // What version 2 was: no step column on runs, no trigger.
  PostgresServer::psql(url,
                       "DROP TRIGGER runs_step ON runs; DROP FUNCTION slamtune_run_step(); "
                       "ALTER TABLE runs DROP COLUMN step; DELETE FROM slamtune_schema; "
                       "INSERT INTO slamtune_schema(version) VALUES (2)");

  // A read-only reader (the dashboard) does not write the upgrade; it says what does.
  PostgresOptions read_only;
  read_only.read_only = true;
  try {
    PostgresStorage reader(url, read_only);
    ADD_FAILURE() << "a read-only reader opened a version 2 database";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("study status"), std::string::npos) << e.what();
  }

  PostgresStorage storage(url);
  EXPECT_EQ(PostgresServer::psql(url, "SELECT max(version) FROM slamtune_schema"),
            std::to_string(PostgresStorage::kSchemaVersion) + "\n");
  EXPECT_EQ(PostgresServer::psql(url, "SELECT count(*) FROM runs WHERE step IS NULL"), "0\n");
  auto summaries = storage.step_summaries(study_id);
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[0].step, "baseline");
  EXPECT_EQ(summaries[0].queued, 1);
  EXPECT_EQ(summaries[0].finished, 1);
  EXPECT_EQ(summaries[0].failed, 1);
  EXPECT_EQ(summaries[1].step, "rs");
  EXPECT_EQ(summaries[1].queued, 3);
  const auto causes = storage.failure_causes(study_id, std::string("baseline"), 10);
  ASSERT_EQ(causes.size(), 1u);
  EXPECT_EQ(causes[0].cause, "segfault");
  EXPECT_TRUE(storage.failure_causes(study_id, std::string("rs"), 10).empty());

  // Runs queued after the upgrade take their trial's step too.
  const auto later = storage.add_trial(study_id, TrialSpec{"rs", {{"x", 1.0}}, "", {}});
  storage.enqueue_runs(later.id, specs(2));
  const auto worker = storage.register_worker(study_id);
  EXPECT_EQ(storage.claim_runs(study_id, worker.id, 10, std::string("rs")).size(), 5u);
  EXPECT_EQ(storage.claim_runs(study_id, worker.id, 10, std::string("baseline")).size(), 1u);
  summaries = storage.step_summaries(study_id);
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[1].trials, 2);
  EXPECT_EQ(summaries[1].running, 5);
}

// The claim's plan reads the queue index, whatever the statistics say, with a custom plan and
// with the cached generic one: statistics taken while every run was queued (the planner then
// takes the primary key's first run to be queued, and walks every finished one), while the
// table was empty, or never (it then sorts the whole queue on each claim). Autovacuum is off
// for the table, so no ANALYZE mends the statistics before the plans are made.
TEST(PostgresStorage, AClaimReadsTheQueueIndexWhateverTheStatistics) {
  const auto plans_of_the_claims = [](const std::string& url, StudyId study) {
    pqxx::connection connection(url);
    pqxx::nontransaction(connection)
        .exec(fmt::format("PREPARE claim AS {}; PREPARE claim_of_step AS {}",
                          postgres_statements::text_of(postgres_statements::kClaim),
                          postgres_statements::text_of(postgres_statements::kClaimOfStep)));
    std::string plans;
    for (const char* mode : {"force_custom_plan", "force_generic_plan"}) {
      pqxx::nontransaction tx(connection);
      tx.exec(std::string("SET plan_cache_mode = ") + mode);
      // EXPLAIN EXECUTE takes no bound parameters: the study goes into the text.
      for (const auto& statement :
           {fmt::format("EXPLAIN EXECUTE claim({}, NULL, 'token', 1, 0)", study),
            fmt::format("EXPLAIN EXECUTE claim_of_step({}, NULL, 'token', 1, 0, 'rs')", study)})
        for (const auto& row : tx.exec(statement)) plans += row[0].as<std::string>() + "\n";
    }
    return plans;
  };
  // Every scan of the picked runs (alias q) goes through runs_queued, and nothing is sorted.
  const auto reads_the_queue_index = [](const std::string& plans) {
    std::istringstream lines(plans);
    int picks = 0;
    for (std::string line; std::getline(lines, line);) {
      if (line.find("Sort") != std::string::npos) return false;
      if (line.find(" on runs q") == std::string::npos) continue;
      if (line.find("Index Scan using runs_queued on runs q") == std::string::npos) return false;
      ++picks;
    }
    return picks == 4;
  };

  // The three kinds of statistics, by when ANALYZE ran: after every run was queued (and then
  // most were finished), before any was, or never (a study that queues faster than autovacuum
  // looks, as storage_throughput's 100,000 runs do: the planner then guesses a handful of
  // queued runs, and a sort of them looks free).
  enum class Analyze { after_queueing, before_queueing, never };
  for (const Analyze when : {Analyze::after_queueing, Analyze::before_queueing, Analyze::never}) {
    SCOPED_TRACE(static_cast<int>(when));
    const std::string url = PostgresServer::fresh_database();
    ASSERT_FALSE(url.empty());
    PostgresStorage storage(url);
    const auto study = storage.open_study("a", {});
    PostgresServer::psql(url, "ALTER TABLE runs SET (autovacuum_enabled = false)");
    if (when == Analyze::before_queueing) PostgresServer::psql(url, "ANALYZE runs");
    storage.enqueue_runs(storage.add_trial(study.id, TrialSpec{"rs", {}, "", {}}).id,
                         specs(when == Analyze::never ? 100000 : 20000));
    if (when == Analyze::after_queueing) {
      PostgresServer::psql(url, "ANALYZE runs");
      PostgresServer::psql(url,
                           "UPDATE runs SET state='finished' WHERE id < (SELECT min(id) + 19000 "
                           "FROM runs)");
    }
    const auto plans = plans_of_the_claims(url, study.id);
    EXPECT_TRUE(reads_the_queue_index(plans)) << plans;
    // The running runs (what a driver polls for, and re-queues) are still counted through
    // runs_by_state, which holds every state but queued.
    const std::string running = PostgresServer::psql(
        url, fmt::format("EXPLAIN SELECT count(*) FROM runs WHERE study_id={} AND "
                         "state='running'",
                         study.id));
    EXPECT_NE(running.find("runs_by_state"), std::string::npos) << running;
    // And the claim still takes the oldest queued run first.
    const auto worker = storage.register_worker(study.id);
    const auto first = storage.claim_run(study.id, worker.id);
    ASSERT_TRUE(first.has_value());
    EXPECT_EQ(std::to_string(first->id) + "\n",
              PostgresServer::psql(url, "SELECT min(id) FROM runs WHERE state <> 'finished'"));
  }
}

// A claim looks after the last run this process claimed; a run queued again behind that point
// (here by hand, as requeue_stale_runs does for a dead worker's) is claimed once nothing is
// left ahead, and every run is claimed exactly once. The look at the whole queue is an hour
// apart here, so a stalled machine cannot change the order.
TEST(PostgresStorage, ARunQueuedAgainBehindTheLastClaimIsStillClaimed) {
  const std::string url = PostgresServer::fresh_database();
  ASSERT_FALSE(url.empty());
  PostgresOptions patient;
  patient.whole_queue_every = std::chrono::hours(1);
  PostgresStorage storage(url, patient);
  const auto study = storage.open_study("a", {});
  const auto ids =
      storage.enqueue_runs(storage.add_trial(study.id, TrialSpec{"rs", {}, "", {}}).id, specs(6));
  const auto worker = storage.register_worker(study.id);
  std::vector<RunId> order;
  for (int i = 0; i < 3; ++i) order.push_back(storage.claim_run(study.id, worker.id)->id);
  EXPECT_EQ(order, std::vector<RunId>(ids.begin(), ids.begin() + 3));
  // The first run goes back to the queue, behind the last claim.
  PostgresServer::psql(url, fmt::format("UPDATE runs SET state='queued', worker_id=NULL "
                                        "WHERE id={}",
                                        ids[0]));
  for (int i = 0; i < 4; ++i) {
    const auto run = storage.claim_run(study.id, worker.id, std::string("rs"));
    ASSERT_TRUE(run.has_value());
    order.push_back(run->id);
  }
  EXPECT_FALSE(storage.claim_run(study.id, worker.id).has_value());
  // Ahead first, then the one behind.
  EXPECT_EQ(order, (std::vector<RunId>{ids[0], ids[1], ids[2], ids[3], ids[4], ids[5], ids[0]}));
  // A second process starts from the start of the queue.
  PostgresServer::psql(url, fmt::format("UPDATE runs SET state='queued', worker_id=NULL "
                                        "WHERE id={}",
                                        ids[1]));
  PostgresStorage other(url, patient);
  const auto again = other.claim_runs(study.id, worker.id, 5, std::nullopt);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].id, ids[1]);
  // A claim of several takes those ahead, then fills its other slots from the start.
  const auto more = storage.enqueue_runs(
      storage.add_trial(study.id, TrialSpec{"rs", {{"x", 1.0}}, "", {}}).id, specs(2));
  EXPECT_EQ(storage.claim_run(study.id, worker.id)->id, more[0]);  // the cursor is at more[0]
  PostgresServer::psql(url, fmt::format("UPDATE runs SET state='queued', worker_id=NULL "
                                        "WHERE id IN ({}, {})",
                                        ids[2], ids[3]));
  const auto several = storage.claim_runs(study.id, worker.id, 3, std::nullopt);
  ASSERT_EQ(several.size(), 3u);
  EXPECT_EQ(several[0].id, ids[2]);
  EXPECT_EQ(several[1].id, ids[3]);
  EXPECT_EQ(several[2].id, more[1]);
  EXPECT_TRUE(storage.claim_runs(study.id, worker.id, 3, std::nullopt).empty());
}

// With the whole queue looked at on every claim, a run queued again behind the last claim is
// the next one taken: oldest first, as SQLite does.
TEST(PostgresStorage, ClaimsLookingAtTheWholeQueueTakeTheOldestFirst) {
  const std::string url = PostgresServer::fresh_database();
  ASSERT_FALSE(url.empty());
  PostgresOptions every_claim;
  every_claim.whole_queue_every = std::chrono::milliseconds(0);
  PostgresStorage storage(url, every_claim);
  const auto study = storage.open_study("a", {});
  const auto ids =
      storage.enqueue_runs(storage.add_trial(study.id, TrialSpec{"rs", {}, "", {}}).id, specs(4));
  const auto worker = storage.register_worker(study.id);
  EXPECT_EQ(storage.claim_run(study.id, worker.id)->id, ids[0]);
  EXPECT_EQ(storage.claim_run(study.id, worker.id)->id, ids[1]);
  PostgresServer::psql(url, fmt::format("UPDATE runs SET state='queued', worker_id=NULL "
                                        "WHERE id={}",
                                        ids[0]));
  EXPECT_EQ(storage.claim_run(study.id, worker.id)->id, ids[0]);
  EXPECT_EQ(storage.claim_run(study.id, worker.id)->id, ids[2]);
}

// A step read in pages, the next fetched while the current one is visited: every trial once,
// in creation order, across page ends (here pages of 3 for 7 trials, and of exactly 7).
TEST(PostgresStorage, AStepReadInPagesVisitsEveryTrialOnceInOrder) {
  const std::string url = PostgresServer::fresh_database();
  ASSERT_FALSE(url.empty());
  StudyId study_id = 0;
  std::vector<TrialId> train;
  {
    PostgresStorage storage(url);
    study_id = storage.open_study("a", {}).id;
    for (int i = 0; i < 7; ++i) {
      const Config config{{"x", static_cast<double>(i)}};
      train.push_back(storage.add_trial(study_id, TrialSpec{"train", config, "", {}}).id);
      storage.add_trial(study_id, TrialSpec{"other", config, "", {}});  // interleaved
    }
  }
  for (const std::int64_t page : {3, 7, 1}) {
    PostgresOptions options;
    options.trial_page_rows = page;
    PostgresStorage storage(url, options);
    std::vector<TrialId> seen;
    std::vector<std::string> configs;
    storage.visit_stored_trials(study_id, "train", [&](const StoredTrial& row) {
      seen.push_back(row.id);
      configs.emplace_back(row.config);
    });
    EXPECT_EQ(seen, train) << "pages of " << page;
    ASSERT_EQ(configs.size(), 7u);
    EXPECT_EQ(nlohmann::json::parse(configs[6]).at("x"), 6.0);
    // A visitor's exception ends the visit, with the next page in flight, and leaves the
    // storage usable.
    int visited = 0;
    EXPECT_THROW(storage.visit_stored_trials(study_id, "train",
                                             [&](const StoredTrial&) {
                                               if (++visited == 2) throw std::runtime_error("x");
                                             }),
                 std::runtime_error);
    EXPECT_EQ(storage.list_trials(study_id, std::string("train")).size(), 7u);
  }
}

// Doubles come back exactly as they were stored, through every reader of a trial's objective:
// the server prints them in their shortest exact text, and the client reads that text back.
TEST(PostgresStorage, DoublesReadBackExactly) {
  const std::string url = PostgresServer::fresh_database();
  ASSERT_FALSE(url.empty());
  PostgresStorage storage(url);
  const auto study = storage.open_study("a", {});
  const std::vector<double> values = {0.1,     1.0 / 3.0, 5e-324, 1.7976931348623157e308,
                                      -2.5e-8, 12345.0,   -0.0,   0.013210141604075238};
  std::vector<TrialStateChange> changes;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto trial = storage.add_trial(
        study.id, TrialSpec{"train", {{"i", static_cast<std::int64_t>(i)}}, "", {}});
    changes.push_back({trial.id, TrialState::complete, values[i], std::nullopt});
  }
  storage.set_trial_states(changes);
  std::vector<double> visited, listed;
  storage.visit_stored_trials(study.id, "train", [&](const StoredTrial& row) {
    visited.push_back(row.objective.value_or(-1.0));
  });
  for (const auto& trial : storage.list_trials(study.id, std::string("train")))
    listed.push_back(trial.objective.value_or(-1.0));
  ASSERT_EQ(visited.size(), values.size());
  ASSERT_EQ(listed.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(visited[i]), std::bit_cast<std::uint64_t>(values[i]))
        << values[i];
    EXPECT_EQ(std::bit_cast<std::uint64_t>(listed[i]), std::bit_cast<std::uint64_t>(values[i]))
        << values[i];
  }
}

TEST(PostgresStorage, ReconnectsWhenTheServerDropsTheConnection) {
  const std::string url = PostgresServer::fresh_database();
  ASSERT_FALSE(url.empty());
  PostgresStorage storage(url);
  const auto study = storage.open_study("a", {});
  const auto trial = storage.add_trial(study.id, TrialSpec{"", {}, "", {}});
  storage.enqueue_runs(trial.id, specs(3));
  const auto worker = storage.register_worker(study.id);
  // Every other connection to this database is cut, as a server restart or a proxy would.
  const std::string database = url.substr(url.rfind('/') + 1);
  PostgresServer::psql(PostgresServer::base_url(),
                       "SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE datname='" +
                           database + "' AND pid <> pg_backend_pid()");
  const auto run = storage.claim_run(study.id, worker.id, std::nullopt);
  ASSERT_TRUE(run.has_value());
  EXPECT_EQ(storage.reconnects(), 1);
  EXPECT_TRUE(storage.finish_run(run->id, worker.id, ok(0.5)));
  EXPECT_EQ(storage.counts(study.id).runs_by_state[RunState::finished], 1);
}

TEST(PostgresStorage, SixteenClaimersTakeEveryRunExactlyOnce) {
  const std::string url = PostgresServer::fresh_database();
  ASSERT_FALSE(url.empty());
  constexpr int kRuns = 2000;
  StudyId study_id = 0;
  {
    PostgresStorage storage(url);
    study_id = storage.open_study("a", {}).id;
    const auto trial = storage.add_trial(study_id, TrialSpec{"", {}, "", {}});
    EXPECT_EQ(storage.enqueue_runs(trial.id, specs(kRuns)).size(), static_cast<size_t>(kRuns));
  }
  std::mutex mutex;
  std::map<RunId, int> claims;
  std::atomic<int> errors{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 16; ++t) {
    threads.emplace_back([&] {
      try {
        PostgresStorage own(url);  // each claimer its own connection, as separate machines
        const auto worker = own.register_worker(study_id);
        while (const auto run = own.claim_run(study_id, worker.id, std::nullopt)) {
          {
            std::lock_guard lock(mutex);
            ++claims[run->id];
          }
          if (!own.finish_run(run->id, worker.id, ok(0.1))) ++errors;
        }
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
        ++errors;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(errors.load(), 0);
  ASSERT_EQ(claims.size(), static_cast<std::size_t>(kRuns));
  for (const auto& [id, n] : claims) EXPECT_EQ(n, 1) << "run " << id << " claimed " << n << "x";
  PostgresStorage storage(url);
  EXPECT_EQ(storage.counts(study_id).runs_by_state[RunState::finished], kRuns);
  std::int64_t done = 0;
  for (const auto& worker : storage.list_workers(study_id, 100)) done += worker.finished;
  EXPECT_EQ(done, kRuns);
}

// A private server of its own, so restarting and crashing it does not disturb the other tests.
TEST(PostgresStorage, AServerRestartLosesAndRepeatsNothingAndACrashKeepsEveryResult) {
  TempDir dir;
  int status = 0;
  const std::string out = slamtune::testing::run_command(
      PostgresServer::script() + " up " + (dir / "pg").string(), &status);
  ASSERT_EQ(status, 0) << out;
  const std::string url = out.substr(out.rfind("postgresql://"),
                                     out.find_last_not_of("\n ") - out.rfind("postgresql://") + 1);
  struct Down {
    std::string command;
    ~Down() { slamtune::testing::run_command(command); }
  } down{PostgresServer::script() + " down " + (dir / "pg").string()};

  constexpr int kRuns = 600;
  StudyId study_id = 0;
  {
    PostgresStorage storage(url);
    study_id = storage.open_study("a", {}).id;
    const auto trial = storage.add_trial(study_id, TrialSpec{"", {}, "", {}});
    storage.enqueue_runs(trial.id, specs(kRuns));
  }
  std::mutex mutex;
  std::map<RunId, int> finished;
  std::atomic<int> refused{0};
  std::atomic<std::int64_t> reconnects{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      try {
        PostgresStorage own(url);
        const auto worker = own.register_worker(study_id);
        while (const auto run = own.claim_run(study_id, worker.id, std::nullopt)) {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));  // a (very short) run
          if (own.finish_run(run->id, worker.id, ok(0.1))) {
            std::lock_guard lock(mutex);
            ++finished[run->id];
          } else {
            ++refused;
          }
        }
        reconnects += own.reconnects();
      } catch (const std::exception& e) {
        ADD_FAILURE() << e.what();
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  const std::string restart = slamtune::testing::run_command(
      PostgresServer::script() + " restart " + (dir / "pg").string(), &status);
  ASSERT_EQ(status, 0) << restart;
  for (auto& thread : threads) thread.join();

  EXPECT_GT(reconnects.load(), 0) << "the restart did not cut any connection";
  EXPECT_EQ(refused.load(), 0);
  PostgresStorage storage(url);
  const auto runs = storage.list_runs(study_id, {});
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(kRuns));
  for (const auto& run : runs) {
    EXPECT_EQ(run.state, RunState::finished) << "run " << run.id;
    EXPECT_EQ(run.attempts, 1) << "run " << run.id;
    EXPECT_EQ(finished[run.id], 1) << "run " << run.id;
  }

  // A result is durable when finish_run() returns, although the session commits everything
  // else asynchronously: a crash (an immediate stop: what the server had not written out is
  // lost) right after the last finish keeps every result. Asynchronous finishes lose the last
  // ones here (they wait up to wal_writer_delay, 200 ms, before being written out).
  constexpr int kMore = 300;
  std::vector<RunId> stored;
  {
    PostgresStorage own(url);
    const auto trial = own.add_trial(study_id, TrialSpec{"", {}, "more", {}});
    own.enqueue_runs(trial.id, specs(kMore));
    const auto worker = own.register_worker(study_id);
    while (const auto run = own.claim_run(study_id, worker.id, std::nullopt)) {
      ASSERT_TRUE(own.finish_run(run->id, worker.id, ok(0.25)));
      stored.push_back(run->id);
    }
    const std::string crash = slamtune::testing::run_command(
        PostgresServer::script() + " crash " + (dir / "pg").string(), &status);
    ASSERT_EQ(status, 0) << crash;
  }
  ASSERT_EQ(stored.size(), static_cast<std::size_t>(kMore));
  PostgresStorage after(url);
  int kept = 0;
  for (const RunId id : stored) {
    const auto run = after.run(id);
    if (run.state == RunState::finished && run.result && run.result->ate_rmse() == 0.25) ++kept;
  }
  EXPECT_EQ(kept, kMore) << "results lost in the crash";
}

}  // namespace
}  // namespace slamtune::storage
