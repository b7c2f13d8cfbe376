// Is the driver's ask/tell loop the bottleneck of a study run by workers? (issue 17: with 100
// simulated workers and no-op runs, >= 500 runs/s.) The driver is the real pipeline with the
// workers executor (`study run --executor workers`); the workers are threads with a connection
// each that claim a run, score it with a model of a SLAM system in microseconds, and store it.
//   build/bin/driver_loop [--storage URL] [--workers 100] [--runs 5000] [--optimizer random]
// Without --storage a private PostgreSQL server is started (scripts/postgres-private.sh).
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "bench_cli.hpp"
#include "exec/worker_pool_executor.hpp"
#include "method/pipeline.hpp"
#include "private_postgres.hpp"
#include "storage/storage.hpp"
#include "studyfile/study_file.hpp"

using namespace slamtune;

namespace {
// Splits the driver's time: waiting for workers (execute) against everything else (asks,
// tells, trials and runs written, results read).
class TimedExecutor : public exec::RunExecutor {
 public:
  explicit TimedExecutor(exec::RunExecutor& inner) : inner_(inner) {}
  bool execute(storage::StudyId study, const std::string& step) override {
    const auto start = std::chrono::steady_clock::now();
    const bool ok = inner_.execute(study, step);
    waiting += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++rounds;
    return ok;
  }
  // A train step waits for one finished run at a time (it tells it and queues the next).
  bool advance(storage::StudyId study, const std::string& step,
               std::int64_t queued_since) override {
    const auto start = std::chrono::steady_clock::now();
    const bool ok = inner_.advance(study, step, queued_since);
    waiting += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++rounds;
    return ok;
  }
  std::size_t slots(storage::StudyId study) override { return inner_.slots(study); }
  double waiting = 0.0;
  int rounds = 0;

 private:
  exec::RunExecutor& inner_;
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs per second of a study driven through the workers executor"};
  std::string url;
  int workers = 100;
  long runs = 5000;
  std::string optimizer = "random";
  app.add_option("--storage", url, "storage URL (default: a private PostgreSQL server)");
  app.add_option("--workers", workers, "simulated workers (threads)")->check(bench::at_least(1));
  app.add_option("--runs", runs, "training budget in runs")->check(bench::at_least(10L));
  app.add_option("--optimizer", optimizer, "random, tpe, ga ...")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::optional<bench::PrivatePostgres> server;
  if (url.empty()) url = server.emplace().url();
  const std::string name = fmt::format("driver-loop-{}", ::getpid());
  const std::string text = fmt::format(R"(study: {}
seed: 3
workers: {}
target: {{kind: stvo}}
sequences:
  train: {{path: /data/train, frames: "0:100"}}
space:
  a: {{type: float, default: 1.0, min: 0.5, max: 2.0}}
  b: {{type: float, default: 1.0, min: 0.5, max: 2.0}}
  c: {{type: float, default: 1.0, min: 0.5, max: 2.0}}
steps:
  - train: {{name: rs, sequences: [train], optimizer: {{kind: {}}}, budget: {{runs: {}}}}}
)",
                                       name, workers, optimizer, runs);
  const auto file = studyfile::parse_study_file(text, "/tmp/driver-loop.yaml");
  exec::StudyInputs setup;
  setup.space.add(Parameter::thesis("a", ParamType::kFloat, ParamValue{1.0}));
  setup.space.add(Parameter::thesis("b", ParamType::kFloat, ParamValue{1.0}));
  setup.space.add(Parameter::thesis("c", ParamType::kFloat, ParamValue{1.0}));
  setup.sequences["train"] = {"train", "/data/train", 0, 100, 100};

  auto storage = storage::open_storage(url);
  exec::WorkerPoolOptions pool;
  pool.status_every = std::chrono::seconds(3600);
  std::ostringstream log;
  exec::WorkerPoolExecutor pool_executor(*storage, pool, log);
  TimedExecutor executor(pool_executor);
  method::Pipeline pipeline(file, setup, *storage, executor, log, false);
  const auto study_id = storage->find_study(name)->id;

  std::atomic<bool> stop{false};
  std::atomic<long> done{0};
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) {
    threads.emplace_back([&] {
      auto own = storage::open_storage(url);
      const auto worker = own->register_worker(study_id);
      // An idle worker backs off as the real one does (Executor's poll), up to 50 ms.
      auto idle = std::chrono::milliseconds(1);
      while (!stop) {
        const auto run = own->claim_run(study_id, worker.id);
        if (!run) {
          std::this_thread::sleep_for(idle);
          idle = std::min(idle * 2, std::chrono::milliseconds(50));
          continue;
        }
        idle = std::chrono::milliseconds(1);
        const auto trial = own->trial(run->trial);
        const double a = to_double(trial.config.at("a"));
        storage::RunResultRecord result;
        result.outcome = target::Outcome::ok;
        result.metrics = {{"ate_rmse", 0.1 + 0.2 * (a - 0.7) * (a - 0.7)}};
        own->finish_run(run->id, worker.id, result);
        ++done;
      }
      own->unregister_worker(worker.id);
    });
  }
  const auto start = std::chrono::steady_clock::now();
  pipeline.run();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stop = true;
  for (auto& thread : threads) thread.join();
  fmt::print("{}", log.str().substr(log.str().size() > 2000 ? log.str().size() - 2000 : 0));
  fmt::print(
      "{} simulated workers, {} optimiser: {} runs through the driver in {:.2f} s = {:.0f} "
      "runs/s ({})\n",
      workers, optimizer, done.load(), seconds, static_cast<double>(done.load()) / seconds,
      storage->url());
  fmt::print(
      "driver: {} waits; {:.2f} s waiting for the workers, {:.2f} s of its own (asks, "
      "tells, trials and runs written, results read)\n",
      executor.rounds, executor.waiting, seconds - executor.waiting);
  return 0;
}
