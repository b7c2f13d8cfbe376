#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <mutex>
#include <set>
#include <thread>

#include "../target/fixture.hpp"
#include "core/input_error.hpp"
#include "postgres_server.hpp"
#include "storage/parallel_trial_reads.hpp"
#include "storage/sqlite_connection.hpp"
#include "storage/storage.hpp"

namespace slamtune::storage {
namespace {

using slamtune::testing::TempDir;

std::vector<RunSpec> repeats(int n, const std::string& sequence = "seq") {
  std::vector<RunSpec> runs;
  for (int i = 0; i < n; ++i)
    runs.push_back(
        RunSpec{sequence, "/data/" + sequence, 0, 100, 1000u + static_cast<unsigned>(i), 1.0, i});
  return runs;
}

RunResultRecord ok_result(double ate) {
  RunResultRecord result;
  result.outcome = target::Outcome::ok;
  result.exit_code = 0;
  result.metrics = {{"ate_rmse", ate}};
  result.wall_seconds = 0.5;
  return result;
}

// Every guarantee of Storage, checked on each backend: SQLite in a file, PostgreSQL on a real
// server (a fresh database per test).
class StorageBackends : public ::testing::TestWithParam<std::string> {
 protected:
  // The same storage for every call within a test, so several processes can share it.
  const std::string& url() {
    if (url_.empty()) {
      url_ = GetParam() == "sqlite" ? "sqlite:" + (dir_ / "s.db").string()
                                    : slamtune::testing::PostgresServer::fresh_database();
    }
    return url_;
  }
  std::unique_ptr<Storage> open() {
    if (url().empty()) throw std::runtime_error("no storage for the test");
    return open_storage(url());
  }

 private:
  TempDir dir_;
  std::string url_;
};

INSTANTIATE_TEST_SUITE_P(Backend, StorageBackends, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& backend) { return backend.param; });

TEST_P(StorageBackends, StudiesTrialsAndRunsAreIdempotent) {
  auto storage = open();
  // PostgreSQL: 3 adds runs.step, 4 the queue index in an order of its own.
  EXPECT_EQ(storage->schema_version(), GetParam() == "sqlite" ? 2 : 5);
  const StudyInfo study = storage->open_study("a", {{"target", "stvo"}});
  EXPECT_EQ(storage->open_study("a", {{"target", "other"}}).id, study.id);
  EXPECT_EQ(storage->find_study("a")->attributes["target"], "stvo");
  EXPECT_FALSE(storage->find_study("b").has_value());

  const Config config{{"x", std::int64_t{3}}, {"y", 0.5}};
  const TrialRecord trial = storage->add_trial(study.id, TrialSpec{"baseline", config, "", {}});
  EXPECT_EQ(trial.number, 0);
  EXPECT_EQ(storage->add_trial(study.id, TrialSpec{"baseline", config, "", {}}).id, trial.id);
  const TrialRecord other = storage->add_trial(study.id, TrialSpec{"train", config, "", {}});
  EXPECT_EQ(other.number, 1);
  EXPECT_EQ(storage->trial(trial.id).config, config);
  EXPECT_EQ(storage->list_trials(study.id, "train").size(), 1u);

  const auto specs = repeats(5);
  const auto ids = storage->enqueue_runs(trial.id, specs);
  ASSERT_EQ(ids.size(), 5u);
  EXPECT_EQ(storage->enqueue_runs(trial.id, specs), ids);  // no duplicates
  EXPECT_EQ(storage->counts(study.id).runs_by_state[RunState::queued], 5);
  EXPECT_EQ(storage->run(ids[2]).spec.seed, 1002u);

  storage->set_study_value(study.id, "ga", {{"generation", 4}});
  EXPECT_EQ((*storage->study_value(study.id, "ga"))["generation"], 4);
}

TEST_P(StorageBackends, ClaimFinishAndRefuseLateResults) {
  auto storage = open();
  const auto study = storage->open_study("a");
  const auto trial = storage->add_trial(study.id, TrialSpec{"", {}, "", {}});
  storage->enqueue_runs(trial.id, repeats(2));
  const WorkerInfo worker = storage->register_worker(study.id);
  const auto first = storage->claim_run(study.id, worker.id);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->state, RunState::running);
  EXPECT_EQ(first->attempts, 1);
  EXPECT_TRUE(storage->finish_run(first->id, worker.id, ok_result(0.25)));
  EXPECT_FALSE(storage->finish_run(first->id, worker.id, ok_result(0.3)));  // already final
  const RunRecord stored = storage->run(first->id);
  EXPECT_EQ(stored.state, RunState::finished);
  ASSERT_TRUE(stored.result.has_value());
  EXPECT_DOUBLE_EQ(*stored.result->ate_rmse(), 0.25);

