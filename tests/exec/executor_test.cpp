#include "exec/executor.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <thread>

#include "../target/fixture.hpp"
#include "core/input_error.hpp"
#include "core/statistics.hpp"
#include "exec/run_statistics.hpp"

namespace slamtune::exec {
namespace {

using slamtune::testing::make_sequence;
using slamtune::testing::program;
using slamtune::testing::TempDir;

target::TargetSpec fake_spec(const target::SequenceRef& sequence) {
  target::TargetSpec spec;
  spec.kind = target::TargetKind::command;
  spec.executable = program("fake_slam").string();
  spec.command = {
      "{executable}", "--mode",   "{param:mode}",  "--truth",  sequence.ground_truth->string(),
      "--frames",     "10",       "--output",      "{output}", "--seed",
      "{seed}",       "--cpu-ms", "{param:cpu_ms}"};
  spec.timeout = std::chrono::seconds(20);
  return spec;
}

Config mode(const std::string& name, std::int64_t cpu_ms = 0) {
  return {{"mode", name}, {"cpu_ms", cpu_ms}};
}

class ExecutorTest : public ::testing::Test {
 protected:
  TempDir dir;
  target::SequenceRef sequence = make_sequence(dir.path(), 10);
  std::unique_ptr<target::Target> target = target::make_target(fake_spec(sequence));
  std::unique_ptr<storage::Storage> storage =
      storage::open_storage("sqlite:" + (dir / "s.db").string());
  storage::StudyInfo study = storage->open_study("t");

  std::vector<storage::RunId> queue(const Config& config, int repeats,
                                    const std::string& step = "run") {
    const auto trial = storage->add_trial(study.id, storage::TrialSpec{step, config, "", {}});
    std::vector<storage::RunSpec> specs;
    for (int i = 0; i < repeats; ++i)
      specs.push_back(storage::RunSpec{"seq", sequence.path.string(), 0, 10,
                                       100u + static_cast<unsigned>(i), 1.0, i});
    return storage->enqueue_runs(trial.id, specs);
  }
  RunResolver resolver() {
    return [this](const storage::RunRecord&, const storage::TrialRecord& trial) {
      return RunContext{target.get(), sequence, trial.config};
    };
  }
  ExecutorOptions options(std::size_t jobs = 2) {
    ExecutorOptions o;
    o.jobs = jobs;
    o.work_root = dir / "runs";
    o.progress = ProgressMode::none;
    return o;
  }
};

TEST_F(ExecutorTest, FailuresAreStoredAsOutcomesAndTheRestStillRuns) {
  const auto segv = queue(mode("segv"), 2);
  const auto garbage = queue(mode("garbage"), 1);
  const auto silent = queue(mode("silent"), 1);
  const auto good = queue(mode("good"), 6);
  std::atomic<bool> never{false};
  auto o = options();
  o.cancel = &never;
  const ExecutorReport report = Executor(*storage, o).drain(study.id, resolver());
  EXPECT_EQ(report.finished, 10);
  EXPECT_EQ(report.failed, 4);
  EXPECT_FALSE(report.cancelled);
  for (const storage::RunId id : segv) {
    const auto run = storage->run(id);
    EXPECT_EQ(run.result->outcome, target::Outcome::crashed);
    EXPECT_EQ(run.result->signal, SIGSEGV);
    EXPECT_NE(run.result->stderr_tail.find("about to crash"), std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(run.result->stderr_log));
  }
  EXPECT_EQ(storage->run(garbage[0]).result->outcome, target::Outcome::invalid_trajectory);
  EXPECT_EQ(storage->run(silent[0]).result->outcome, target::Outcome::no_trajectory);
  std::vector<storage::RunRecord> good_runs;
  std::vector<double> ates;
  for (const storage::RunId id : good) {
    good_runs.push_back(storage->run(id));
    ASSERT_TRUE(good_runs.back().result->ate_rmse().has_value());
    ates.push_back(*good_runs.back().result->ate_rmse());
    EXPECT_GT(good_runs.back().result->peak_rss_kb, 0);
  }
  // Distinct seeds, distinct results; statistics over exactly these.
  EXPECT_NE(ates[0], ates[1]);
  const RunStatistics s = summarize_runs(good_runs);
  const auto ci = mean_confidence_interval(ates);
  EXPECT_EQ(s.ok, 6);
  EXPECT_DOUBLE_EQ(s.ate.mean, ci.mean);
  EXPECT_DOUBLE_EQ(s.ate.half_width, ci.half_width);
  // Failures sit beside the statistics, not in them.
  std::vector<storage::RunRecord> all = storage->list_runs(study.id);
  const RunStatistics mixed = summarize_runs(all);
  EXPECT_EQ(mixed.runs, 10);
  EXPECT_EQ(mixed.ok, 6);
  EXPECT_EQ(mixed.failed, 4);
  EXPECT_DOUBLE_EQ(mixed.ate.mean, ci.mean);
  EXPECT_EQ(mixed.by_outcome.at(target::Outcome::crashed), 2);
  const auto json = to_json(mixed);
  EXPECT_EQ(json["outcomes"]["crashed"], 2);
  EXPECT_EQ(json["ate_rmse"]["n"], 6);
}

TEST_F(ExecutorTest, CancelKillsChildrenMarksRunsInterruptedAndResumeFinishesThem) {
  const auto ids = queue(mode("hang"), 4);
  std::atomic<bool> cancel{false};
  auto o = options(2);
  o.cancel = &cancel;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    cancel = true;
  });
  const auto start = std::chrono::steady_clock::now();
  const ExecutorReport report = Executor(*storage, o).drain(study.id, resolver());
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  EXPECT_TRUE(report.cancelled);
  EXPECT_EQ(report.interrupted, 2);  // the two running ones; two were never launched
  const auto counts = storage->counts(study.id);
  EXPECT_EQ(counts.runs_by_state.at(storage::RunState::interrupted), 2);
  EXPECT_EQ(counts.runs_by_state.at(storage::RunState::queued), 2);
  EXPECT_EQ(counts.runs_by_state.count(storage::RunState::running), 0u);

