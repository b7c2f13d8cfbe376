// The tuner killed with SIGKILL at random moments during a study of many short runs, ten times,
// then resumed to the end: every finished run is stored exactly once (a finished run is never
// run or written again), nothing stays `running`, and no target process outlives the tuner.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <random>
#include <set>
#include <thread>

#include "../storage/postgres_server.hpp"
#include "../target/fixture.hpp"
#include "storage/storage.hpp"

namespace slamtune::exec {
namespace {

using slamtune::testing::make_sequence;
using slamtune::testing::program;
using slamtune::testing::TempDir;

pid_t start_driver(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Processes whose working directory lies under `root` (the run workdirs): orphans of a killed
// tuner would show up here.
std::vector<int> processes_working_in(const std::filesystem::path& root) {
  std::vector<int> found;
  const std::string prefix = std::filesystem::canonical(root).string();
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code ec;
    const auto cwd = std::filesystem::read_symlink(entry.path() / "cwd", ec);
    if (!ec && cwd.string().rfind(prefix, 0) == 0) found.push_back(std::stoi(name));
  }
  return found;
}

// The driver is killed with SIGKILL ten times at random moments, on each backend.
class KillResume : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Backend, KillResume, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& backend) { return backend.param; });

TEST_P(KillResume, SigkillTenTimesThenResumeStoresEveryRunOnce) {
  TempDir dir;
  const auto sequence = make_sequence(dir.path(), 10);
  const std::string db = GetParam() == "sqlite"
                             ? "sqlite:" + (dir / "study.db").string()
                             : slamtune::testing::PostgresServer::fresh_database();
  ASSERT_FALSE(db.empty());
  const auto work_root = dir / "runs";
  std::filesystem::create_directories(work_root);
  constexpr int kRuns = 60;
  const std::vector<std::string> args{program("study_driver").string(),
                                      db,
                                      std::to_string(kRuns),
                                      "2",
                                      program("fake_slam").string(),
                                      sequence.path.string(),
                                      work_root.string()};
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_ms(30, 500);
  std::map<storage::RunId, double> finished_at;  // a finished run must never change again
  int kills = 0;
  for (int round = 0; round < 10; ++round) {
    const pid_t pid = start_driver(args);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    if (kill(pid, SIGKILL) == 0) ++kills;
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    // Children die with the tuner (PDEATHSIG); give the kernel a moment to deliver it.
    for (int wait = 0; wait < 50 && !processes_working_in(work_root).empty(); ++wait)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_TRUE(processes_working_in(work_root).empty()) << "orphaned target process";

    auto storage = storage::open_storage(db);
    const auto study = storage->find_study("kill-test");
    if (!study) continue;  // killed before it created the study
    const auto runs = storage->list_runs(study->id);
    EXPECT_LE(runs.size(), static_cast<std::size_t>(kRuns));
    for (const auto& run : runs) {
      if (run.state != storage::RunState::finished) continue;
      ASSERT_TRUE(run.result.has_value());
      const auto [it, inserted] = finished_at.emplace(run.id, run.finished_at);
      if (!inserted) {
        EXPECT_EQ(it->second, run.finished_at) << "finished run " << run.id << " re-run";
      }
    }
  }
  EXPECT_GE(kills, 10);

  // Resume to the end.
  const pid_t pid = start_driver(args);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  auto storage = storage::open_storage(db);
  const auto study = storage->find_study("kill-test");
  ASSERT_TRUE(study.has_value());
  const auto runs = storage->list_runs(study->id);
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(kRuns));
  std::set<std::int64_t> repeats;
  for (const auto& run : runs) {
    EXPECT_EQ(run.state, storage::RunState::finished) << "run " << run.id;
    ASSERT_TRUE(run.result.has_value());
    EXPECT_EQ(run.result->outcome, target::Outcome::ok) << run.result->cause;
    EXPECT_TRUE(repeats.insert(run.spec.repeat).second);
    if (const auto it = finished_at.find(run.id); it != finished_at.end()) {
      EXPECT_EQ(it->second, run.finished_at) << "finished run " << run.id << " re-run";
    }
  }
  EXPECT_EQ(storage->counts(study->id).runs_by_state.count(storage::RunState::running), 0u);
  // Some runs were cut off and claimed again: the resume really re-queued stale claims.
  std::int64_t extra_attempts = 0;
  for (const auto& run : runs) extra_attempts += run.attempts - 1;
  EXPECT_GT(extra_attempts, 0);
}

}  // namespace
}  // namespace slamtune::exec
