#pragma once
// Where studies live: studies, trials (a config and its state) and runs (one execution of a
// trial's config on a sequence with a seed), written so that a killed process loses nothing it
// finished. Callers (executor, pipeline steps, exports) only see this interface; SQLite is the
// first backend, and a PostgreSQL backend for many machines can follow without changing them.
//
// Guarantees every backend gives:
// - every call is one short transaction: a run is durable the moment finish_run() returns;
// - claim_run() hands a queued run to exactly one worker, even across processes;
// - a run left `running` by a dead worker is re-queued by requeue_stale_runs(), and a late
//   finish_run() from a worker that lost its claim is refused, so no run is stored twice;
// - an object may be shared by the threads of one process (calls are serialised inside).

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.hpp"
#include "target/outcome.hpp"

namespace slamtune::storage {

using StudyId = std::int64_t;
using TrialId = std::int64_t;
using RunId = std::int64_t;
using WorkerId = std::int64_t;

enum class TrialState { pending, running, complete, failed, pruned };
enum class RunState {
  queued,       // waiting for a worker
  running,      // claimed by a worker that sends heartbeats
  finished,     // ended with an outcome (ok or a failure); final
  interrupted,  // stopped by Ctrl-C; re-queued by the next resume
};

std::string_view to_string(TrialState state);
std::string_view to_string(RunState state);
std::optional<TrialState> parse_trial_state(std::string_view word);
std::optional<RunState> parse_run_state(std::string_view word);

struct StudyInfo {
  StudyId id = 0;
  std::string name;
  nlohmann::json attributes = nlohmann::json::object();  // free-form (target, space, steps ...)
  double created_at = 0.0;                               // unix seconds
};

// A trial to add. Trials are unique per (study, step, key): adding the same one twice returns
// the existing trial, which makes pipeline steps idempotent on resume.
struct TrialSpec {
  std::string step;  // pipeline step that owns it ("baseline", "train", ...; "" for plain runs)
  Config config;
  std::string key;  // identity within the step; empty = config_key(config)
  nlohmann::json attributes = nlohmann::json::object();  // e.g. {"generation": 3}
};

struct TrialRecord {
  TrialId id = 0;
  StudyId study = 0;
  std::int64_t number = 0;  // 0-based order of creation within the study
  std::string step;
  std::string key;
  Config config;
  TrialState state = TrialState::pending;
  std::optional<double> objective;  // set by the owner of the trial (e.g. mean ATE)
  nlohmann::json attributes = nlohmann::json::object();
};

// One run to execute. Runs are unique per (trial, sequence, first_frame, end_frame, fidelity,
// repeat): enqueueing again returns the existing run (finished or not), never a duplicate.
struct RunSpec {
  std::string sequence;       // name of the sequence (a label; the path says where it is)
  std::string sequence_path;  // directory given to the target
  std::int64_t first_frame = 0;
  std::int64_t end_frame = 0;  // exclusive: frames [first_frame, end_frame)
  std::uint64_t seed = 0;
  double fidelity = 1.0;  // fraction of the budget (multi-fidelity optimisers); 1 = full
  std::int64_t repeat = 0;
};

// What a finished (or interrupted) run produced. Only `ok` runs have "ate_rmse" in metrics.
struct RunResultRecord {
  target::Outcome outcome = target::Outcome::crashed;
  std::string cause;  // human-readable why, for failures ("killed by SIGSEGV", "exit 3 ...")
  std::optional<int> exit_code;
  std::optional<int> signal;
  nlohmann::json metrics = nlohmann::json::object();  // ate_rmse, ate_mean, frames_tracked ...
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;
  std::int64_t peak_rss_kb = 0;
  std::string workdir;
  std::string stdout_log;
  std::string stderr_log;
  std::string trajectory;
  std::string stderr_tail;  // last lines of stderr, so a failure explains itself in reports

