// The train step's loop against executors whose runs end out of order: a worker that dies
// holding a run (in doubt until the stale limit), and a GA whose generation can be queued at
// once. Time is counted in ticks of a model cluster, so the tests are exact and fast.
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <tuple>

#include "core/random.hpp"
#include "method/pipeline.hpp"
#include "model_executor.hpp"
#include "optim/factory.hpp"

namespace slamtune::method {
namespace {

std::string study_text(const std::string& optimizer_and_budget) {
  return R"(study: model
seed: 3
target: {kind: stvo}
sequences:
  train: {path: /data/train, frames: "0:100"}
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
  b: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - train: {name: rs, sequences: [train], parameters: space, )" +
         optimizer_and_budget + "}\n";
}

exec::StudyInputs model_setup() {
  exec::StudyInputs setup;
  setup.space.add(Parameter::thesis("a", ParamType::kFloat, ParamValue{1.0}));
  setup.space.add(Parameter::thesis("b", ParamType::kFloat, ParamValue{1.0}));
  setup.sequences["train"] = {"train", "/data/train", 0, 100, 100};
  return setup;
}

// A model cluster of workers with one slot each, as `study run --executor workers` sees it: each
// tick every live worker finishes one queued run. With `one_dies`, a worker claims the first run
// of the train step and dies holding it: the run is in doubt until `stale_ticks` later, when the
// heartbeat rule queues it again. advance() returns once a run finished, as the worker pool's
// does; execute() waits for every run (what the pipeline used to wait for per batch).
class ModelCluster : public exec::RunExecutor {
 public:
  ModelCluster(storage::Storage& storage, std::size_t live_workers, bool one_dies, int stale_ticks)
      : storage_(storage),
        model_(storage),
        live_workers_(live_workers),
        one_dies_(one_dies),
        stale_ticks_(stale_ticks) {}

  std::size_t slots(storage::StudyId) override { return live_workers_ + (one_dies_ ? 1 : 0); }

  bool execute(storage::StudyId study, const std::string& step) override {
    while (unfinished(study) > 0) tick(study, step);
    return true;
  }

  bool advance(storage::StudyId study, const std::string& step, std::int64_t) override {
    const std::int64_t before = finished;
    while (unfinished(study) > 0 && finished == before) tick(study, step);
    return true;
  }

  std::int64_t finished = 0;           // runs the live workers finished
  std::int64_t finished_in_doubt = 0;  // of those, while the dead worker's run was in doubt
  std::int64_t idle_in_doubt = 0;      // worker ticks without a run while it was in doubt
  std::int64_t max_queued = 0;         // the most runs queued at once
  bool died = false;

 private:
  std::int64_t unfinished(storage::StudyId study) {
    std::int64_t n = 0;
    for (const auto& [state, count] : storage_.unfinished_runs(study)) n += count;
    return n;
  }

  void tick(storage::StudyId study, const std::string& step) {
    ++now_;
    const auto queued = storage_.unfinished_runs(study)[storage::RunState::queued];
    max_queued = std::max(max_queued, queued);
    if (one_dies_ && !died && step == "rs") {
      const auto dead = storage_.register_worker(study);
      if (storage_.claim_run(study, dead.id, step)) {
        died = true;
        dead_worker_ = dead.id;
        doubt_ends_ = now_ + stale_ticks_;
      }
    }
    if (in_doubt() && now_ >= doubt_ends_) {
      storage_.mark_worker_lost(*dead_worker_);
      storage_.requeue_stale_runs(study, std::chrono::seconds(3600));
      dead_worker_.reset();
    }
    if (live_.empty())
      for (std::size_t i = 0; i < live_workers_; ++i)
        live_.push_back(storage_.register_worker(study).id);
    for (const auto worker : live_) {
      if (const auto run = storage_.claim_run(study, worker, step)) {
        const auto trial = storage_.trial(run->trial);
        ASSERT_TRUE(storage_.finish_run(run->id, worker, model_.model(trial.config, run->spec)));
        ++finished;
        if (in_doubt()) ++finished_in_doubt;
      } else if (in_doubt()) {
        ++idle_in_doubt;
      }
    }
  }
  bool in_doubt() const { return dead_worker_.has_value(); }

