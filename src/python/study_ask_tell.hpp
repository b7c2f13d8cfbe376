#pragma once
// The Python loop of ask/tell as a worker of the study: the study's driver (`slamtune study
// run --executor workers`, started by python/slamtune/study.py) asks the optimiser and queues
// each trial's runs as for any target; this worker claims a queued run (ask) and finishes it
// with what the user's code produced (tell): a trajectory scored against the sequence's ground
// truth exactly as a run of a command target is (target::score_run, the study's alignment), a
// value, or a failure. The trials and runs are therefore stored like any other, and the
// storage's guarantees hold: a run is finished once, and a run held by a process that died is
// queued again by the driver (same host, pid gone) and asked again.

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "storage/storage.hpp"
#include "studyfile/study_file.hpp"
#include "target/run_scoring.hpp"

namespace slamtune::python {

class AskTellWorker {
 public:
  // `alignment`: the study's objective alignment (se3 or sim3).
  AskTellWorker(const std::string& storage_url, const std::string& study_name,
                const std::string& alignment);
  ~AskTellWorker();
  AskTellWorker(const AskTellWorker&) = delete;
  AskTellWorker& operator=(const AskTellWorker&) = delete;

  // The next queued run of the study, claimed for this worker, as a dict (run, trial, number,
  // step, config, seed, sequence, sequence_path, first_frame, end_frame, fidelity, repeat);
  // None when nothing is queued at the moment.
  pybind11::object claim();
  // Finishes a claimed run; each returns the metrics stored. InputError when the run is not
  // held by this worker (told twice, or taken back because the process was silent).
  pybind11::object tell_trajectory(storage::RunId run, pybind11::handle stamps,
                                   pybind11::handle positions, pybind11::handle orientations);
  pybind11::object tell_value(storage::RunId run, double value);
  void tell_failure(storage::RunId run, const std::string& cause);
  // Stops the heartbeat and says the worker has stopped (its unfinished claims are re-queued).
  void close();

 private:
  void finish(storage::RunId run, storage::RunResultRecord record);
  // The run's sequence and frame range, opened as the study's setup opens it for a worker.
  target::SequenceRef sequence_of(const storage::RunRecord& record) const;
  double seconds_since_claim(storage::RunId run);

  std::unique_ptr<storage::Storage> storage_;
  storage::StudyInfo study_;
  // The study file the driver recorded (its sequences' rectify_alpha and ground_truth), if any.
  std::optional<studyfile::StudyFile> file_;
  storage::WorkerId worker_ = 0;
  target::ScoreOptions score_;
  target::GroundTruthCache truths_;
  std::map<storage::RunId, std::chrono::steady_clock::time_point> claimed_at_;
  // The heartbeat covers the time the user's code takes between ask and tell (a learned SLAM
  // may take minutes): without it the driver would take the run back after its stale limit.
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread heartbeat_;
};

}  // namespace slamtune::python