  std::optional<double> ate_rmse() const;  // nullopt unless ok and scored
};

struct RunRecord {
  RunId id = 0;
  TrialId trial = 0;
  StudyId study = 0;
  RunSpec spec;
  RunState state = RunState::queued;
  std::int64_t attempts = 0;              // how many times it was claimed
  std::optional<WorkerId> worker;         // current or last claimant
  double queued_at = 0.0;                 // unix seconds
  double started_at = 0.0;                // of the latest attempt, 0 if never
  double finished_at = 0.0;               // 0 unless finished
  std::optional<RunResultRecord> result;  // set when finished or interrupted
};

// A process (or thread pool) that claims runs. Liveness is its heartbeat plus, on the same host,
// whether its pid still exists, so a run of a kill -9'd worker is re-queued at once on resume.
struct WorkerInfo {
  WorkerId id = 0;
  std::string host;
  std::int64_t pid = 0;
  std::string job_id;  // the batch job it runs in ("1234_5" for a Slurm array task), "" if none
  double started_at = 0.0;
  double heartbeat_at = 0.0;
};

// The runs to queue for one trial (Storage::enqueue_runs_of_trials).
struct TrialRuns {
  TrialId trial = 0;
  std::vector<RunSpec> runs;
};

// A trial's new state and objective (Storage::set_trial_states).
struct TrialStateChange {
  TrialId trial = 0;
  TrialState state = TrialState::pending;
  std::optional<double> objective;
  // When set, replaces the trial's attributes in the same write (the pipeline adds what the
  // trial's runs came to when it tells a training trial, so readers need not read the runs).
  std::optional<nlohmann::json> attributes;
};

// A trial as stored, its JSON columns as text and its strings as views into the backend's
// row (valid during the visit only): whole-step readers (a step of a million trials) parse
// only what they use, with a fast parser, instead of building two JSON documents per trial.
struct StoredTrial {
  TrialId id = 0;
  std::int64_t number = 0;
  std::string_view key;
  std::string_view config;  // JSON object text
  TrialState state = TrialState::pending;
  std::optional<double> objective;
  std::string_view attributes;  // JSON object text ("" when never written)
};

// Trial numbers from `first` to `last`, both included.
struct NumberRange {
  std::int64_t first = std::numeric_limits<std::int64_t>::min();
  std::int64_t last = std::numeric_limits<std::int64_t>::max();
};

struct RunFilter {
  std::optional<TrialId> trial;
  std::optional<std::string> step;  // runs of the trials of this step
  std::optional<RunState> state;
};

struct StudyCounts {
  std::int64_t trials = 0;
  std::map<RunState, std::int64_t> runs_by_state;
  std::map<target::Outcome, std::int64_t> finished_by_outcome;
  std::int64_t runs() const;
};

// --- values of the dashboard reads (see the block at the end of Storage)

// One pipeline step of a study (trials grouped by TrialRecord::step) at a glance.
struct StepSummary {
  std::string step;
  std::int64_t trials = 0;
  std::int64_t queued = 0;    // runs in state queued or interrupted (both wait for a worker)
  std::int64_t running = 0;   // runs in state running
  std::int64_t finished = 0;  // runs in state finished, whatever their outcome
  std::int64_t failed = 0;    // finished runs whose outcome is_failure()
  std::optional<double> best_objective;  // lowest TrialRecord::objective of the step's trials
  double first_started_at = 0.0;         // earliest run started_at > 0 (0: no run ever started)
  double last_finished_at = 0.0;         // latest run finished_at (0: none finished)
  // Latest of: run queued_at, started_at, finished_at and trial creation (0: nothing yet).
  double last_activity_at = 0.0;
};

// Finished runs that failed, grouped by (outcome, cause).
struct FailureCause {
  target::Outcome outcome = target::Outcome::crashed;
  std::string cause;
  std::int64_t runs = 0;
  double last_finished_at = 0.0;
};

enum class TrialSort { number, objective, state, finished_at };
std::string_view to_string(TrialSort sort);
std::optional<TrialSort> parse_trial_sort(std::string_view word);

// Which trials, in which order, which slice.
struct TrialQuery {
  std::optional<std::string> step;  // only the trials of this step
  std::optional<TrialState> state;  // only trials in this state
  std::string config_contains;      // only trials whose config_key(config) contains it ("": all)
  TrialSort sort = TrialSort::number;
  bool descending = false;
  std::int64_t offset = 0;  // rows skipped after filtering and sorting (>= 0)
  std::int64_t limit = 50;  // rows returned at most (1..1000)
};

// A trial with its runs counted.
struct TrialRow {
  TrialRecord trial;
  std::int64_t runs = 0;    // all runs of the trial
  std::int64_t queued = 0;  // queued or interrupted
  std::int64_t running = 0;
  std::int64_t finished = 0;      // whatever the outcome
  std::int64_t failed = 0;        // finished with a failure outcome
  double last_finished_at = 0.0;  // 0 when none finished
};

struct TrialPage {
  std::int64_t total = 0;  // trials matching the filter (not only this page)
  std::vector<TrialRow> rows;
};

struct WorkerRow {
  WorkerInfo worker;
  std::optional<double> stopped_at;  // set by unregister_worker() or mark_worker_lost()
  std::int64_t running = 0;          // runs it holds now (state running)
  std::int64_t finished = 0;         // runs it finished
  // Stopped without saying so: declared dead by the heartbeat rule or its batch job's end. A
  // worker that stops itself stops at its last heartbeat; a lost one heartbeat before that.
  bool lost() const { return stopped_at && *stopped_at > worker.heartbeat_at; }
};

class Storage {
 public:
  virtual ~Storage() = default;
  // The URL it was opened with ("sqlite:studies/a.db").
  virtual std::string url() const = 0;
  // Version of the on-disk schema this backend reads and writes.
  virtual int schema_version() const = 0;

