// The dashboard reads of Storage (step summaries, failure causes, trial pages, workers, the
// change token) on a small study whose every number is known, and the read-only open: it
// refuses what is not a study, reads what is, writes nothing and lets no write through.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "../target/fixture.hpp"
#include "core/input_error.hpp"
#include "postgres_server.hpp"
#include "storage/storage.hpp"

namespace slamtune::storage {
namespace {

using slamtune::testing::TempDir;

RunResultRecord result(target::Outcome outcome, double ate, const std::string& cause = "") {
  RunResultRecord r;
  r.outcome = outcome;
  r.cause = cause;
  if (outcome == target::Outcome::ok) r.metrics = {{"ate_rmse", ate}};
  r.wall_seconds = 1.0;
  return r;
}

// Study "s": step "baseline" with 1 trial of 3 runs (2 ok, 1 crashed "exit 3"), step "train"
// with 10 trials (number 1..10, objective 10 - i for i < 8, none for the last two) of 1 run each
// (trial 9's crashed "exit 3", trial 10's queued, the others ok), and a worker.
struct SmallStudy {
  std::unique_ptr<Storage> storage;
  StudyId study = 0;
  WorkerId worker = 0;
  void finish_next(const RunResultRecord& r) {
    const auto run = storage->claim_run(study, worker);
    ASSERT_TRUE(run.has_value());
    ASSERT_TRUE(storage->finish_run(run->id, worker, r));
  }
};

SmallStudy make_small_study(const std::string& url) {
  SmallStudy s;
  s.storage = open_storage(url);
  s.study = s.storage->open_study("s").id;
  s.worker = s.storage->register_worker(s.study).id;
  const auto baseline = s.storage->add_trial(s.study, {"baseline", Config{{"a", 1.0}}, "", {}});
  std::vector<RunSpec> three;
  for (int i = 0; i < 3; ++i) three.push_back({"seq", "/d/seq", 0, 10, 7, 1.0, i});
  s.storage->enqueue_runs(baseline.id, three);
  s.finish_next(result(target::Outcome::ok, 1.0));
  s.finish_next(result(target::Outcome::ok, 1.2));
  s.finish_next(result(target::Outcome::crashed, 0.0, "exit 3"));
  for (int i = 0; i < 10; ++i) {
    std::string key = "t";  // (not "t" + to_string: GCC 12 warns of a false overlap there)
    key += std::to_string(i);
    const auto trial = s.storage->add_trial(s.study, {"train", Config{{"a", 2.0 + i}}, key, {}});
    const RunSpec one{"seq", "/d/seq", 0, 10, 7, 1.0, 0};
    s.storage->enqueue_runs(trial.id, std::span(&one, 1));
    if (i < 8) {
      s.finish_next(result(target::Outcome::ok, 10.0 - i));
      s.storage->set_trial_state(trial.id, TrialState::complete, 10.0 - i);
    } else if (i == 8) {
      s.finish_next(result(target::Outcome::crashed, 0.0, "exit 3"));
      s.storage->set_trial_state(trial.id, TrialState::failed);
    }
  }
  return s;
}

// The same answers from both backends: SQLite in memory, PostgreSQL on the test server.
class DashboardReads : public ::testing::TestWithParam<std::string> {
 protected:
  std::string url() {
    return GetParam() == "sqlite" ? "sqlite::memory:"
                                  : slamtune::testing::PostgresServer::fresh_database();
  }
};
INSTANTIATE_TEST_SUITE_P(Backend, DashboardReads, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& backend) { return backend.param; });

// What a step summary counts: its trials, and its runs by state.
struct StepCounts {
  std::int64_t trials, finished, failed, running, queued;
};

void expect_counts(const StepSummary& summary, const std::string& step, const StepCounts& counts) {
  SCOPED_TRACE(step);
  EXPECT_EQ(summary.step, step);
  EXPECT_EQ(summary.trials, counts.trials);
  EXPECT_EQ(summary.finished, counts.finished);
  EXPECT_EQ(summary.failed, counts.failed);
  EXPECT_EQ(summary.running, counts.running);
  EXPECT_EQ(summary.queued, counts.queued);
}

TEST_P(DashboardReads, StepSummariesCountEveryStepsRuns) {
  auto s = make_small_study(url());
  const auto steps = s.storage->step_summaries(s.study);
  ASSERT_EQ(steps.size(), 2u);
  expect_counts(steps[0], "baseline", {1, 3, 1, 0, 0});
  EXPECT_FALSE(steps[0].best_objective.has_value());
  expect_counts(steps[1], "train", {10, 9, 1, 0, 1});
  ASSERT_TRUE(steps[1].best_objective.has_value());
  EXPECT_DOUBLE_EQ(*steps[1].best_objective, 3.0);
  EXPECT_GT(steps[1].first_started_at, 0.0);
  EXPECT_GE(steps[1].last_finished_at, steps[1].first_started_at);
  EXPECT_GE(steps[1].last_activity_at, steps[1].last_finished_at);
}

// A step's trials need not be consecutive: a baseline trial added after the train step's counts
// for the baseline, its running run as running.
TEST_P(DashboardReads, StepSummariesCountEachRunForItsTrialsStep) {
  auto s = make_small_study(url());
  const auto late = s.storage->add_trial(s.study, {"baseline", Config{{"a", 0.5}}, "late", {}});
  const std::vector<RunSpec> two{{"seq", "/d/seq", 0, 10, 7, 1.0, 0},
                                 {"seq", "/d/seq", 0, 10, 7, 1.0, 1}};
  s.storage->enqueue_runs(late.id, two);
  // The train step's queued run is older: claim it and the first of the late ones.
  ASSERT_EQ(s.storage->claim_runs(s.study, s.worker, 2, std::nullopt).size(), 2u);
  const auto steps = s.storage->step_summaries(s.study);
  ASSERT_EQ(steps.size(), 2u);
  expect_counts(steps[0], "baseline", {2, 3, 1, 1, 1});
  expect_counts(steps[1], "train", {10, 9, 1, 1, 0});
  EXPECT_GE(steps[0].last_activity_at, steps[1].last_finished_at);
}

TEST_P(DashboardReads, FailureCausesAreGroupedAndCounted) {
  auto s = make_small_study(url());
  const auto all = s.storage->failure_causes(s.study, std::nullopt, 10);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].outcome, target::Outcome::crashed);
  EXPECT_EQ(all[0].cause, "exit 3");
  EXPECT_EQ(all[0].runs, 2);
  const auto train = s.storage->failure_causes(s.study, "train", 10);
  ASSERT_EQ(train.size(), 1u);
  EXPECT_EQ(train[0].runs, 1);
  EXPECT_TRUE(s.storage->failure_causes(s.study, "nothing", 10).empty());
}

