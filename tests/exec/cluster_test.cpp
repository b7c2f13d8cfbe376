// Studies run by workers, end to end through the slamtune executable and real servers: a
// private PostgreSQL (the 'postgres' ctest fixture) and a one-node Slurm cluster
// (scripts/slurm-single-node.sh). Faults are real too: kill -9 of workers and of the driver,
// scancel of one task and of the whole array. After each, every run is stored exactly once:
// none lost, none stored twice (a finished run never changes again), none left running.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include "../storage/postgres_server.hpp"
#include "storage/storage.hpp"

namespace {

using slamtune::testing::PostgresServer;
using slamtune::testing::run_command;
namespace storage = slamtune::storage;

const std::string kSlamtune = std::string(SLAMTUNE_BINARY_DIR) + "/bin/slamtune";

// A background slamtune: `exec` so the pid is slamtune's own (kill -9 hits it, not a shell).
pid_t start(const std::string& arguments, const std::filesystem::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const std::string command =
        "exec " + kSlamtune + " " + arguments + " > " + log.string() + " 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -2;  // timed out
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Watches a study's runs while faults happen: a finished run must never change again.
class ExactlyOnce {
 public:
  ExactlyOnce(std::string url, std::string name) : url_(std::move(url)), name_(std::move(name)) {}
  void observe() {
    auto storage = storage::open_storage(url_);
    const auto info = storage->find_study(name_);
    if (!info) return;
    for (const auto& run : storage->list_runs(info->id)) {
      if (run.state != storage::RunState::finished) continue;
      const auto [it, inserted] = finished_at_.emplace(run.id, run.finished_at);
      if (!inserted) {
        EXPECT_EQ(it->second, run.finished_at) << "finished run " << run.id << " stored again";
      }
    }
  }
  // After the study: every run finished (once), no run or trial left running.
  void check_final(std::size_t expected_runs_at_least) {
    observe();
    auto storage = storage::open_storage(url_);
    const auto info = storage->find_study(name_);
    ASSERT_TRUE(info.has_value());
    const auto runs = storage->list_runs(info->id);
    EXPECT_GE(runs.size(), expected_runs_at_least);
    for (const auto& run : runs) {
      EXPECT_EQ(run.state, storage::RunState::finished) << "run " << run.id << " lost";
      ASSERT_TRUE(run.result.has_value());
      EXPECT_EQ(run.result->outcome, slamtune::target::Outcome::ok) << run.result->cause;
    }
    for (const auto& trial : storage->list_trials(info->id))
      EXPECT_NE(trial.state, storage::TrialState::running) << "trial " << trial.number;
    runs_ = runs.size();
  }
  std::size_t runs() const { return runs_; }

 private:
  std::string url_;
  std::string name_;
  std::map<storage::RunId, double> finished_at_;
  std::size_t runs_ = 0;
};

class Cluster : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kSlamtune)) GTEST_SKIP() << "no " << kSlamtune;
    const std::string fake = std::string(SLAMTUNE_BINARY_DIR) + "/bin/fake_slam";
    if (!std::filesystem::exists(fake)) GTEST_SKIP() << "no " << fake;
    // The study (and its Slurm job name) is the test's own, so tests running at once on the
    // same cluster never touch each other's jobs.
    name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "method" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    url = PostgresServer::fresh_database();
    ASSERT_FALSE(url.empty());
    int seed = 31;
    for (const char* sequence : {"train", "test-a"}) {
      int status = 0;
      const auto out =
          run_command(kSlamtune + " synth --preset small --frames 10 --quiet --seed " +
                          std::to_string(seed++) + " --out " + (dir / sequence).string(),
                      &status);
      ASSERT_EQ(status, 0) << out;
    }
    // Each run spins for a while, so faults land while runs are in flight.
    std::ofstream(dir / "study.yaml")
        << "study: " << name << "\nseed: 4\nworkers: 2\nstorage: " << url
        << "\ntarget:\n  kind: command\n  executable: " << fake << R"(
  command: ["{executable}", --mode, spin, --cpu-ms, "{param:cpu_ms}", --truth,
            "{sequence}/poses.txt", --first, "{first_frame}", --frames, "10",
            --output, "{output}", --seed, "{seed}", --noise, "{param:noise}"]
  timeout: 30s
  parameters:
    - {name: noise, type: float, default: 0.2, min: 0}
    - {name: cpu_ms, type: int, default: 150, min: 0}