  // Resume (with a target that now completes): the interrupted runs are queued again.
  target = target::make_target(fake_spec(sequence));
  std::atomic<bool> never{false};
  o.cancel = &never;
  const ExecutorReport resumed =
      Executor(*storage, o)
          .drain(study.id, [this](const storage::RunRecord&, const storage::TrialRecord&) {
            return RunContext{target.get(), sequence, mode("good")};
          });
  EXPECT_EQ(resumed.requeued, 2);
  EXPECT_EQ(resumed.finished, 4);
  for (const storage::RunId id : ids) {
    const auto run = storage->run(id);
    EXPECT_EQ(run.state, storage::RunState::finished);
    EXPECT_EQ(run.result->outcome, target::Outcome::ok);
  }
}

TEST_F(ExecutorTest, BadInputStopsTheDrainAndIsRethrown) {
  queue(Config{{"mode", std::string("good")}, {"cpu_ms", std::int64_t{0}}, {"typo", true}}, 3);
  std::atomic<bool> never{false};
  auto o = options(1);
  o.cancel = &never;
  EXPECT_THROW(Executor(*storage, o).drain(study.id, resolver()), InputError);
  const auto counts = storage->counts(study.id);
  EXPECT_EQ(counts.runs_by_state.count(storage::RunState::running), 0u);
  EXPECT_EQ(counts.runs_by_state.count(storage::RunState::finished), 0u);  // nothing scored falsely
}

TEST_F(ExecutorTest, StepFilterRunsOnlyThatStep) {
  queue(mode("good"), 2, "baseline");
  queue(mode("good"), 3, "train");
  std::atomic<bool> never{false};
  auto o = options(2);
  o.cancel = &never;
  o.step = "train";
  EXPECT_EQ(Executor(*storage, o).drain(study.id, resolver()).finished, 3);
  EXPECT_EQ(storage
                ->list_runs(study.id,
                            storage::RunFilter{std::nullopt, "baseline", storage::RunState::queued})
                .size(),
            2u);
}

}  // namespace
}  // namespace slamtune::exec