  const auto second = storage->claim_run(study.id, worker.id);
  ASSERT_TRUE(second.has_value());
  EXPECT_NE(second->id, first->id);
  EXPECT_FALSE(storage->claim_run(study.id, worker.id).has_value());
  RunResultRecord crash;
  crash.outcome = target::Outcome::crashed;
  crash.signal = 11;
  EXPECT_TRUE(storage->finish_run(second->id, worker.id, crash));
  EXPECT_FALSE(storage->run(second->id).result->ate_rmse().has_value());  // never a number
  const auto counts = storage->counts(study.id);
  EXPECT_EQ(counts.finished_by_outcome.at(target::Outcome::ok), 1);
  EXPECT_EQ(counts.finished_by_outcome.at(target::Outcome::crashed), 1);
}

TEST_P(StorageBackends, ABatchClaimTakesTheOldestRunsOnceInIdOrder) {
  auto storage = open();
  const auto study = storage->open_study("a");
  const auto trial = storage->add_trial(study.id, TrialSpec{"", {}, "", {}});
  const auto ids = storage->enqueue_runs(trial.id, repeats(5));
  const WorkerInfo a = storage->register_worker(study.id);
  const WorkerInfo b = storage->register_worker(study.id);
  EXPECT_TRUE(storage->claim_runs(study.id, a.id, 0).empty());
  const auto first = storage->claim_runs(study.id, a.id, 3);
  ASSERT_EQ(first.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(first[i].id, ids[i]);
    EXPECT_EQ(first[i].state, RunState::running);
    EXPECT_EQ(first[i].attempts, 1);
  }
  const auto rest = storage->claim_runs(study.id, b.id, 10);  // only 2 left
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[0].id, ids[3]);
  EXPECT_EQ(rest[1].id, ids[4]);
  EXPECT_TRUE(storage->claim_runs(study.id, b.id, 4).empty());
  // Each is held by its own claimer: b cannot finish a's run.
  EXPECT_FALSE(storage->finish_run(first[0].id, b.id, ok_result(0.1)));
  EXPECT_TRUE(storage->finish_run(first[0].id, a.id, ok_result(0.1)));
  EXPECT_EQ(storage->counts(study.id).runs_by_state[RunState::running], 4);
}