  // --- studies
  // The study of that name, created with `attributes` if absent (attributes of an existing
  // study are left as they are).
  virtual StudyInfo open_study(const std::string& name,
                               const nlohmann::json& attributes = nlohmann::json::object()) = 0;
  virtual std::optional<StudyInfo> find_study(const std::string& name) = 0;
  virtual std::vector<StudyInfo> list_studies() = 0;
  // Small key -> JSON store per study, for resumable step state (optimizer state, step done).
  virtual void set_study_value(StudyId study, const std::string& key,
                               const nlohmann::json& value) = 0;
  virtual std::optional<nlohmann::json> study_value(StudyId study, const std::string& key) = 0;
  // Every key -> value of the study (storage copy).
  virtual std::map<std::string, nlohmann::json> study_values(StudyId study) = 0;

  // --- trials
  virtual TrialRecord add_trial(StudyId study, const TrialSpec& spec) = 0;
  virtual TrialRecord trial(TrialId id) = 0;
  // All trials of a study in creation order; only those of `step` when given.
  virtual std::vector<TrialRecord> list_trials(StudyId study,
                                               std::optional<std::string> step = std::nullopt) = 0;
  // set_trial_states with one change.
  void set_trial_state(TrialId id, TrialState state,
                       std::optional<double> objective = std::nullopt);
  // The trials of `step` in creation order, one row at a time (see StoredTrial); `visit` must not
  // call this storage.
  void visit_stored_trials(StudyId study, const std::string& step,
                           const std::function<void(const StoredTrial&)>& visit) {
    visit_stored_trial_range(study, step, NumberRange{}, visit);
  }
  // The same for the trials numbered within `numbers`.
  virtual void visit_stored_trial_range(StudyId study, const std::string& step, NumberRange numbers,
                                        const std::function<void(const StoredTrial&)>& visit) = 0;
  // The lowest and the highest number of the step's trials (nullopt: it has none), from two
  // index ends: a reader of a big step splits it into ranges, one per thread and connection.
  virtual std::optional<NumberRange> step_numbers(StudyId study, const std::string& step) = 0;
  // At least as many as any step of the study has trials: the span of its trial numbers, which
  // are unique in a study. Two ends of an index, where a count reads every entry (0.7 s for a
  // million on PostgreSQL): a reader reserves its views once with it; the memory of views it
  // never fills is never touched.
  virtual std::int64_t trials_upper_bound(StudyId study) = 0;