  storage::Storage& storage_;
  testing::ModelExecutor model_;
  std::size_t live_workers_;
  bool one_dies_;
  int stale_ticks_;
  int now_ = 0;
  int doubt_ends_ = 0;
  std::optional<storage::WorkerId> dead_worker_;
  std::vector<storage::WorkerId> live_;
};

// Every train run once: no (trial, repeat) twice, each finished.
void expect_runs_exactly_once(storage::Storage& storage, std::size_t expected) {
  std::set<std::tuple<storage::TrialId, std::string, std::int64_t>> seen;
  const auto runs = storage.list_runs(1);
  for (const auto& run : runs) {
    EXPECT_EQ(run.state, storage::RunState::finished) << "run " << run.id;
    EXPECT_TRUE(seen.insert({run.trial, run.spec.sequence, run.spec.repeat}).second)
        << "run " << run.id << " duplicated";
  }
  EXPECT_EQ(runs.size(), expected);
}

TEST(TrainLoop, ALiveWorkerKeepsRunningNewRunsWhileADeadWorkersRunIsInDoubt) {
  const auto file = studyfile::parse_study_file(
      study_text("optimizer: {kind: random}, budget: {runs: 30}"), "/tmp/model.yaml");
  auto storage = storage::open_storage("sqlite::memory:");
  // One live worker and one that dies: the step keeps two trials out.
  ModelCluster cluster(*storage, 1, true, 10);
  std::ostringstream log;
  Pipeline(file, model_setup(), *storage, cluster, log, false).run();
  ASSERT_TRUE(cluster.died);
  // Before, the step waited for its batch of two: the live worker ran the other trial and then
  // sat idle for the rest of the stale limit.
  EXPECT_EQ(cluster.idle_in_doubt, 0) << log.str();
  EXPECT_GE(cluster.finished_in_doubt, 9);
  // The study has exactly the runs it asks for: the doubtful run was queued again (a second
  // attempt), not asked again.
  expect_runs_exactly_once(*storage, 30);
  std::int64_t retried = 0;
  for (const auto& run : storage->list_runs(1)) retried += run.attempts - 1;
  EXPECT_EQ(retried, 1);
  EXPECT_EQ(storage->list_trials(1, "rs").size(), 30u);
}

// A step started by an older slamtune (its batch stored, no telling order) resumes in whole
// batches, as it was run, so that it replays: the loop of before, whose batch kept the live
// worker idle for the rest of the stale limit (the defect the test above checks is gone).
TEST(TrainLoop, AStepStartedInWholeBatchesResumesSoAndThenWaitedForADeadWorker) {
  const auto file = studyfile::parse_study_file(
      study_text("optimizer: {kind: random}, budget: {runs: 30}"), "/tmp/model.yaml");
  auto storage = storage::open_storage("sqlite::memory:");
  ModelCluster cluster(*storage, 1, true, 10);
  std::ostringstream log;
  Pipeline pipeline(file, model_setup(), *storage, cluster, log, false);
  storage->set_study_value(pipeline.study_id(), "batch:rs", 2);
  pipeline.run();
  ASSERT_TRUE(cluster.died);
  EXPECT_EQ(cluster.idle_in_doubt, 9);
  expect_runs_exactly_once(*storage, 30);
  EXPECT_FALSE(storage->study_value(pipeline.study_id(), "slots:rs").has_value());
}

TEST(TrainLoop, AGeneticGenerationIsQueuedWholeForFewerWorkers) {
  const auto file = studyfile::parse_study_file(
      study_text("optimizer: {kind: ga, population: 4, generations: 3}, budget: {runs: 100}"),
      "/tmp/model.yaml");
  auto storage = storage::open_storage("sqlite::memory:");
  ModelCluster cluster(*storage, 2, false, 10);
  std::ostringstream log;
  Pipeline(file, model_setup(), *storage, cluster, log, false).run();
  // Two slots, yet the whole population of 4 was queued at once (before: 2 at a time).
  EXPECT_EQ(cluster.max_queued, 4) << log.str();
  expect_runs_exactly_once(*storage, 12);
}

// With one slot the step is the sequential loop: the stored trials are those an optimiser of the
// same seed gives when asked one trial at a time and told each result before the next ask, even
// for a GA, whose generation is queued ahead.
TEST(TrainLoop, OneSlotGivesTheTrialsOfAskingOneAtATime) {
  for (const std::string optimizer : {"{kind: ga, population: 4, generations: 3}", "{kind: grid}",
                                      "{kind: random}", "{kind: tpe, n_startup: 4}"}) {
    const std::string text = study_text("optimizer: " + optimizer + ", budget: {runs: 10}");
    const auto file = studyfile::parse_study_file(text, "/tmp/model.yaml");
    auto storage = storage::open_storage("sqlite::memory:");
    testing::ModelExecutor executor(*storage);
    std::ostringstream log;
    Pipeline(file, model_setup(), *storage, executor, log, false).run();
    const auto stored = storage->list_trials(1, "rs");
    ASSERT_FALSE(stored.empty()) << optimizer;

    // The pipeline's space: the whole of the setup's (`parameters: space`), in its order.
    const exec::StudyInputs setup = model_setup();
    SearchSpace space;
    for (const auto& p : setup.space.parameters()) space.add(p);
    const auto& step = std::get<studyfile::TrainStep>(file.steps.front());
    auto sequential =
        optim::make_optimizer(step.optimizer, "/tmp/model.yaml", space, derive_seed(file.seed, 7));
    for (const auto& trial : stored) {
      const auto asked = sequential->ask(1);
      ASSERT_EQ(asked.size(), 1u) << optimizer;
      EXPECT_EQ(config_key(asked[0].config), config_key(trial.config))
          << optimizer << " trial " << trial.number;
      sequential->tell(asked[0].id, trial.objective ? optim::Outcome::success(*trial.objective)
                                                    : optim::Outcome::failure());
    }
  }
}

// A time budget counts the runs still out: a generation of 8 queued ahead with 2 slots does
// not spend more than the 2-at-a-time loop did (4 runs of 0.5 s at 2 in parallel = 1 s).
TEST(TrainLoop, AWindowWiderThanTheSlotsDoesNotOverspendATimeBudget) {
  const auto file = studyfile::parse_study_file(
      study_text("optimizer: {kind: ga, population: 8, generations: 3}, budget: {time: 1s}"),
      "/tmp/model.yaml");
  auto storage = storage::open_storage("sqlite::memory:");
  ModelCluster cluster(*storage, 2, false, 10);
  std::ostringstream log;
  Pipeline(file, model_setup(), *storage, cluster, log, false).run();
  expect_runs_exactly_once(*storage, 4);
  const auto done = storage->study_value(1, "done:rs");
  ASSERT_TRUE(done.has_value());
  EXPECT_DOUBLE_EQ(done->at("run_seconds").get<double>(), 1.0);
}

}  // namespace
}  // namespace slamtune::method