TEST_P(StorageBackends, TheDriversBatchCallsMeanTheSingleCallsInOrder) {
  auto storage = open();
  const auto study = storage->open_study("a");
  const Config x{{"x", std::int64_t{1}}}, y{{"x", std::int64_t{2}}};
  storage->add_trial(study.id, TrialSpec{"train", x, "t0", {}});  // stored before the batch
  const std::vector<TrialSpec> specs = {
      TrialSpec{"train", y, "t1", {{"stage", 1}}}, TrialSpec{"train", x, "t0", {}},
      TrialSpec{"train", x, "t2", {}}, TrialSpec{"test", y, "t1", {}}};
  const auto trials = storage->add_trials(study.id, specs);
  ASSERT_EQ(trials.size(), 4u);
  // New trials are numbered in the order given, after the stored ones; a stored one is found.
  EXPECT_EQ(trials[0].number, 1);
  EXPECT_EQ(trials[0].config, y);
  EXPECT_EQ(trials[0].attributes["stage"], 1);
  EXPECT_EQ(trials[1].number, 0);
  EXPECT_EQ(trials[2].number, 2);
  EXPECT_EQ(trials[3].number, 3);
  EXPECT_EQ(trials[3].step, "test");
  EXPECT_EQ(storage->add_trials(study.id, specs)[2].id, trials[2].id);  // idempotent
  EXPECT_EQ(storage->list_trials(study.id).size(), 4u);

  const std::vector<TrialRuns> batches = {{trials[0].id, repeats(2)},
                                          {trials[2].id, repeats(3, "other")}};
  storage->enqueue_runs_of_trials(batches);
  storage->enqueue_runs_of_trials(batches);  // no duplicates
  EXPECT_EQ(storage->counts(study.id).runs_by_state[RunState::queued], 5);
  const std::vector<TrialId> wanted = {trials[2].id, trials[0].id};
  const auto runs = storage->runs_of_trials(study.id, wanted);
  ASSERT_EQ(runs.size(), 5u);
  for (std::size_t i = 1; i < runs.size(); ++i) EXPECT_LT(runs[i - 1].id, runs[i].id);
  EXPECT_EQ(runs[0].trial, trials[0].id);
  EXPECT_EQ(runs[1].spec.seed, 1001u);
  EXPECT_EQ(runs[4].spec.sequence, "other");
  EXPECT_EQ(runs[4].spec.repeat, 2);
  const std::vector<TrialId> none = {trials[3].id};
  EXPECT_TRUE(storage->runs_of_trials(study.id, none).empty());
  // The runs of a step: its trials' runs only, and none for a step without runs.
  const auto test_runs = storage->enqueue_runs(trials[3].id, repeats(1));
  std::vector<RunId> visited;
  storage->visit_runs(study.id, RunFilter{std::nullopt, "train", std::nullopt},
                      [&](RunRecord&& run) { visited.push_back(run.id); });
  EXPECT_EQ(visited.size(), 5u);
  const auto of_test = storage->list_runs(study.id, RunFilter{std::nullopt, "test", std::nullopt});
  ASSERT_EQ(of_test.size(), 1u);
  EXPECT_EQ(of_test[0].id, test_runs[0]);
  EXPECT_TRUE(
      storage->list_runs(study.id, RunFilter{std::nullopt, "baseline", std::nullopt}).empty());
  EXPECT_EQ(storage->list_runs(study.id, RunFilter{trials[2].id, "train", RunState::queued}).size(),
            3u);

  const std::vector<TrialStateChange> changes = {
      {trials[0].id, TrialState::complete, 0.125, nlohmann::json{{"stage", 1}, {"n", 7}}},
      {trials[2].id, TrialState::failed, std::nullopt, std::nullopt}};
  storage->set_trial_states(changes);
  EXPECT_EQ(storage->trial(trials[0].id).state, TrialState::complete);
  EXPECT_DOUBLE_EQ(*storage->trial(trials[0].id).objective, 0.125);
  EXPECT_EQ(storage->trial(trials[0].id).attributes, (nlohmann::json{{"stage", 1}, {"n", 7}}));
  EXPECT_EQ(storage->trial(trials[2].id).state, TrialState::failed);
  EXPECT_FALSE(storage->trial(trials[2].id).objective.has_value());
  EXPECT_EQ(storage->trial(trials[2].id).attributes, nlohmann::json::object());  // kept
  EXPECT_EQ(storage->trial(trials[1].id).state, TrialState::pending);

  // The rows of a step as stored, in creation order, the same as list_trials reads them.
  std::vector<StoredTrial> rows;
  std::vector<std::string> texts;  // the views die with the visit
  storage->visit_stored_trials(study.id, "train", [&](const StoredTrial& row) {
    rows.push_back(row);
    texts.push_back(std::string(row.key) + "|" + std::string(row.config) + "|" +
                    std::string(row.attributes));
  });
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].id, trials[1].id);
  EXPECT_EQ(rows[1].number, 1);
  EXPECT_EQ(rows[2].id, trials[2].id);
  EXPECT_EQ(rows[0].state, TrialState::pending);
  EXPECT_EQ(rows[1].state, TrialState::complete);
  EXPECT_DOUBLE_EQ(rows[1].objective.value_or(0.0), 0.125);
  EXPECT_EQ(rows[2].state, TrialState::failed);
  EXPECT_FALSE(rows[2].objective.has_value());
  EXPECT_EQ(texts[1].substr(0, 3), "t1|");
  const auto parts = texts[1].substr(3);
  const auto bar = parts.find('|');
  EXPECT_EQ(nlohmann::json::parse(parts.substr(0, bar)), to_json(y));
  EXPECT_EQ(nlohmann::json::parse(parts.substr(bar + 1)), (nlohmann::json{{"stage", 1}, {"n", 7}}));
  int tests = 0;
  storage->visit_stored_trials(study.id, "test", [&](const StoredTrial&) { ++tests; });
  EXPECT_EQ(tests, 1);
  storage->visit_stored_trials(study.id, "none", [&](const StoredTrial&) { ++tests; });
  EXPECT_EQ(tests, 1);
  // Four trials numbered 0..3: the bound is their span, at least any step's count; a study
  // without trials bounds none.
  EXPECT_EQ(storage->trials_upper_bound(study.id), 4);
  EXPECT_EQ(storage->trials_upper_bound(storage->open_study("empty").id), 0);
}