sequences:
  train: train
  test-a: test-a
space:
  noise: {type: float, min: 0.001, max: 0.25, log: true}
steps:
  - baseline: {sequences: [train, test-a], repeats: 6}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 8},
            parameters: space}
  - select: {top: 1, fallback: best}
  - test: {name: test-full, sequences: [test-a], repeats: 4}
)";
    study_file = (dir / "study.yaml").string();
  }

  // The study file without its `workers: 2` line: the driver then learns the parallelism from
  // the executor alone (--workers, the workers that registered).
  void drop_workers_line() {
    std::string text = read_file(study_file);
    const auto line = text.find("workers: 2\n");
    ASSERT_NE(line, std::string::npos);
    text.erase(line, std::string("workers: 2\n").size());
    std::ofstream(study_file) << text;
  }

  // Two train runs of different workers that were running at the same moment.
  bool train_runs_overlap() const {
    auto storage = storage::open_storage(url);
    const auto info = storage->find_study(name);
    if (!info) return false;
    std::map<storage::TrialId, bool> train;
    for (const auto& trial : storage->list_trials(info->id)) train[trial.id] = trial.step == "rs";
    std::vector<storage::RunRecord> runs;
    for (auto& run : storage->list_runs(info->id))
      if (train[run.trial] && run.state == storage::RunState::finished) runs.push_back(run);
    for (std::size_t i = 0; i < runs.size(); ++i)
      for (std::size_t j = i + 1; j < runs.size(); ++j)
        if (runs[i].worker != runs[j].worker && runs[i].started_at < runs[j].finished_at &&
            runs[j].started_at < runs[i].finished_at)
          return true;
    return false;
  }

  std::string worker_args(double idle_exit = 4, int jobs = 2) const {
    return "worker --storage " + url + " --study " + name + " --jobs " + std::to_string(jobs) +
           " --idle-exit " + std::to_string(idle_exit) + " --work " + (dir / "runs").string();
  }

  std::filesystem::path dir;
  std::string name;
  std::string url;
  std::string study_file;
};

// 6 x 2 baseline + 8 training + 4 test runs of one candidate.
constexpr std::size_t kStudyRuns = 24;

TEST_F(Cluster, TwoWorkersRunAStudyTheDriverOnlyDrives) {
  const pid_t driver = start(
      "study run " + study_file + " --executor workers --quiet --work " + (dir / "runs").string(),
      dir / "driver.log");
  const pid_t a = start(worker_args(), dir / "worker-a.log");
  const pid_t b = start(worker_args(), dir / "worker-b.log");
  ASSERT_EQ(wait_exit(driver, std::chrono::seconds(240)), 0) << read_file(dir / "driver.log");
  EXPECT_EQ(wait_exit(a, std::chrono::seconds(60)), 0) << read_file(dir / "worker-a.log");
  EXPECT_EQ(wait_exit(b, std::chrono::seconds(60)), 0) << read_file(dir / "worker-b.log");
  ExactlyOnce check(url, name);
  check.check_final(kStudyRuns);
  EXPECT_EQ(check.runs(), kStudyRuns);

  // Both workers did runs, and status names them.
  int status = 0;
  const auto shown = run_command(kSlamtune + " study status " + study_file, &status);
  ASSERT_EQ(status, 0) << shown;
  EXPECT_NE(shown.find("worker processes (2 in all)"), std::string::npos) << shown;
  auto storage = storage::open_storage(url);
  const auto workers = storage->list_workers(storage->find_study(name)->id, 100);
  ASSERT_EQ(workers.size(), 2u);
  EXPECT_EQ(workers[0].finished + workers[1].finished, static_cast<std::int64_t>(kStudyRuns));
  for (const auto& w : workers) EXPECT_TRUE(w.stopped_at.has_value()) << "worker " << w.worker.id;
  // The hint names the study; --quiet keeps the driver's progress lines out of the log.
  const std::string log = read_file(dir / "driver.log");
  EXPECT_NE(log.find("--study " + name + "'"), std::string::npos) << log;
  EXPECT_EQ(log.find(" running, "), std::string::npos) << log;
}

