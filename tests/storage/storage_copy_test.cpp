// storage copy: a study moves SQLite -> PostgreSQL -> SQLite and arrives the same, with its
// unfinished runs queued again; a destination that already has the study is refused.
#include <gtest/gtest.h>

#include <string>

#include "../target/fixture.hpp"
#include "core/input_error.hpp"
#include "postgres_server.hpp"
#include "storage/storage.hpp"
#include "storage/storage_copy.hpp"

namespace slamtune::storage {
namespace {

using slamtune::testing::TempDir;

// A small study with every kind of state the pipeline leaves behind.
StudyId fill(Storage& storage) {
  const auto study = storage.open_study("moved", {{"seed", 7}, {"study_file", "/x/study.yaml"}});
  storage.set_study_value(study.id, "step_done:baseline", true);
  storage.set_study_value(study.id, "optimizer:rs", {{"generation", 3}, {"state", {1, 2, 3}}});
  const auto base = storage.add_trial(study.id, TrialSpec{"baseline", {{"x", 1.5}}, "default", {}});
  const auto train = storage.add_trial(
      study.id,
      TrialSpec{"rs", {{"x", 0.25}, {"n", std::int64_t{4}}}, "t0", {{"optimizer_id", 0}}});
  storage.set_trial_state(base.id, TrialState::complete, 0.5);
  storage.set_trial_state(train.id, TrialState::running, std::nullopt);
  std::vector<RunSpec> specs;
  for (int i = 0; i < 4; ++i)
    specs.push_back(RunSpec{"seq", "/data/seq", 0, 50, 100u + static_cast<unsigned>(i), 0.5, i});
  storage.enqueue_runs(base.id, specs);
  storage.enqueue_runs(train.id, std::span(specs).first(2));
  const auto worker = storage.register_worker(study.id);
  for (int i = 0; i < 3; ++i) {
    const auto run = storage.claim_run(study.id, worker.id);
    RunResultRecord result;
    result.outcome = i == 2 ? target::Outcome::crashed : target::Outcome::ok;
    result.cause = i == 2 ? "killed by SIGSEGV" : "";
    result.signal = i == 2 ? std::optional<int>(11) : std::nullopt;
    result.exit_code = i == 2 ? std::nullopt : std::optional<int>(0);
    result.metrics = {{"ate_rmse", 0.1 * (i + 1)}};
    // Every field distinct, so that a result column bound in the wrong place shows.
    result.wall_seconds = 1.25 + i;
    result.cpu_seconds = 0.75 + i;
    result.peak_rss_kb = 1234 + i;
    result.workdir = "/work/run-" + std::to_string(i);
    result.stdout_log = result.workdir + "/stdout.log";
    result.stderr_log = result.workdir + "/stderr.log";
    result.trajectory = result.workdir + "/trajectory.txt";
    result.stderr_tail = "line <b>";
    EXPECT_TRUE(storage.finish_run(run->id, worker.id, result));
  }
  storage.claim_run(study.id, worker.id);  // left running: arrives queued
  return study.id;
}

void expect_same(Storage& a, StudyId sa, Storage& b, StudyId sb) {
  EXPECT_EQ(a.study_values(sa), b.study_values(sb));
  const auto ta = a.list_trials(sa), tb = b.list_trials(sb);
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].number, tb[i].number);
    EXPECT_EQ(ta[i].step, tb[i].step);
    EXPECT_EQ(ta[i].key, tb[i].key);
    EXPECT_EQ(ta[i].config, tb[i].config);
    EXPECT_EQ(ta[i].state, tb[i].state);
    EXPECT_EQ(ta[i].objective, tb[i].objective);
    EXPECT_EQ(ta[i].attributes, tb[i].attributes);
  }
  const auto ra = a.list_runs(sa), rb = b.list_runs(sb);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].spec.seed, rb[i].spec.seed);
    EXPECT_EQ(ra[i].spec.fidelity, rb[i].spec.fidelity);
    EXPECT_EQ(ra[i].spec.repeat, rb[i].spec.repeat);
    const bool finished = ra[i].state == RunState::finished;
    EXPECT_EQ(rb[i].state, finished ? RunState::finished : RunState::queued);
    ASSERT_EQ(ra[i].result.has_value() && finished, rb[i].result.has_value());
    if (!finished) continue;
    EXPECT_EQ(ra[i].finished_at, rb[i].finished_at);
    EXPECT_EQ(ra[i].result->outcome, rb[i].result->outcome);
    EXPECT_EQ(ra[i].result->cause, rb[i].result->cause);
    EXPECT_EQ(ra[i].result->signal, rb[i].result->signal);
    EXPECT_EQ(ra[i].result->exit_code, rb[i].result->exit_code);
    EXPECT_EQ(ra[i].result->metrics, rb[i].result->metrics);
    EXPECT_EQ(ra[i].result->peak_rss_kb, rb[i].result->peak_rss_kb);
    EXPECT_EQ(ra[i].result->wall_seconds, rb[i].result->wall_seconds);
    EXPECT_EQ(ra[i].result->cpu_seconds, rb[i].result->cpu_seconds);
    EXPECT_EQ(ra[i].result->workdir, rb[i].result->workdir);
    EXPECT_EQ(ra[i].result->stdout_log, rb[i].result->stdout_log);
    EXPECT_EQ(ra[i].result->stderr_log, rb[i].result->stderr_log);
    EXPECT_EQ(ra[i].result->trajectory, rb[i].result->trajectory);
    EXPECT_EQ(ra[i].result->stderr_tail, rb[i].result->stderr_tail);
  }
}