  // --- the driver's batches: what it writes and reads for each batch of asks, in a few round
  // trips instead of a few per trial. Each means the same as the single call for every
  // element, in order; the defaults make exactly those calls, and a backend whose calls cost a
  // round trip each (PostgreSQL) writes the whole batch in one transaction.
  virtual std::vector<TrialRecord> add_trials(StudyId study, std::span<const TrialSpec> specs);
  virtual void enqueue_runs_of_trials(std::span<const TrialRuns> batches);
  // The runs of these trials, ordered by id.
  virtual std::vector<RunRecord> runs_of_trials(StudyId study, std::span<const TrialId> trials);
  // In one transaction on both backends.
  virtual void set_trial_states(std::span<const TrialStateChange> changes) = 0;

  // --- runs
  // Queues runs of a trial; returns their ids in the order given (existing ids for runs that
  // were already there, whatever their state).
  virtual std::vector<RunId> enqueue_runs(TrialId trial, std::span<const RunSpec> runs) = 0;
  virtual RunRecord run(RunId id) = 0;
  // Stores a run as it stood in another storage (storage copy): a finished run with its result
  // and times; a run that was running or interrupted there comes back queued, since its claim
  // does not travel. Throws std::invalid_argument when the trial already has that run.
  virtual RunId import_run(TrialId trial, const RunRecord& run) = 0;
  virtual std::vector<RunRecord> list_runs(StudyId study, const RunFilter& filter = {}) = 0;

  // --- work distribution
  virtual WorkerInfo register_worker(StudyId study) = 0;
  // Refreshes the worker's heartbeat (covers all runs it holds).
  // A heartbeat also clears a stop mark: a worker declared lost that was only silent (a
  // network blip) is working again, and its new claims must not count as a dead worker's.
  virtual void heartbeat(WorkerId worker) = 0;
  // The worker stops itself (its last heartbeat is now): its held runs count as stale at the
  // next requeue_stale_runs().
  virtual void unregister_worker(WorkerId worker) = 0;
  // Marks stopped a worker that is dead without having said so (its batch job ended:
  // scancel, node failure), keeping its last heartbeat. requeue_stale_runs() does the same for
  // every worker whose runs it puts back.
  virtual void mark_worker_lost(WorkerId worker) = 0;
  // Atomically moves the oldest queued run (of `step` if given) to running for `worker`. The
  // PostgreSQL backend takes the oldest after the last run this process claimed, so a run
  // queued again behind that one (a dead worker's) waits until too few are ahead, or 10 s
  // (PostgresOptions::whole_queue_every).
  std::optional<RunRecord> claim_run(StudyId study, WorkerId worker,
                                     std::optional<std::string> step = std::nullopt);
  // The same for up to `max_runs` of the oldest queued runs at once, in id order: one round
  // trip for a worker with that many free slots.
  virtual std::vector<RunRecord> claim_runs(StudyId study, WorkerId worker, std::size_t max_runs,
                                            std::optional<std::string> step = std::nullopt) = 0;
  // Stores the result and marks the run finished, in one transaction. Returns false (and
  // stores nothing) when the run is no longer held by `worker` (it was re-queued as stale).
  virtual bool finish_run(RunId id, WorkerId worker, const RunResultRecord& result) = 0;
  // Marks a held run interrupted (Ctrl-C); the next requeue_stale_runs() queues it again.
  virtual bool interrupt_run(RunId id, WorkerId worker, const RunResultRecord& partial) = 0;
  // Re-queues interrupted runs and running runs whose worker is dead (same host, pid gone) or
  // silent for longer than `stale_after`. Returns how many runs went back to the queue.
  virtual std::int64_t requeue_stale_runs(StudyId study, std::chrono::seconds stale_after) = 0;

  virtual StudyCounts counts(StudyId study) = 0;
  // Runs by state, unfinished states only (queued, running, interrupted): what a driver
  // polls while it waits, at a cost that does not grow with the runs already finished.
  virtual std::map<RunState, std::int64_t> unfinished_runs(StudyId study) = 0;