// A big step read on several threads: every trial once, each part in number order and below
// the next, together the order of one sequential visit; trials of another step are not read.
TEST_P(StorageBackends, AStepReadInPartsIsTheSequentialReadCutIntoConsecutiveRanges) {
  auto storage = open();
  const StudyInfo study = storage->open_study("parts");
  std::vector<TrialSpec> specs;
  for (int i = 0; i < 40; ++i) {
    // One trial in five belongs to another step, so the step's numbers have gaps.
    specs.push_back(TrialSpec{
        i % 5 == 4 ? "other" : "train", Config{{"x", static_cast<std::int64_t>(i)}}, "", {}});
  }
  storage->add_trials(study.id, specs);
  const auto numbers = storage->step_numbers(study.id, "train");
  ASSERT_TRUE(numbers.has_value());
  EXPECT_EQ(numbers->first, 0);
  EXPECT_EQ(numbers->last, 38);
  EXPECT_FALSE(storage->step_numbers(study.id, "none").has_value());
  std::vector<std::int64_t> in_range;
  storage->visit_stored_trial_range(
      study.id, "train", NumberRange{10, 20},
      [&](const StoredTrial& row) { in_range.push_back(row.number); });
  EXPECT_EQ(in_range, (std::vector<std::int64_t>{10, 11, 12, 13, 15, 16, 17, 18, 20}));

  std::vector<std::int64_t> sequential;
  storage->visit_stored_trials(study.id, "train",
                               [&](const StoredTrial& row) { sequential.push_back(row.number); });
  ASSERT_EQ(sequential.size(), 32u);
  std::vector<std::vector<std::int64_t>> parts(3);
  std::mutex guard;  // parts visit at once, from their own threads
  const std::size_t used = visit_stored_trials_in_parts(
      *storage, study.id, "train", 3,
      [&](std::size_t part, const StoredTrial& row) {
        std::lock_guard lock(guard);
        ASSERT_LT(part, parts.size());
        parts[part].push_back(row.number);
      },
      /*min_numbers_per_part=*/5);
  EXPECT_EQ(used, 3u);
  std::vector<std::int64_t> joined;
  for (const auto& part : parts) {
    EXPECT_FALSE(part.empty());
    EXPECT_TRUE(std::is_sorted(part.begin(), part.end()));
    if (!joined.empty() && !part.empty()) {
      EXPECT_LT(joined.back(), part.front());
    }
    joined.insert(joined.end(), part.begin(), part.end());
  }
  EXPECT_EQ(joined, sequential);
  // A small step is one part; a step without trials none.
  int rows = 0;
  EXPECT_EQ(visit_stored_trials_in_parts(*storage, study.id, "train", 3,
                                         [&](std::size_t, const StoredTrial&) { ++rows; }),
            1u);
  EXPECT_EQ(rows, 32);
  EXPECT_EQ(visit_stored_trials_in_parts(*storage, study.id, "none", 3,
                                         [&](std::size_t, const StoredTrial&) { ++rows; }),
            0u);
  // An error in one part reaches the caller once every part has stopped.
  EXPECT_THROW(visit_stored_trials_in_parts(
                   *storage, study.id, "train", 3,
                   [&](std::size_t part, const StoredTrial&) {
                     if (part == 1) throw std::runtime_error("visitor failed");
                   },
                   5),
               std::runtime_error);
}