TEST_P(DashboardReads, TrialPagesSortFilterAndSlice) {
  auto s = make_small_study(url());
  TrialQuery by_objective;
  by_objective.step = "train";
  by_objective.sort = TrialSort::objective;
  by_objective.limit = 3;
  auto page = s.storage->trial_page(s.study, by_objective);
  EXPECT_EQ(page.total, 10);
  ASSERT_EQ(page.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(*page.rows[0].trial.objective, 3.0);  // trial number 8
  EXPECT_EQ(page.rows[0].trial.number, 8);
  EXPECT_EQ(page.rows[0].runs, 1);
  EXPECT_EQ(page.rows[0].finished, 1);
  EXPECT_DOUBLE_EQ(*page.rows[2].trial.objective, 5.0);

  // Without an objective last, in both directions.
  by_objective.offset = 8;
  page = s.storage->trial_page(s.study, by_objective);
  ASSERT_EQ(page.rows.size(), 2u);
  EXPECT_FALSE(page.rows[0].trial.objective.has_value());
  EXPECT_EQ(page.rows[0].trial.number, 9);
  EXPECT_EQ(page.rows[0].failed, 1);
  EXPECT_EQ(page.rows[1].queued, 1);
  by_objective.descending = true;
  by_objective.offset = 0;
  page = s.storage->trial_page(s.study, by_objective);
  EXPECT_DOUBLE_EQ(*page.rows[0].trial.objective, 10.0);
  by_objective.offset = 9;
  EXPECT_FALSE(s.storage->trial_page(s.study, by_objective).rows[0].trial.objective.has_value());

  TrialQuery failed_only;
  failed_only.state = TrialState::failed;
  page = s.storage->trial_page(s.study, failed_only);
  ASSERT_EQ(page.total, 1);
  EXPECT_EQ(page.rows[0].trial.number, 9);

  TrialQuery text;
  text.config_contains = "t7";  // the key of trial number 8
  page = s.storage->trial_page(s.study, text);
  ASSERT_EQ(page.total, 1);
  EXPECT_EQ(page.rows[0].trial.number, 8);

  TrialQuery past_end;
  past_end.offset = 100;
  page = s.storage->trial_page(s.study, past_end);
  EXPECT_EQ(page.total, 11);
  EXPECT_TRUE(page.rows.empty());

  TrialQuery latest_first;
  latest_first.sort = TrialSort::finished_at;
  latest_first.descending = true;
  latest_first.limit = 1;
  EXPECT_EQ(s.storage->trial_page(s.study, latest_first).rows.at(0).trial.number, 9);

  ASSERT_TRUE(s.storage->trial_by_number(s.study, 4).has_value());
  EXPECT_EQ(s.storage->trial_by_number(s.study, 4)->key, "t3");
  EXPECT_FALSE(s.storage->trial_by_number(s.study, 11).has_value());
}

TEST_P(DashboardReads, WorkersAndTheChangeTokenFollowTheRuns) {
  auto s = make_small_study(url());
  const auto workers = s.storage->list_workers(s.study, 10);
  ASSERT_EQ(workers.size(), 1u);
  EXPECT_EQ(workers[0].finished, 12);
  EXPECT_EQ(workers[0].running, 0);
  EXPECT_FALSE(workers[0].stopped_at.has_value());

  const auto before = s.storage->change_token(s.study);
  EXPECT_EQ(s.storage->change_token(s.study), before);  // nothing changed: same token
  const auto claimed = s.storage->claim_run(s.study, s.worker);
  ASSERT_TRUE(claimed.has_value());
  const auto running = s.storage->change_token(s.study);
  EXPECT_NE(running, before);
  EXPECT_EQ(s.storage->list_workers(s.study, 10)[0].running, 1);
  ASSERT_TRUE(s.storage->finish_run(claimed->id, s.worker, result(target::Outcome::ok, 2.0)));
  const auto finished = s.storage->change_token(s.study);
  EXPECT_NE(finished, running);
  s.storage->set_trial_state(claimed->trial, TrialState::complete, 2.0);
  EXPECT_NE(s.storage->change_token(s.study), finished);
}

std::uint64_t run_rows(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db, "SELECT count(*) FROM runs", -1, &stmt, nullptr);
  sqlite3_step(stmt);
  const auto rows = static_cast<std::uint64_t>(sqlite3_column_int64(stmt, 0));
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return rows;
}

