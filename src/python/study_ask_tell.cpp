#include "python/study_ask_tell.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <variant>

#include "core/input_error.hpp"
#include "dataset/stereo_sequence.hpp"
#include "exec/executor.hpp"
#include "python/json_to_python.hpp"
#include "python/trajectory_arrays.hpp"
#include "studyfile/study_sequence.hpp"
#include "target/pose_frames.hpp"
#include "traj/alignment.hpp"

namespace py = pybind11;

namespace slamtune::python {
namespace {

constexpr std::chrono::seconds kHeartbeatEvery{5};

}  // namespace

AskTellWorker::AskTellWorker(const std::string& storage_url, const std::string& study_name,
                             const std::string& alignment) {
  score_.alignment = traj::parse_alignment(alignment, "align");
  py::gil_scoped_release release;
  storage_ = storage::open_storage(storage_url);
  const auto info = storage_->find_study(study_name);
  if (!info) throw InputError(storage_url, 0, fmt::format("holds no study '{}'", study_name));
  study_ = *info;
  if (const auto file = study_.attributes.find("study_file");
      file != study_.attributes.end() && file->is_string() &&
      std::filesystem::exists(file->get<std::string>()))
    file_ = studyfile::load_study_file(file->get<std::string>());
  worker_ = storage_->register_worker(study_.id).id;
  heartbeat_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, kHeartbeatEvery, [this] { return stopping_; })) {
      lock.unlock();
      try {
        storage_->heartbeat(worker_);
      } catch (const std::exception&) {
        // A storage that cannot be reached now: the next beat tries again, and a tell then
        // says what went wrong.
      }
      lock.lock();
    }
  });
}

AskTellWorker::~AskTellWorker() {
  try {
    close();
  } catch (...) {
  }
}

void AskTellWorker::close() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  py::gil_scoped_release release;
  if (heartbeat_.joinable()) heartbeat_.join();
  storage_->unregister_worker(worker_);
}

py::object AskTellWorker::claim() {
  std::optional<storage::RunRecord> run;
  storage::TrialRecord trial;
  {
    py::gil_scoped_release release;
    run = storage_->claim_run(study_.id, worker_);
    if (run) {
      trial = storage_->trial(run->trial);
      claimed_at_[run->id] = std::chrono::steady_clock::now();
    }
  }
  if (!run) return py::none();
  py::dict d;
  d["run"] = run->id;
  d["trial"] = trial.id;
  d["number"] = trial.number;
  d["step"] = trial.step;
  d["config"] = to_python(nlohmann::ordered_json(slamtune::to_json(trial.config)));
  d["seed"] = run->spec.seed;
  d["sequence"] = run->spec.sequence;
  d["sequence_path"] = run->spec.sequence_path;
  d["first_frame"] = run->spec.first_frame;
  d["end_frame"] = run->spec.end_frame;
  d["fidelity"] = run->spec.fidelity;
  d["repeat"] = run->spec.repeat;
  return d;
}

target::SequenceRef AskTellWorker::sequence_of(const storage::RunRecord& record) const {
  const dataset::FrameRangeSpec range{static_cast<std::size_t>(record.spec.first_frame),
                                      static_cast<std::size_t>(record.spec.end_frame)};
  if (file_) {
    if (const auto* entry = file_->find_sequence(record.spec.sequence))
      return studyfile::open_study_sequence(*entry, record.spec.sequence_path, range,
                                            file_->path.string());
  }
  return target::sequence_ref(dataset::open_stereo_sequence(record.spec.sequence_path, range),
                              record.spec.sequence);
}

double AskTellWorker::seconds_since_claim(storage::RunId run) {
  const auto found = claimed_at_.find(run);
  if (found == claimed_at_.end()) return 0.0;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - found->second).count();
}

void AskTellWorker::finish(storage::RunId run, storage::RunResultRecord record) {
  record.wall_seconds = seconds_since_claim(run);
  if (!storage_->finish_run(run, worker_, record))
    throw InputError("tell", 0,
                     fmt::format("run {} is not held by this loop any more (told already, or "
                                 "queued again after this process was silent); ask() again",
                                 run));
  claimed_at_.erase(run);
}

py::object AskTellWorker::tell_trajectory(storage::RunId run, py::handle stamps,
                                          py::handle positions, py::handle orientations) {
  const SharedTrajectory estimate = trajectory_from_arrays(stamps, positions, orientations);
  nlohmann::json metrics;
  {
    py::gil_scoped_release release;
    const storage::RunRecord record = storage_->run(run);
    const target::SequenceRef sequence = sequence_of(record);
    target::RunResult result;
    result.outcome = target::Outcome::ok;
    result.frames_expected = sequence.frame_count();
    auto frames = target::frames_of_poses(*estimate, sequence);
    if (const auto* reason = std::get_if<std::string>(&frames)) {
      result.outcome = target::Outcome::invalid_trajectory;
      result.cause = *reason;
    } else {
      result.frame_of = std::get<std::vector<std::size_t>>(std::move(frames));
      result.frames_tracked = result.frame_of.size();
      result.trajectory = *estimate;
    }
    target::score_run(result, sequence, truths_, score_);
    storage::RunResultRecord stored = exec::to_record(result);
    metrics = stored.metrics;
    finish(run, std::move(stored));
  }
  return to_python(nlohmann::ordered_json(metrics));
}

py::object AskTellWorker::tell_value(storage::RunId run, double value) {
  if (!std::isfinite(value))
    throw InputError(
        "value", 0,
        fmt::format("is {}; give a finite number, or tell(trial, failed=\"why\")", value));
  storage::RunResultRecord record;
  record.outcome = target::Outcome::ok;
  record.metrics = {{"ate_rmse", value}, {"told", "value"}};
  {
    py::gil_scoped_release release;
    finish(run, record);
  }
  return to_python(nlohmann::ordered_json(record.metrics));
}

void AskTellWorker::tell_failure(storage::RunId run, const std::string& cause) {
  if (cause.empty())
    throw InputError("failed", 0, "is empty; say why the run failed (it is stored and reported)");
  storage::RunResultRecord record;
  record.outcome = target::Outcome::crashed;
  record.cause = cause;
  py::gil_scoped_release release;
  finish(run, record);
}

}  // namespace slamtune::python