TEST(StorageCopy, AStudyMovesToPostgresAndBackUnchanged) {
  TempDir dir;
  auto laptop = open_storage("sqlite:" + (dir / "laptop.db").string());
  const StudyId original = fill(*laptop);
  // The laptop holds what its worker stored (the copies below are compared with it).
  int finished = 0;
  for (const auto& run : laptop->list_runs(original)) {
    if (run.state != RunState::finished) continue;
    ASSERT_TRUE(run.result.has_value());
    const auto& r = *run.result;
    const int i = finished++;  // fill()'s i, the runs finish in their order
    const std::string workdir = "/work/run-" + std::to_string(i);
    EXPECT_EQ(r.workdir, workdir);
    EXPECT_EQ(r.stdout_log, workdir + "/stdout.log");
    EXPECT_EQ(r.stderr_log, workdir + "/stderr.log");
    EXPECT_EQ(r.trajectory, workdir + "/trajectory.txt");
    EXPECT_EQ(r.wall_seconds, 1.25 + i);
    EXPECT_EQ(r.cpu_seconds, 0.75 + i);
    EXPECT_EQ(r.stderr_tail, "line <b>");
  }
  EXPECT_EQ(finished, 3);
  const std::string url = slamtune::testing::PostgresServer::fresh_database();
  ASSERT_FALSE(url.empty());
  auto cluster = open_storage(url);

  const auto report = copy_studies(*laptop, *cluster, std::string("moved"));
  EXPECT_EQ(report.studies, std::vector<std::string>{"moved"});
  EXPECT_EQ(report.trials, 2);
  EXPECT_EQ(report.runs, 6);
  EXPECT_EQ(report.requeued, 1);
  const auto copied = cluster->find_study("moved");
  ASSERT_TRUE(copied.has_value());
  EXPECT_EQ(copied->attributes["seed"], 7);
  expect_same(*laptop, original, *cluster, copied->id);
  // The copy is a working study: its queued runs can be claimed there.
  const auto worker = cluster->register_worker(copied->id);
  EXPECT_TRUE(cluster->claim_run(copied->id, worker.id).has_value());

  // Twice into the same place is refused before anything is written.
  EXPECT_THROW(copy_studies(*laptop, *cluster, std::nullopt), InputError);
  EXPECT_THROW(copy_studies(*laptop, *cluster, std::string("absent")), InputError);

  auto back = open_storage("sqlite:" + (dir / "back.db").string());
  copy_studies(*cluster, *back, std::nullopt);
  const auto returned = back->find_study("moved");
  ASSERT_TRUE(returned.has_value());
  EXPECT_EQ(back->list_runs(returned->id).size(), 6u);
  expect_same(*cluster, copied->id, *back, returned->id);
  EXPECT_EQ(back->counts(returned->id).finished_by_outcome.at(target::Outcome::crashed), 1);
}

}  // namespace
}  // namespace slamtune::storage
