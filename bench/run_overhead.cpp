// Orchestration overhead per run: the same target launched directly (fork, exec, wait: the
// least any launcher does) versus through slamtune's whole path (claim from SQLite, workdir,
// settings, process control, trajectory reading, ATE scoring, result committed), one at a time.
//   run_overhead [RUNS=200] [FRAMES=100]   (--help)
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "bench_cli.hpp"
#include "exec/executor.hpp"
#include "run_bench_common.hpp"

using namespace slamtune;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  CLI::App app{
      "Orchestration overhead per run: fake_slam launched directly (fork, exec, wait) versus "
      "through slamtune's whole path (SQLite, workdir, process control, ATE, commit), 1 job.",
      "run_overhead"};
  int runs = 200;
  std::size_t frames = 100;
  app.add_option("RUNS", runs, "runs launched each way")
      ->capture_default_str()
      ->check(bench::at_least(1));
  app.add_option("FRAMES", frames, "poses in the ground truth and in each trajectory")
      ->capture_default_str()
      ->check(bench::at_least(std::size_t{1}));
  CLI11_PARSE(app, argc, argv);
  const auto dir = bench::scratch("overhead");
  const auto sequence = bench::tiny_sequence(dir, frames);
  const auto spec =
      bench::fake_target(sequence, {"--mode", "good", "--noise", "{param:noise}"}, frames);

  // Direct: the same argv, fork + execv + waitpid, output to the same kind of file.
  std::vector<std::string> direct_args{spec.executable,
                                       "--truth",
                                       sequence.ground_truth->string(),
                                       "--frames",
                                       std::to_string(frames),
                                       "--output",
                                       (dir / "direct.txt").string(),
                                       "--seed",
                                       "1",
                                       "--mode",
                                       "good",
                                       "--noise",
                                       "0.05"};
  std::vector<char*> argv_direct;
  for (auto& a : direct_args) argv_direct.push_back(a.data());
  argv_direct.push_back(nullptr);
  const auto direct_start = Clock::now();
  for (int i = 0; i < runs; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      // Logs to files, as any launcher keeps them.
      const int out = ::open((dir / "direct.out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open((dir / "direct.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(out, 1);
      ::dup2(err, 2);
      execv(argv_direct[0], argv_direct.data());
      _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
  }
  const double direct = std::chrono::duration<double>(Clock::now() - direct_start).count();

  // Through slamtune: one study, `runs` repeats, one job.
  const auto target = target::make_target(spec);
  auto storage = storage::open_storage("sqlite:" + (dir / "bench.db").string());
  const auto info = storage->open_study("overhead");
  const auto trial =
      storage->add_trial(info.id, storage::TrialSpec{"run", {{"noise", 0.05}}, "", {}});
  std::vector<storage::RunSpec> specs;
  for (int i = 0; i < runs; ++i)
    specs.push_back(storage::RunSpec{"seq", sequence.path.string(), 0,
                                     static_cast<std::int64_t>(frames),
                                     static_cast<std::uint64_t>(i), 1.0, i});
  storage->enqueue_runs(trial.id, specs);
  exec::ExecutorOptions options;
  options.jobs = 1;
  options.work_root = dir / "runs";
  options.progress = exec::ProgressMode::none;
  std::atomic<bool> never{false};
  options.cancel = &never;
  exec::Executor executor(*storage, options);
  const auto tuned_start = Clock::now();
  const auto report =
      executor.drain(info.id, [&](const storage::RunRecord&, const storage::TrialRecord& t) {
        return exec::RunContext{target.get(), sequence, t.config};
      });
  const double tuned = std::chrono::duration<double>(Clock::now() - tuned_start).count();

  std::printf("runs %d, %zu poses per trajectory, 1 job\n", runs, frames);
  std::printf("direct launch      %.2f ms per run\n", 1e3 * direct / runs);
  std::printf("through slamtune   %.2f ms per run (%lld finished, %lld failed)\n",
              1e3 * tuned / runs, static_cast<long long>(report.finished),
              static_cast<long long>(report.failed));
  std::printf("overhead           %.2f ms per run (goal <= 20 ms)\n",
              1e3 * (tuned - direct) / runs);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return 0;
}