  // --- reads for dashboards
  // Small, bounded answers for `slamtune serve`, so that no page needs every run of a study.
  // All are read-only and run in one consistent snapshot each. A backend implements them with
  // aggregate queries; each must cost at most a scan of the study's trials and an index range
  // of its runs, never a transfer of all runs to the client.

  // One row per distinct TrialRecord::step of the study that has at least one trial, ordered
  // by the step's first trial number (pipeline order). Run counts cover the runs of the step's
  // trials; see StepSummary for each field.
  virtual std::vector<StepSummary> step_summaries(StudyId study) = 0;

  // Finished runs with a failure outcome (target::is_failure: not ok, not interrupted) of the
  // study, or of the trials of `step` when given, grouped by (outcome, cause text exactly as
  // stored), the most runs first, ties by latest finished_at first; at most `limit` groups.
  virtual std::vector<FailureCause> failure_causes(StudyId study, std::optional<std::string> step,
                                                   std::int64_t limit) = 0;

  // One page of the study's trials: filtered by query.step / state / config_contains (a plain,
  // case-sensitive substring of the trial's key or of its config as stored, i.e. the JSON text
  // of to_json(config) such as {"noise":0.1}; no wildcards), sorted by query.sort in the
  // direction asked, ties by number in the same direction: number; objective: the trials with
  // an objective by objective, then those without one by number (last in both directions);
  // state: by the state word alphabetically; finished_at: by the trial's latest run
  // finished_at (0 when none). Then query.offset rows skipped, query.limit returned (an offset
  // past the end gives no rows; total still counts every match).
  virtual TrialPage trial_page(StudyId study, const TrialQuery& query) = 0;

  // The trial of the study with that TrialRecord::number, if any.
  virtual std::optional<TrialRecord> trial_by_number(StudyId study, std::int64_t number) = 0;

  // The study's workers, latest registered first, at most `limit` (`study status`, the Slurm
  // executor matching ended array tasks to their workers, the dashboard).
  virtual std::vector<WorkerRow> list_workers(StudyId study, std::int64_t limit) = 0;

  // A cheap fingerprint of everything a dashboard shows of the study: it changes whenever a
  // trial is added or changes state or objective, a run is queued, claimed, finished,
  // interrupted or re-queued, or a study value is added or changes its length (a value
  // rewritten with the same length may be missed). Equal tokens: nothing the dashboard shows
  // changed. Opaque text; only compared for equality, never parsed. Called every 100 ms by
  // each page that waits for a change, so it must cost no scan of the finished runs (SQLite:
  // per-state counts of the trials from a covering index; max run id, started_at and
  // finished_at from indexes; counts of the queued, running and interrupted runs only).
  virtual std::string change_token(StudyId study) = 0;

  // Every run list_runs(study, filter) returns, in the same order, handed to `visit` one at a
  // time instead of as one vector: what a reader of a large step keeps is up to it (the
  // dashboard's figures read 300,000 runs in the memory of their aggregates). `visit` must not
  // call this storage (a backend may hold its lock and a cursor meanwhile).
  virtual void visit_runs(StudyId study, const RunFilter& filter,
                          const std::function<void(RunRecord&&)>& visit) = 0;
};

// A JSON column as stored by any backend: "" (never written) and null (a TrialSpec written
// with {} attributes) read as {}, since every reader of attributes and metrics looks keys up.
nlohmann::json parse_json_column(const std::string& text);

// Opens a storage by URL: "sqlite:PATH" (file created if absent), "sqlite::memory:" (one
// process only) or "postgresql://USER@HOST:PORT/DB" (also "postgres://", any libpq URI; the
// schema is created in an empty database). Throws InputError for an unknown scheme, an
// unusable file, a refused connection or a database that is not a slamtune one.
std::unique_ptr<Storage> open_storage(std::string_view url);

// Opens an existing storage for reading only (dashboards): SQLite opens the file with
// SQLITE_OPEN_READONLY and creates nothing (no file, no schema, no index, no WAL switch); every
// write method then throws. InputError when the file does not exist or is not a slamtune study.
std::unique_ptr<Storage> open_storage_read_only(std::string_view url);

}  // namespace slamtune::storage
