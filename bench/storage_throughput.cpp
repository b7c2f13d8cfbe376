// Claim + finish throughput of many concurrent workers on one storage (issue 17: 64 workers on
// PostgreSQL, >= 2,000 pairs/s, no run claimed twice, no deadlock over >= 1,000,000 claims).
// Each worker is a thread with its own connection, as separate processes or machines would be;
// runs are no-ops, so the figure is the storage's alone.
//   build/bin/storage_throughput [--storage URL] [--workers 64] [--runs 1000000] [--jobs 1]
// Without --storage a private PostgreSQL server is started (scripts/postgres-private.sh).
#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "bench_cli.hpp"
#include "private_postgres.hpp"
#include "storage/storage.hpp"

using namespace slamtune;

int main(int argc, char** argv) {
  CLI::App app{"Claim + finish pairs per second of concurrent workers on one storage"};
  std::string url;
  int workers = 64;
  long runs = 1'000'000;
  std::size_t jobs = 1;
  app.add_option("--storage", url, "storage URL (default: a private PostgreSQL server)");
  app.add_option("--workers", workers, "concurrent workers (threads, one connection each)")
      ->check(bench::at_least(1));
  app.add_option("--runs", runs, "no-op runs to claim and finish")->check(bench::at_least(1L));
  app.add_option("--jobs", jobs,
                 "runs each worker claims at once, as 'slamtune worker --jobs N' does when N "
                 "slots are free (each still finished on its own)")
      ->check(bench::at_least(std::size_t{1}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::optional<bench::PrivatePostgres> server;
  if (url.empty()) url = server.emplace().url();
  storage::StudyId study_id = 0;
  {
    auto storage = storage::open_storage(url);
    const auto info = storage->open_study(fmt::format("throughput-{}", ::getpid()));
    study_id = info.id;
    const auto enqueue_start = std::chrono::steady_clock::now();
    // Trials of 1,000 runs each, as a study's trials have their repeats.
    for (long first = 0; first < runs; first += 1000) {
      const auto trial = storage->add_trial(
          study_id, storage::TrialSpec{"bench", {{"x", static_cast<std::int64_t>(first)}}, "", {}});
      std::vector<storage::RunSpec> specs;
      for (long i = first; i < std::min(runs, first + 1000); ++i)
        specs.push_back(storage::RunSpec{"seq", "/data/seq", 0, 10, static_cast<std::uint64_t>(i),
                                         1.0, i - first});
      storage->enqueue_runs(trial.id, specs);
    }
    fmt::print(
        "queued {} runs in {:.1f} s ({})\n", runs,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - enqueue_start).count(),
        storage->url());
  }

  // claims[id - first_id]: how many times each run was handed out.
  std::vector<std::atomic<std::uint8_t>> claims(static_cast<std::size_t>(runs) + 1);
  std::atomic<std::int64_t> first_id{-1}, pairs{0}, errors{0}, refused{0};
  {
    auto storage = storage::open_storage(url);
    first_id =
        storage
            ->list_runs(study_id, storage::RunFilter{storage->list_trials(study_id).front().id,
                                                     std::nullopt, std::nullopt})
            .front()
            .id;
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w) {
    threads.emplace_back([&] {
      try {
        auto storage = storage::open_storage(url);
        const auto worker = storage->register_worker(study_id);
        storage::RunResultRecord result;
        result.outcome = target::Outcome::ok;
        result.metrics = {{"ate_rmse", 0.1}};
        for (;;) {
          const auto claimed = storage->claim_runs(study_id, worker.id, jobs);
          if (claimed.empty()) break;
          for (const auto& run : claimed) {
            const auto slot = static_cast<std::size_t>(run.id - first_id.load());
            if (slot < claims.size()) ++claims[slot];
            if (!storage->finish_run(run.id, worker.id, result)) ++refused;
            ++pairs;
          }
        }
      } catch (const std::exception& e) {
        ++errors;
        fmt::print(stderr, "worker: {}\n", e.what());
      }
    });
  }
  // A line every 10 s, so a long run shows it is alive, with the rate since the start and over
  // the last 10 s (where a slowdown shows: autovacuum, a bad plan), flushed so that it shows
  // in a file too.
  std::atomic<bool> done{false};
  std::thread reporter([&] {
    std::int64_t pairs_before = 0;
    double seconds_before = 0;
    while (!done) {
      for (int i = 0; i < 100 && !done; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (done) break;
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::int64_t now_pairs = pairs.load();
      fmt::print("  {:>8} pairs after {:.0f} s ({:.0f}/s; {:.0f}/s over the last {:.0f} s)\n",
                 now_pairs, s, static_cast<double>(now_pairs) / s,
                 static_cast<double>(now_pairs - pairs_before) / (s - seconds_before),
                 s - seconds_before);
      std::fflush(stdout);
      pairs_before = now_pairs;
      seconds_before = s;
    }
  });
  for (auto& thread : threads) thread.join();
  done = true;
  reporter.join();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  long twice = 0, never = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(runs); ++i) {
    if (claims[i] > 1) ++twice;
    if (claims[i] == 0) ++never;
  }
  auto storage = storage::open_storage(url);
  const auto counts = storage->counts(study_id);
  const auto finished = counts.runs_by_state.count(storage::RunState::finished)
                            ? counts.runs_by_state.at(storage::RunState::finished)
                            : 0;
  fmt::print(
      "{} workers claiming {} at a time, {} claim+finish pairs in {:.1f} s: {:.0f} pairs/s\n",
      workers, jobs, pairs.load(), seconds, static_cast<double>(pairs.load()) / seconds);
  fmt::print(
      "claimed twice: {}, never claimed: {}, refused finishes: {}, worker errors "
      "(deadlocks included): {}, finished in storage: {}\n",
      twice, never, refused.load(), errors.load(), finished);
  return twice == 0 && never == 0 && errors == 0 && finished == runs ? 0 : 1;
}