// An in-memory database cannot be opened a second time: it is read on one thread, all of it.
TEST(ParallelTrialReads, AnInMemoryDatabaseIsReadInOnePart) {
  auto storage = open_storage("sqlite::memory:");
  const StudyInfo study = storage->open_study("parts");
  std::vector<TrialSpec> specs;
  for (int i = 0; i < 12; ++i)
    specs.push_back(TrialSpec{"train", Config{{"x", static_cast<std::int64_t>(i)}}, "", {}});
  storage->add_trials(study.id, specs);
  std::vector<std::int64_t> numbers;
  EXPECT_EQ(visit_stored_trials_in_parts(
                *storage, study.id, "train", 4,
                [&](std::size_t part, const StoredTrial& row) {
                  EXPECT_EQ(part, 0u);
                  numbers.push_back(row.number);
                },
                2),
            1u);
  EXPECT_EQ(numbers.size(), 12u);
  EXPECT_TRUE(std::is_sorted(numbers.begin(), numbers.end()));
}

TEST_P(StorageBackends, RunOfAKilledWorkerIsRequeuedAndItsLateResultRefused) {
  auto storage = open();
  const auto study = storage->open_study("a");
  const auto trial = storage->add_trial(study.id, TrialSpec{"", {}, "", {}});
  storage->enqueue_runs(trial.id, repeats(3));

  // A child process claims a run and dies without finishing it.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto own = open_storage(url());
    const auto worker = own->register_worker(study.id);
    _exit(own->claim_run(study.id, worker.id) ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_EQ(WEXITSTATUS(status), 0);
  ASSERT_EQ(storage->counts(study.id).runs_by_state[RunState::running], 1);
  const RunRecord orphan =
      storage->list_runs(study.id, RunFilter{std::nullopt, std::nullopt, RunState::running})
          .front();

  // The heartbeat is fresh, but the pid is gone: re-queued at once.
  EXPECT_EQ(storage->requeue_stale_runs(study.id, std::chrono::seconds(3600)), 1);
  EXPECT_EQ(storage->counts(study.id).runs_by_state[RunState::queued], 3);
  EXPECT_FALSE(storage->finish_run(orphan.id, *orphan.worker, ok_result(1.0)));

  // A live worker's run is left alone.
  const auto me = storage->register_worker(study.id);
  const auto mine = storage->claim_run(study.id, me.id);
  ASSERT_TRUE(mine.has_value());
  EXPECT_EQ(mine->attempts, mine->id == orphan.id ? 2 : 1);
  EXPECT_EQ(storage->requeue_stale_runs(study.id, std::chrono::seconds(3600)), 0);
  // Interrupted runs go back to the queue too.
  EXPECT_TRUE(storage->interrupt_run(mine->id, me.id, {}));
  EXPECT_EQ(storage->run(mine->id).state, RunState::interrupted);
  EXPECT_EQ(storage->requeue_stale_runs(study.id, std::chrono::seconds(3600)), 1);
}

// The worker whose runs the heartbeat rule put back is stopped (lost) from then on, not
// "working" forever; one that stops itself is stopped, not lost; a lost one that heartbeats
// again (it was only silent) is working again.
TEST_P(StorageBackends, AWorkerWhoseRunsAreRequeuedIsMarkedStoppedAndLost) {
  auto storage = open();
  const auto study = storage->open_study("a");
  const auto trial = storage->add_trial(study.id, TrialSpec{"", {}, "", {}});
  storage->enqueue_runs(trial.id, repeats(3));
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto own = open_storage(url());
    const auto worker = own->register_worker(study.id);
    _exit(own->claim_run(study.id, worker.id) ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const auto worker_row = [&](WorkerId id) {
    for (const auto& row : storage->list_workers(study.id, 10))
      if (row.worker.id == id) return row;
    ADD_FAILURE() << "no worker " << id;
    return WorkerRow{};
  };
  const WorkerId dead = storage->list_workers(study.id, 10).front().worker.id;
  EXPECT_FALSE(worker_row(dead).stopped_at.has_value());
  EXPECT_EQ(storage->requeue_stale_runs(study.id, std::chrono::seconds(3600)), 1);
  EXPECT_TRUE(worker_row(dead).stopped_at.has_value());
  EXPECT_TRUE(worker_row(dead).lost());

  const auto me = storage->register_worker(study.id);
  ASSERT_TRUE(storage->claim_run(study.id, me.id).has_value());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // Silent past a stale limit of 0 s: its run goes back and it is lost...
  EXPECT_EQ(storage->requeue_stale_runs(study.id, std::chrono::seconds(0)), 1);
  EXPECT_TRUE(worker_row(me.id).lost());
  // ... until it heartbeats again.
  storage->heartbeat(me.id);
  EXPECT_FALSE(worker_row(me.id).stopped_at.has_value());
  storage->unregister_worker(me.id);
  EXPECT_TRUE(worker_row(me.id).stopped_at.has_value());
  EXPECT_FALSE(worker_row(me.id).lost());
  // A batch job that ended: stopped, lost.
  const auto other = storage->register_worker(study.id);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  storage->mark_worker_lost(other.id);
  EXPECT_TRUE(worker_row(other.id).lost());
}

TEST_P(StorageBackends, TwoProcessesWritingAtOnceNeverSeeDatabaseLocked) {
  constexpr int kRuns = 300;
  StudyId study_id = 0;
  {
    auto storage = open();
    study_id = storage->open_study("a").id;
    const auto trial = storage->add_trial(study_id, TrialSpec{"", {}, "", {}});
    storage->enqueue_runs(trial.id, repeats(kRuns));
  }
  std::vector<pid_t> children;
  for (int p = 0; p < 2; ++p) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      int code = 0;
      try {
        auto own = open_storage(url());  // each process its own connection
        const auto worker = own->register_worker(study_id);
        while (const auto run = own->claim_run(study_id, worker.id)) {
          own->heartbeat(worker.id);
          if (!own->finish_run(run->id, worker.id, ok_result(0.1 * p))) code = 3;
          // Extra writers on other tables at the same time.
          const auto t = own->add_trial(
              study_id, TrialSpec{"w" + std::to_string(p), {}, std::to_string(run->id), {}});
          own->set_trial_state(t.id, TrialState::complete, 1.0);
        }
      } catch (const std::exception& e) {
        fprintf(stderr, "child %d: %s\n", p, e.what());
        code = 2;
      }
      _exit(code);
    }
    children.push_back(child);
  }
  for (const pid_t child : children) {
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  auto storage = open();
  const auto runs = storage->list_runs(study_id);
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(kRuns));
  for (const auto& run : runs) {
    EXPECT_EQ(run.state, RunState::finished);
    EXPECT_EQ(run.attempts, 1);
  }
  EXPECT_EQ(storage->counts(study_id).trials, 1 + kRuns);
}

TEST(SqliteStorage, RejectsUnknownSchemesAndForeignFiles) {
  EXPECT_THROW(open_storage("mysql://x"), InputError);
  EXPECT_THROW(open_storage("sqlite:"), InputError);
  EXPECT_THROW(open_storage("postgresql:host/db"), InputError);
  TempDir dir;
  { auto other = open_storage("sqlite:" + (dir / "x.db").string()); }
  // A database of somebody else's is refused, not silently extended.
  const std::string foreign = (dir / "foreign.db").string();
  {
    sqlite::Connection connection(foreign);
    connection.exec("CREATE TABLE photos(id INTEGER PRIMARY KEY)");
  }
  EXPECT_THROW(open_storage("sqlite:" + foreign), InputError);
}

}  // namespace
}  // namespace slamtune::storage