TEST(ReadOnlyStorage, RefusesWhatIsNotAStudyAndWritesNothing) {
  TempDir dir;
  const auto missing = dir / "missing.db";
  EXPECT_THROW(open_storage_read_only("sqlite:" + missing.string()), InputError);
  EXPECT_FALSE(std::filesystem::exists(missing));  // nothing created
  std::ofstream(dir / "text.db") << "not a database";
  EXPECT_THROW(open_storage_read_only("sqlite:" + (dir / "text.db").string()), InputError);
  EXPECT_THROW(open_storage_read_only("sqlite:"), InputError);

  const auto file = dir / "study.db";
  { auto s = make_small_study("sqlite:" + file.string()); }
  const auto size = std::filesystem::file_size(file);
  const auto mtime = std::filesystem::last_write_time(file);
  const auto rows = run_rows(file);
  auto reader = open_storage_read_only("sqlite:" + file.string());
  const auto info = reader->find_study("s");
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(reader->step_summaries(info->id).size(), 2u);
  EXPECT_EQ(reader->trial_page(info->id, {}).total, 11);
  EXPECT_FALSE(reader->change_token(info->id).empty());
  // Every write is refused by SQLite itself, not by a convention.
  EXPECT_ANY_THROW(reader->open_study("new"));
  EXPECT_ANY_THROW(reader->set_study_value(info->id, "k", 1));
  EXPECT_ANY_THROW(reader->register_worker(info->id));
  EXPECT_ANY_THROW(reader->requeue_stale_runs(info->id, std::chrono::seconds(1)));
  reader.reset();
  EXPECT_EQ(std::filesystem::file_size(file), size);
  EXPECT_EQ(std::filesystem::last_write_time(file), mtime);
  EXPECT_EQ(run_rows(file), rows);
  EXPECT_FALSE(open_storage("sqlite:" + file.string())->find_study("new").has_value());
}

}  // namespace
}  // namespace slamtune::storage
