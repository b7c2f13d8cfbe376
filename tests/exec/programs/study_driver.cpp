// Drives a study of many short runs for the kill -9 test: queues N runs of a fake target (the
// same every time, so a restart continues the same study) and drains them with the Executor.
//   study_driver STORAGE RUNS JOBS FAKE_SLAM SEQUENCE_DIR WORK_ROOT
// STORAGE is a storage URL, or a path (an SQLite file).
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "core/random.hpp"
#include "exec/executor.hpp"

using namespace slamtune;

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr,
                 "usage: study_driver STORAGE RUNS JOBS FAKE_SLAM SEQUENCE_DIR WORK_ROOT\n");
    return 2;
  }
  try {
    const std::string db = argv[1];
    const int runs = std::atoi(argv[2]);
    const std::size_t jobs = static_cast<std::size_t>(std::atoi(argv[3]));
    const std::filesystem::path sequence_dir = argv[5];

    target::TargetSpec spec;
    spec.kind = target::TargetKind::command;
    spec.executable = argv[4];
    spec.command = {"{executable}",
                    "--mode",
                    "spin",
                    "--cpu-ms",
                    "{param:cpu_ms}",
                    "--truth",
                    (sequence_dir / "poses.txt").string(),
                    "--frames",
                    "10",
                    "--output",
                    "{output}",
                    "--seed",
                    "{seed}"};
    spec.timeout = std::chrono::seconds(30);
    const auto target = target::make_target(spec);
    target::SequenceRef sequence;
    sequence.name = "seq";
    sequence.path = sequence_dir;
    sequence.total_frames = sequence.end_frame = 10;
    sequence.ground_truth = sequence_dir / "poses.txt";

    auto storage = storage::open_storage(db.find(':') == std::string::npos ? "sqlite:" + db : db);
    const auto info = storage->open_study("kill-test");
    const auto trial = storage->add_trial(
        info.id, storage::TrialSpec{"run", {{"cpu_ms", std::int64_t{20}}}, "", {}});
    std::vector<storage::RunSpec> specs;
    for (int i = 0; i < runs; ++i)
      specs.push_back(storage::RunSpec{"seq", sequence_dir.string(), 0, 10,
                                       derive_seed(7, static_cast<std::uint64_t>(i)), 1.0, i});
    storage->enqueue_runs(trial.id, specs);

    exec::ExecutorOptions options;
    options.jobs = jobs;
    options.work_root = argv[6];
    options.progress = exec::ProgressMode::none;
    options.heartbeat_interval = std::chrono::milliseconds(200);
    exec::InterruptGuard interrupts;
    exec::Executor executor(*storage, options);
    const auto report =
        executor.drain(info.id, [&](const storage::RunRecord&, const storage::TrialRecord& t) {
          return exec::RunContext{target.get(), sequence, t.config};
        });
    std::printf("finished %lld requeued %lld\n", static_cast<long long>(report.finished),
                static_cast<long long>(report.requeued));
    return report.cancelled ? 130 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "study_driver: %s\n", e.what());
    return 1;
  }
}
