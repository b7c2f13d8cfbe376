// Throughput of the Executor with 1 and 2 parallel workers on a CPU-bound dummy target (each
// run does the same fixed amount of CPU work in fake_slam: ITERATIONS x 10,000 square roots),
// on the same number of runs. Measure on an otherwise idle machine.
//   run_parallel [RUNS=16] [ITERATIONS=2000]   (--help)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "bench_cli.hpp"
#include "exec/executor.hpp"
#include "run_bench_common.hpp"

using namespace slamtune;

double throughput(std::size_t jobs, int runs, int iterations, const std::filesystem::path& dir) {
  const auto sequence = bench::tiny_sequence(dir, 10);
  const auto target = target::make_target(bench::fake_target(
      sequence, {"--mode", "spin", "--iterations", std::to_string(iterations)}, 10));
  auto storage =
      storage::open_storage("sqlite:" + (dir / ("j" + std::to_string(jobs) + ".db")).string());
  const auto info = storage->open_study("parallel");
  const auto trial = storage->add_trial(info.id, storage::TrialSpec{"run", {}, "", {}});
  std::vector<storage::RunSpec> specs;
  for (int i = 0; i < runs; ++i)
    specs.push_back(storage::RunSpec{"seq", sequence.path.string(), 0, 10,
                                     static_cast<std::uint64_t>(i), 1.0, i});
  storage->enqueue_runs(trial.id, specs);
  exec::ExecutorOptions options;
  options.jobs = jobs;
  options.work_root = dir / ("runs" + std::to_string(jobs));
  options.progress = exec::ProgressMode::none;
  std::atomic<bool> never{false};
  options.cancel = &never;
  const auto report =
      exec::Executor(*storage, options)
          .drain(info.id, [&](const storage::RunRecord&, const storage::TrialRecord& t) {
            return exec::RunContext{target.get(), sequence, t.config};
          });
  return static_cast<double>(report.finished) / report.seconds;
}

int main(int argc, char** argv) {
  CLI::App app{
      "Throughput of the Executor with 1 and 2 parallel workers on a CPU-bound dummy target "
      "(fake_slam --mode spin); measure on an otherwise idle machine.",
      "run_parallel"};
  int runs = 16;
  int iterations = 2000;
  app.add_option("RUNS", runs, "runs executed with 1 and again with 2 workers")
      ->capture_default_str()
      ->check(bench::at_least(1));
  app.add_option("ITERATIONS", iterations, "CPU work per run, in units of 10,000 square roots")
      ->capture_default_str()
      ->check(bench::at_least(1));
  CLI11_PARSE(app, argc, argv);
  const auto dir = bench::scratch("parallel");
  std::printf("cores reported: %u; %d runs of %d x 10,000 sqrt each\n",
              std::thread::hardware_concurrency(), runs, iterations);
  const double one = throughput(1, runs, iterations, dir);
  const double two = throughput(2, runs, iterations, dir);
  std::printf("1 worker   %.3f runs/s\n2 workers  %.3f runs/s\nspeed-up   %.2fx (goal >= 1.8x)\n",
              one, two, two / one);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return 0;
}
