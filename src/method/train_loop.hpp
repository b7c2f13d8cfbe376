#pragma once
// The train step's ask/tell loop over storage (Pipeline::run_train sets it up). It keeps the
// run queue filled: at least the executor's slots of trials are out at any time, and all that
// the optimiser can give without outcomes (a GA generation, a grid's next points). A trial is
// told as soon as its runs have finished, and the freed slot is asked for at once, so one run
// in doubt (its worker died and the stale limit has not passed) holds up only its own trial,
// never the live workers.
//
// Trials finish in any order, so the order in which they were told is stored with each trial
// (`told` in its attributes): a resumed step replays the same asks and tells, and the
// optimiser reaches the same state. With one slot this is the sequential loop: ask, run, tell.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "exec/run_executor.hpp"
#include "optim/optimizer.hpp"
#include "storage/storage.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::method {

// The trial attribute holding the 0-based position at which a train trial was told.
inline constexpr const char* kToldAttribute = "told";

struct TrainLoopInputs {
  const studyfile::StudyFile* file = nullptr;
  const studyfile::TrainStep* step = nullptr;
  storage::Storage* storage = nullptr;
  storage::StudyId study = 0;
  exec::RunExecutor* executor = nullptr;
  // The runs of one trial on a sequence: (sequence, repeat, seed, frames fraction).
  std::function<storage::RunSpec(const std::string&, std::int64_t, std::uint64_t, double)> run_spec;
  std::function<void(const std::string&)> say;
  std::vector<double> default_means;  // the default's mean per sequence (several sequences)
  // Runs at once: a time budget charges each run's wall time divided by it.
  std::size_t slots = 1;
  // A step started by a slamtune that asked whole batches and told them in ask order after the
  // batch had finished (no `told` order stored): resumed the same way, so that it replays.
  bool whole_batches = false;
};

// What the step spent and told.
struct TrainTally {
  std::size_t trials = 0;
  std::size_t runs = 0;
  double seconds = 0.0;         // the runs' wall time / the slots: what a time budget counts
  double summed_seconds = 0.0;  // the runs' wall time summed, as the report shows it
};

class TrainLoop {
 public:
  TrainLoop(TrainLoopInputs inputs, optim::Optimizer& optimizer);
  // Asks, queues, waits and tells until the optimiser is done or the budget spent. Throws
  // PipelineCancelled when the executor was cancelled, InputError when storage holds other
  // trials than the asks give (the study file changed).
  TrainTally run();
  // Both times, each named: with runs in parallel they differ by the slots.
  std::string time_text() const;
  std::string incumbent_text() const;

 private:
  // A trial asked, not told yet.
  struct Pending {
    optim::TrialRequest request;
    storage::TrialRecord record;      // once queued
    bool queued = false;              // written to storage with its runs
    std::size_t runs = 0;             // its runs (repeats x sequences)
    std::optional<std::size_t> told;  // where an earlier run of the step told it (replay)
  };
  // What telling a finished trial stores, tells and charges.
  struct Told {
    storage::TrialStateChange change;
    optim::Outcome outcome = optim::Outcome::failure();
    std::size_t runs = 0;
    std::size_t timed_runs = 0;  // runs with a result (and so a wall time)
    double wall_seconds = 0.0;
  };

  // How many trials may be out at once now.
  std::size_t window() const;
  // Whether the budget allows one more trial with the pending ones still out: their runs are
  // counted as if spent, at the mean wall time so far, so that a window wider than the slots
  // does not overspend a budget.
  bool budget_allows() const;
  // Asks the optimiser for what the window and the budget allow (no storage call yet).
  void ask_more();
  // Writes the asked trials and queues their runs, one storage call each; returns the runs.
  std::int64_t queue();
  // The pending trials whose runs have all finished and that may be told now, in telling
  // order: the stored order while replaying, then ask order.
  std::vector<storage::TrialId> tellable(
      const std::map<storage::TrialId, std::vector<storage::RunRecord>>& runs) const;
  // Tells what has finished, asking for the freed slot after each tell; returns the runs the
  // refills queued, or nullopt when nothing could be told.
  std::optional<std::int64_t> tell_finished();
  Told score(const Pending& pending, const std::vector<storage::RunRecord>& runs) const;
  void record_incumbent();

  TrainLoopInputs in_;
  optim::Optimizer& optimizer_;
  std::vector<Pending> pending_;  // in ask order
  TrainTally tally_;
  std::size_t pending_runs_ = 0;
  std::size_t timed_runs_ = 0;  // runs with a wall time, for the mean a projection uses
  // Seeds in training: run k of a config (counted over this step's trials of that config, in
  // ask order) uses seed k of the "train" family, so configs are compared on common random
  // numbers, and a config asked again (the GA re-running a parent, Hyperband promoting one)
  // gets fresh runs instead of repeating the seed it had.
  std::map<std::string, std::int64_t> earlier_runs_of_config_;
  // The optimiser's incumbent whenever it changes (config or mean), with the runs spent so far:
  // the anytime curve of what the step would hand out, stored whole after each tell pass.
  nlohmann::json incumbents_ = nlohmann::json::array();
  const optim::ConfigEstimate* last_incumbent_ = nullptr;
  double last_incumbent_mean_ = 0.0;
  bool incumbent_changed_ = false;
};

}  // namespace slamtune::method
