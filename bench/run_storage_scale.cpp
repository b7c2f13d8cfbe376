// Opening and resuming a study that holds many stored runs: builds a database of N finished
// runs (plus a few left `running` by a dead worker, as after kill -9), then times what a resume
// does: open the file, find the study, re-queue stale runs, count, claim the next run.
//   run_storage_scale [RUNS=100000] [DB=/tmp/slamtune-bench-100k.db]   (--help)
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "bench_cli.hpp"
#include "storage/sqlite_connection.hpp"
#include "storage/storage.hpp"

using namespace slamtune;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

int main(int argc, char** argv) {
  CLI::App app{
      "Opening and resuming a study that holds many stored runs: builds a study file of RUNS "
      "finished runs plus 10 left running by a dead worker, then times a resume.",
      "run_storage_scale"};
  int runs = 100000;
  std::string db = "/tmp/slamtune-bench-100k.db";
  app.add_option("RUNS", runs, "finished runs stored (100 per trial)")
      ->capture_default_str()
      ->check(bench::at_least(1));
  app.add_option("DB", db, "study file to create; an existing file there is deleted first")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::remove(db);
    std::filesystem::remove(db + "-wal");
    std::filesystem::remove(db + "-shm");
    const auto build_start = Clock::now();
    {
      auto storage = storage::open_storage("sqlite:" + db);
      const auto info = storage->open_study("big");
      const int per_trial = 100;  // 1000 trials x 100 repeats
      for (int t = 0; t * per_trial < runs; ++t) {
        const auto trial = storage->add_trial(
            info.id, storage::TrialSpec{"train", {{"x", static_cast<std::int64_t>(t)}}, "", {}});
        std::vector<storage::RunSpec> specs;
        for (int r = 0; r < per_trial && t * per_trial + r < runs; ++r)
          specs.push_back(storage::RunSpec{"04m", "/data/04", 0, 120,
                                           static_cast<std::uint64_t>(t * per_trial + r), 1.0, r});
        storage->enqueue_runs(trial.id, specs);
      }
      // Mark them finished with realistic result columns in one statement (what finish_run
      // writes, without 100,000 separate commits).
      storage::sqlite::Connection connection(db);
      connection.exec(
          "UPDATE runs SET state='finished', outcome='ok', cause='', exit_code=0, "
          "metrics='{\"ate_rmse\":0.123,\"ate_mean\":0.11,\"frames_tracked\":120}', "
          "wall_seconds=21.0, cpu_seconds=20.5, peak_rss_kb=350000, "
          "workdir='/tmp/runs/run-' || id, stdout_log='/tmp/runs/run-' || id || '/stdout.log', "
          "stderr_log='/tmp/runs/run-' || id || '/stderr.log', trajectory='t.txt', "
          "stderr_tail='', finished_at=1.0");
      // Ten runs claimed by a worker that no longer exists (pid 1 on another start time).
      connection.exec(
          "INSERT INTO workers(study_id, host, pid, process_start, started_at, heartbeat_at) "
          "SELECT id, 'benchhost', 999999, 'x', 0, 0 FROM studies WHERE name='big'");
      connection.exec(
          "UPDATE runs SET state='running', worker_id=(SELECT max(id) FROM workers) "
          "WHERE id IN (SELECT id FROM runs ORDER BY id DESC LIMIT 10)");
    }
    std::printf("built %d runs in %.1f s (%.1f MB)\n", runs, ms_since(build_start) / 1e3,
                static_cast<double>(std::filesystem::file_size(db)) / 1e6);

    const auto t0 = Clock::now();
    auto storage = storage::open_storage("sqlite:" + db);
    const double open_ms = ms_since(t0);
    const auto study_info = storage->find_study("big");
    const auto t1 = Clock::now();
    const auto requeued = storage->requeue_stale_runs(study_info->id, std::chrono::seconds(60));
    const double requeue_ms = ms_since(t1);
    const auto t2 = Clock::now();
    const auto counts = storage->counts(study_info->id);
    const double counts_ms = ms_since(t2);
    const auto t3 = Clock::now();
    const auto worker = storage->register_worker(study_info->id);
    const auto claimed = storage->claim_run(study_info->id, worker.id);
    const double claim_ms = ms_since(t3);
    const double total = ms_since(t0);
    std::printf(
        "open %.1f ms, requeue stale %.1f ms (%lld runs), counts %.1f ms (%lld runs), "
        "register+claim %.1f ms (%s)\n",
        open_ms, requeue_ms, static_cast<long long>(requeued), counts_ms,
        static_cast<long long>(counts.runs()), claim_ms, claimed ? "claimed" : "none");
    std::printf("open + resume total %.1f ms (goal <= 1000 ms)\n", total);
    const auto t4 = Clock::now();
    const auto all = storage->list_runs(study_info->id);
    std::printf("list all %zu runs with results: %.1f ms\n", all.size(), ms_since(t4));
  } catch (const std::exception& e) {  // e.g. DB names a folder, or a path under a file
    std::fprintf(stderr, "run_storage_scale: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