// A file without `workers:`: the driver still queues a train step's trials for both workers at
// once (before, it asked one trial at a time and the workers took turns).
TEST_F(Cluster, TwoWorkersRunTrainRunsAtOnceWithoutWorkersInTheFile) {
  drop_workers_line();
  const pid_t driver = start("study run " + study_file + " --executor workers --workers 2 " +
                                 "--quiet --work " + (dir / "runs").string(),
                             dir / "driver.log");
  // One slot each: a worker with two would run both queued trials alone.
  const pid_t a = start(worker_args(4, 1), dir / "worker-a.log");
  const pid_t b = start(worker_args(4, 1), dir / "worker-b.log");
  ASSERT_EQ(wait_exit(driver, std::chrono::seconds(240)), 0) << read_file(dir / "driver.log");
  EXPECT_EQ(wait_exit(a, std::chrono::seconds(60)), 0) << read_file(dir / "worker-a.log");
  EXPECT_EQ(wait_exit(b, std::chrono::seconds(60)), 0) << read_file(dir / "worker-b.log");
  ExactlyOnce check(url, name);
  check.check_final(kStudyRuns);
  EXPECT_EQ(check.runs(), kStudyRuns);
  EXPECT_TRUE(train_runs_overlap()) << read_file(dir / "driver.log");
}

// A worker that seems to run on another host (its own UTS namespace, another host name), so
// that its death is seen only by the heartbeat rule, after the stale limit (60 s). Root only.
pid_t start_elsewhere(const std::string& arguments, const std::filesystem::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const std::string command = "exec unshare --uts sh -c 'hostname slamtune-elsewhere && exec " +
                                kSlamtune + " " + arguments + "' > " + log.string() + " 2>&1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// One of two workers is killed holding a train run, on a host the driver cannot look at: the
// run is in doubt for the stale limit. The live worker must keep running new train runs
// meanwhile (before, the train step waited for its batch of two and the live worker sat idle
// for the rest of the 60 s), and the study still ends with exactly its runs.
TEST_F(Cluster, ADeadWorkersRunInDoubtDoesNotStopTheLiveWorker) {
  if (geteuid() != 0) GTEST_SKIP() << "a second host name needs a UTS namespace (root)";
  const pid_t driver = start(
      "study run " + study_file + " --executor workers --quiet --work " + (dir / "runs").string(),
      dir / "driver.log");
  const pid_t live = start(worker_args(120, 1), dir / "worker-live.log");
  const pid_t doomed = start_elsewhere(worker_args(120, 1), dir / "worker-elsewhere.log");
  ExactlyOnce check(url, name);
  // Wait until the far worker holds a train run, then kill it.
  std::optional<storage::RunId> doubtful;
  double killed_at = 0.0;
  for (int i = 0; i < 1200 && !doubtful; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    auto storage = storage::open_storage(url);
    const auto info = storage->find_study(name);
    if (!info) continue;
    std::map<storage::WorkerId, std::string> host;
    for (const auto& w : storage->list_workers(info->id, 100)) host[w.worker.id] = w.worker.host;
    std::map<storage::TrialId, bool> train;
    for (const auto& trial : storage->list_trials(info->id, "rs")) train[trial.id] = true;
    for (const auto& run : storage->list_runs(info->id)) {
      if (run.state == storage::RunState::running && train.contains(run.trial) && run.worker &&
          host[*run.worker] == "slamtune-elsewhere") {
        ASSERT_EQ(kill(doomed, SIGKILL), 0);
        waitpid(doomed, nullptr, 0);
        doubtful = run.id;
        killed_at = static_cast<double>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                            std::chrono::system_clock::now().time_since_epoch())
                                            .count()) /
                    1000.0;
        break;
      }
    }
  }
  ASSERT_TRUE(doubtful.has_value()) << read_file(dir / "driver.log");
  ASSERT_EQ(wait_exit(driver, std::chrono::seconds(300)), 0) << read_file(dir / "driver.log");
  kill(live, SIGTERM);
  wait_exit(live, std::chrono::seconds(60));
  check.check_final(kStudyRuns);
  EXPECT_EQ(check.runs(), kStudyRuns);

  // The doubtful run was queued again after the stale limit and then done once more.
  auto storage = storage::open_storage(url);
  const auto info = storage->find_study(name);
  std::map<storage::TrialId, bool> train;
  for (const auto& trial : storage->list_trials(info->id, "rs")) train[trial.id] = true;
  double requeued_at = 0.0;
  for (const auto& run : storage->list_runs(info->id))
    if (run.id == *doubtful) {
      EXPECT_EQ(run.attempts, 2);
      requeued_at = run.started_at;
    }
  ASSERT_GT(requeued_at, killed_at + 30.0) << "the run was not in doubt";
  // Train runs the live worker finished while the run was in doubt: the rest of the step (8
  // runs, one in doubt, few done before the kill), not the one other run of a batch.
  int finished_in_doubt = 0;
  for (const auto& run : storage->list_runs(info->id))
    if (train.contains(run.trial) && run.id != *doubtful && run.finished_at > killed_at &&
        run.finished_at < requeued_at)
      ++finished_in_doubt;
  EXPECT_GE(finished_in_doubt, 3) << read_file(dir / "driver.log");
}

TEST_F(Cluster, AWorkerKilledTenTimesLosesAndRepeatsNothing) {
  const pid_t driver = start(
      "study run " + study_file + " --executor workers --quiet --work " + (dir / "runs").string(),
      dir / "driver.log");
  ExactlyOnce check(url, name);
  std::mt19937 random(99);
  std::uniform_int_distribution<int> delay_ms(150, 900);
  int kills = 0;
  for (int round = 0; round < 10; ++round) {
    const pid_t worker = start(worker_args(), dir / "worker.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(random)));
    if (kill(worker, SIGKILL) == 0) ++kills;
    waitpid(worker, nullptr, 0);
    check.observe();
  }
  EXPECT_EQ(kills, 10);
  // A worker that is left alone finishes the study.
  const pid_t last = start(worker_args(), dir / "worker-last.log");
  ASSERT_EQ(wait_exit(driver, std::chrono::seconds(240)), 0) << read_file(dir / "driver.log");
  EXPECT_EQ(wait_exit(last, std::chrono::seconds(60)), 0) << read_file(dir / "worker-last.log");
  check.check_final(kStudyRuns);
  EXPECT_EQ(check.runs(), kStudyRuns);
  // The kills cut runs off: some were claimed again.
  auto storage = storage::open_storage(url);
  std::int64_t extra_attempts = 0;
  for (const auto& run : storage->list_runs(storage->find_study(name)->id))
    extra_attempts += run.attempts - 1;
  EXPECT_GT(extra_attempts, 0);
}

TEST_F(Cluster, TheDriverKilledAndResumedLosesAndRepeatsNothing) {
  const pid_t worker = start(worker_args(20), dir / "worker.log");
  ExactlyOnce check(url, name);
  const std::string driver_args =
      "study run " + study_file + " --executor workers --quiet --work " + (dir / "runs").string();
  const pid_t first = start(driver_args, dir / "driver-1.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ASSERT_EQ(kill(first, SIGKILL), 0);
  waitpid(first, nullptr, 0);
  check.observe();
  const pid_t second = start(driver_args + " --resume", dir / "driver-2.log");
  ASSERT_EQ(wait_exit(second, std::chrono::seconds(240)), 0) << read_file(dir / "driver-2.log");
  kill(worker, SIGTERM);
  EXPECT_EQ(wait_exit(worker, std::chrono::seconds(60)), 1) << read_file(dir / "worker.log");
  check.check_final(kStudyRuns);
  EXPECT_EQ(check.runs(), kStudyRuns);
}

// Slurm: a one-node cluster of this machine's own (needs root, as slurmd does).
class SlurmCluster : public Cluster {
 protected:
  void SetUp() override {
    Cluster::SetUp();
    if (IsSkipped() || HasFailure()) return;
    state = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-slurm";
    int status = 0;
    const auto out = run_command(std::string("bash ") + SLAMTUNE_SOURCE_DIR +
                                     "/scripts/slurm-single-node.sh up " + state.string(),
                                 &status);
    ASSERT_EQ(status, 0) << "the one-node Slurm cluster did not start: " << out;
    setenv("SLURM_CONF", (state / "slurm.conf").c_str(), 1);
  }
  // Array tasks of our study in the queue, as "JOB_TASK".
  std::vector<std::string> tasks() const {
    const auto out = run_command("squeue -h -r -n slamtune-" + name + " -o %i");
    std::vector<std::string> found;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);)
      if (line.find('_') != std::string::npos) found.push_back(line);
    return found;
  }
  bool wait_for_running_tasks(std::size_t n) const {
    for (int i = 0; i < 200; ++i) {
      if (tasks().size() >= n &&
          !run_command("squeue -h -n slamtune-" + name + " -t RUNNING -o %i").empty())
        return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  std::filesystem::path state;
};

TEST_F(SlurmCluster, ScancelOfOneWorkerMidRunLosesAndRepeatsNothing) {
  const pid_t driver = start("study run " + study_file +
                                 " --executor slurm --workers 2 --worker-idle-exit 30 "
                                 "--quiet --work " +
                                 (dir / "runs").string(),
                             dir / "driver.log");
  ExactlyOnce check(url, name);
  ASSERT_TRUE(wait_for_running_tasks(2)) << read_file(dir / "driver.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // runs in flight
  const auto running = tasks();
  ASSERT_FALSE(running.empty());
  run_command("scancel " + running.front());
  check.observe();
  ASSERT_EQ(wait_exit(driver, std::chrono::seconds(300)), 0) << read_file(dir / "driver.log");
  check.check_final(kStudyRuns);
  EXPECT_EQ(check.runs(), kStudyRuns);
  const std::string log = read_file(dir / "driver.log");
  EXPECT_NE(log.find("slurm: submitted job"), std::string::npos) << log;
  // The driver cancels its jobs at the end: nothing of the study is left in the queue.
  for (int i = 0; i < 50 && !tasks().empty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(tasks().empty());
}

TEST_F(SlurmCluster, TwoTasksRunTrainRunsAtOnceWithoutWorkersInTheFile) {
  drop_workers_line();
  const pid_t driver = start("study run " + study_file +
                                 " --executor slurm --workers 2 --worker-idle-exit 30 "
                                 "--quiet --work " +
                                 (dir / "runs").string(),
                             dir / "driver.log");
  ASSERT_EQ(wait_exit(driver, std::chrono::seconds(300)), 0) << read_file(dir / "driver.log");
  ExactlyOnce check(url, name);
  check.check_final(kStudyRuns);
  EXPECT_EQ(check.runs(), kStudyRuns);
  EXPECT_TRUE(train_runs_overlap()) << read_file(dir / "driver.log");
  // The tasks' logs show the runs they did (the workers were started with --quiet before).
  std::size_t logged = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "runs" / "slurm")) {
    if (!entry.path().filename().string().starts_with("slurm-")) continue;
    const std::string log = read_file(entry.path());
    for (auto at = log.find("slamtune: run "); at != std::string::npos;
         at = log.find("slamtune: run ", at + 1))
      ++logged;
  }
  EXPECT_EQ(logged, kStudyRuns);
}

// sbatch's own reason reaches the user, before the study is stored (nothing to resume).
TEST_F(SlurmCluster, ARefusedSbatchSaysWhyAndStartsNoStudy) {
  for (const std::string& args :
       {std::string("--partition=no-such-partition"), std::string("--no-such-option")}) {
    int status = 0;
    const std::string out = run_command(kSlamtune + " study run " + study_file +
                                            " --executor slurm --workers 2 --sbatch-args '" + args +
                                            "' --quiet --work " + (dir / "runs").string(),
                                        &status);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << out;
    EXPECT_NE(out.find(args.starts_with("--partition") ? "invalid partition" : "unrecognized"),
              std::string::npos)
        << out;
    EXPECT_FALSE(storage::open_storage(url)->find_study(name).has_value()) << out;
  }
}

// Every process's command line, as `ps` shows it to any user of the machine.
std::string all_command_lines() {
  std::string out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = entry.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string line = read_file(entry.path() / "cmdline");
    for (char& c : line)
      if (c == '\0') c = ' ';
    out += line + "\n";
  }
  return out;
}

// A URL with a password: the tasks connect without it on their command line, and no file of
// the study's folders that holds it is readable by anyone but its owner.
TEST_F(SlurmCluster, ThePasswordIsInNoWorkersArgvAndNoFileWiderThan0600) {
  const std::string secret = "pw-" + name;
  const auto at = url.find('@');
  ASSERT_NE(at, std::string::npos);
  const std::string with_password = url.substr(0, at) + ":" + secret + url.substr(at);
  const pid_t driver = start("study run " + study_file + " --storage '" + with_password +
                                 "' --executor slurm --workers 2 --worker-idle-exit 30 "
                                 "--quiet --work " +
                                 (dir / "runs").string(),
                             dir / "driver.log");
  ASSERT_TRUE(wait_for_running_tasks(2)) << read_file(dir / "driver.log");
  bool saw_worker = false;
  while (waitpid(driver, nullptr, WNOHANG) == 0) {
    const std::string lines = all_command_lines();
    saw_worker = saw_worker || lines.find(" worker --storage") != std::string::npos;
    // The driver's own command line is the user's choice; only slamtune's children count.
    std::istringstream each(lines);
    for (std::string line; std::getline(each, line);) {
      if (line.find("study run") != std::string::npos) continue;
      ASSERT_EQ(line.find(secret), std::string::npos) << line;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  EXPECT_TRUE(saw_worker);
  ExactlyOnce check(url, name);
  check.check_final(kStudyRuns);
  bool pgpass_found = false;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    if (read_file(entry.path()).find(secret) == std::string::npos) continue;
    const auto perms = entry.status().permissions();
    EXPECT_EQ(perms & (std::filesystem::perms::group_all | std::filesystem::perms::others_all),
              std::filesystem::perms::none)
        << entry.path() << " holds the password";
    pgpass_found = pgpass_found || entry.path().filename() == "worker.pgpass";
  }
  EXPECT_TRUE(pgpass_found);
  const std::string script = read_file(dir / "runs" / "slurm" / "worker-0.sbatch");
  EXPECT_EQ(script.find(secret), std::string::npos) << script;
  EXPECT_NE(script.find("PGPASSFILE"), std::string::npos) << script;
}

TEST_F(SlurmCluster, ScancelOfTheWholeArrayIsResubmittedAndLosesNothing) {
  const pid_t driver = start("study run " + study_file +
                                 " --executor slurm --workers 2 --worker-idle-exit 30 "
                                 "--quiet --work " +
                                 (dir / "runs").string(),
                             dir / "driver.log");
  ExactlyOnce check(url, name);
  ASSERT_TRUE(wait_for_running_tasks(2)) << read_file(dir / "driver.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  run_command("scancel -n slamtune-" + name);
  check.observe();
  ASSERT_EQ(wait_exit(driver, std::chrono::seconds(300)), 0) << read_file(dir / "driver.log");
  check.check_final(kStudyRuns);
  EXPECT_EQ(check.runs(), kStudyRuns);
  // A second array replaced the cancelled one.
  const std::string log = read_file(dir / "driver.log");
  const auto first = log.find("slurm: submitted job");
  ASSERT_NE(first, std::string::npos) << log;
  EXPECT_NE(log.find("slurm: submitted job", first + 1), std::string::npos) << log;
}

}  // namespace
