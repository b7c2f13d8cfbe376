#include "storage/sqlite_storage.hpp"

#include <unistd.h>

#include <bit>
#include <chrono>
#include <filesystem>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "storage/process_liveness.hpp"
#include "storage/sqlite_rows.hpp"

namespace slamtune::storage {
namespace {

using sqlite::Statement;
using sqlite::WriteTransaction;

double now_unix() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Version 1 of the schema; kMigrations take it to kSchemaVersion. A file written by a newer
// slamtune is refused rather than misread.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE studies(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  attributes TEXT NOT NULL,
  created_at REAL NOT NULL);
CREATE TABLE study_values(
  study_id INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  key TEXT NOT NULL,
  value TEXT NOT NULL,
  PRIMARY KEY(study_id, key));
CREATE TABLE trials(
  id INTEGER PRIMARY KEY,
  study_id INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  number INTEGER NOT NULL,
  step TEXT NOT NULL,
  key TEXT NOT NULL,
  config TEXT NOT NULL,
  state TEXT NOT NULL,
  objective REAL,
  attributes TEXT NOT NULL,
  created_at REAL NOT NULL,
  UNIQUE(study_id, step, key),
  UNIQUE(study_id, number));
CREATE TABLE workers(
  id INTEGER PRIMARY KEY,
  study_id INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  host TEXT NOT NULL,
  pid INTEGER NOT NULL,
  process_start TEXT NOT NULL,
  started_at REAL NOT NULL,
  heartbeat_at REAL NOT NULL,
  stopped_at REAL);
CREATE TABLE runs(
  id INTEGER PRIMARY KEY,
  study_id INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  trial_id INTEGER NOT NULL REFERENCES trials(id) ON DELETE CASCADE,
  sequence TEXT NOT NULL,
  sequence_path TEXT NOT NULL,
  first_frame INTEGER NOT NULL,
  end_frame INTEGER NOT NULL,
  seed INTEGER NOT NULL,
  fidelity REAL NOT NULL,
  repeat INTEGER NOT NULL,
  state TEXT NOT NULL,
  attempts INTEGER NOT NULL DEFAULT 0,
  worker_id INTEGER REFERENCES workers(id),
  queued_at REAL NOT NULL,
  started_at REAL NOT NULL DEFAULT 0,
  finished_at REAL NOT NULL DEFAULT 0,
  outcome TEXT,
  cause TEXT,
  exit_code INTEGER,
  signal INTEGER,
  metrics TEXT,
  wall_seconds REAL,
  cpu_seconds REAL,
  peak_rss_kb INTEGER,
  workdir TEXT,
  stdout_log TEXT,
  stderr_log TEXT,
  trajectory TEXT,
  stderr_tail TEXT,
  UNIQUE(trial_id, sequence, first_frame, end_frame, fidelity, repeat));
CREATE INDEX runs_by_state ON runs(study_id, state, id);
CREATE INDEX runs_by_trial ON runs(trial_id);
CREATE INDEX workers_by_study ON workers(study_id);
)sql";

// kMigrations[i] takes a file from version i + 1 to i + 2.
constexpr const char* kMigrations[] = {
    // 2: the batch job a worker runs in, so `study status` and the Slurm executor can name it.
    "ALTER TABLE workers ADD COLUMN job_id TEXT NOT NULL DEFAULT ''",
};
static_assert(std::size(kMigrations) + 1 == SqliteStorage::kSchemaVersion);

// For the dashboard reads (sqlite_dashboard_reads.cpp): per-trial run counts and the latest
// activity without touching the runs' wide rows, trials of a step in number order, a worker's
// runs, and the latest start and finish in O(log n).
constexpr const char* kDashboardIndexes = R"sql(
CREATE INDEX IF NOT EXISTS runs_by_study_trial ON runs(study_id, trial_id, state, outcome,
  queued_at, started_at, finished_at);
CREATE INDEX IF NOT EXISTS runs_by_finish ON runs(study_id, finished_at);
CREATE INDEX IF NOT EXISTS runs_by_start ON runs(study_id, started_at);
CREATE INDEX IF NOT EXISTS trials_by_step ON trials(study_id, step, number);
CREATE INDEX IF NOT EXISTS runs_by_worker ON runs(worker_id, state);
CREATE INDEX IF NOT EXISTS trials_by_state ON trials(study_id, state, number, objective);
CREATE INDEX IF NOT EXISTS trials_by_objective ON trials(study_id, objective, number);
CREATE INDEX IF NOT EXISTS trials_by_step_objective ON trials(study_id, step, objective, number);
)sql";

// A run's result, in the column order that both the copy's INSERT and the finish's UPDATE
// use: outcome, cause, exit_code, signal, metrics, wall_seconds, cpu_seconds, peak_rss_kb,
// workdir, stdout_log, stderr_log, trajectory, stderr_tail, bound from parameter `first` on.
constexpr int kResultColumns = 13;
void bind_result(Statement& statement, int first, const RunResultRecord& result) {
  statement.bind(first, target::to_string(result.outcome))
      .bind(first + 1, result.cause)
      .bind(first + 2, result.exit_code)
      .bind(first + 3, result.signal)
      .bind(first + 4, result.metrics.dump())
      .bind(first + 5, result.wall_seconds)
      .bind(first + 6, result.cpu_seconds)
      .bind(first + 7, result.peak_rss_kb)
      .bind(first + 8, result.workdir)
      .bind(first + 9, result.stdout_log)
      .bind(first + 10, result.stderr_log)
      .bind(first + 11, result.trajectory)
      .bind(first + 12, result.stderr_tail);
}

}  // namespace

namespace sqlite_rows {

const char* const kRunColumns =
    "r.id, r.trial_id, r.study_id, r.sequence, r.sequence_path, r.first_frame, r.end_frame, "
    "r.seed, r.fidelity, r.repeat, r.state, r.attempts, r.worker_id, r.queued_at, r.started_at, "
    "r.finished_at, r.outcome, r.cause, r.exit_code, r.signal, r.metrics, r.wall_seconds, "
    "r.cpu_seconds, r.peak_rss_kb, r.workdir, r.stdout_log, r.stderr_log, r.trajectory, "
    "r.stderr_tail";

const char* const kTrialColumns =
    "id, study_id, number, step, key, config, state, objective, attributes";

RunRecord read_run(const Statement& s) {
  RunRecord r;
  r.id = s.int64(0);
  r.trial = s.int64(1);
  r.study = s.int64(2);
  r.spec.sequence = s.text(3);
  r.spec.sequence_path = s.text(4);
  r.spec.first_frame = s.int64(5);
  r.spec.end_frame = s.int64(6);
  r.spec.seed = std::bit_cast<std::uint64_t>(s.int64(7));
  r.spec.fidelity = s.real(8);
  r.spec.repeat = s.int64(9);
  r.state = parse_run_state(s.text(10)).value_or(RunState::queued);
  r.attempts = s.int64(11);
  r.worker = s.optional_int64(12);
  r.queued_at = s.real(13);
  r.started_at = s.real(14);
  r.finished_at = s.real(15);
  if (!s.is_null(16)) {
    RunResultRecord result;
    result.outcome = target::parse_outcome(s.text(16)).value_or(target::Outcome::crashed);
    result.cause = s.text(17);
    if (const auto code = s.optional_int64(18)) result.exit_code = static_cast<int>(*code);
    if (const auto sig = s.optional_int64(19)) result.signal = static_cast<int>(*sig);
    result.metrics = parse_json_column(s.text(20));
    result.wall_seconds = s.real(21);
    result.cpu_seconds = s.real(22);
    result.peak_rss_kb = s.int64(23);
    result.workdir = s.text(24);
    result.stdout_log = s.text(25);
    result.stderr_log = s.text(26);
    result.trajectory = s.text(27);
    result.stderr_tail = s.text(28);
    r.result = std::move(result);
  }
  return r;
}

TrialRecord read_trial(const Statement& s) {
  TrialRecord t;
  t.id = s.int64(0);
  t.study = s.int64(1);
  t.number = s.int64(2);
  t.step = s.text(3);
  t.key = s.text(4);
  t.config = config_from_json(nlohmann::json::parse(s.text(5)));
  t.state = parse_trial_state(s.text(6)).value_or(TrialState::pending);
  t.objective = s.optional_real(7);
  t.attributes = parse_json_column(s.text(8));
  return t;
}

StudyInfo read_study(const Statement& s) {
  return StudyInfo{s.int64(0), s.text(1), parse_json_column(s.text(2)), s.real(3)};
}

}  // namespace sqlite_rows

using namespace sqlite_rows;

SqliteStorage::SqliteStorage(const std::string& path, sqlite::Access access)
    : path_(path),
      access_(access),
      db_(
          [&] {
            if (path != ":memory:" && access == sqlite::Access::read_write) {
              const auto parent = std::filesystem::path(path).parent_path();
              std::error_code ec;
              if (!parent.empty()) std::filesystem::create_directories(parent, ec);
            }
            return path;
          }(),
          access) {
  if (path != ":memory:") db_.exec(sqlite::kMapTheFile);
  if (access == sqlite::Access::read_only) {
    check_schema_read_only();
    find_dashboard_indexes();
    return;
  }
  // WAL: readers do not block the writer and a commit is one append. synchronous=NORMAL keeps
  // every commit safe against a killed process (only an OS crash could lose the last ones).
  if (path != ":memory:") db_.exec("PRAGMA journal_mode=WAL");
  db_.exec("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;");
  create_or_check_schema();
  find_dashboard_indexes();
}

void SqliteStorage::find_dashboard_indexes() {
  Statement found(
      db_,
      "SELECT count(*) FROM sqlite_master WHERE type='index' AND name IN "
      "('runs_by_study_trial','runs_by_finish','runs_by_start','trials_by_step',"
      "'runs_by_worker','trials_by_state','trials_by_objective','trials_by_step_objective')");
  found.step();
  dashboard_indexes_ = found.int64(0) == 8;
}

std::string SqliteStorage::indexed_by(const char* index) const {
  return dashboard_indexes_ ? std::string(" INDEXED BY ") + index : std::string();
}

void SqliteStorage::create_or_check_schema() {
  WriteTransaction tx(db_);
  Statement version(db_, "PRAGMA user_version");
  version.step();
  const auto found = version.int64(0);
  if (found == 0) {
    Statement any_table(db_, "SELECT count(*) FROM sqlite_master WHERE type='table'");
    any_table.step();
    if (any_table.int64(0) != 0)
      throw InputError(path_, 0,
                       "is an SQLite database but not a slamtune study file; use another path");
    db_.exec(kSchemaV1);
  } else if (found > kSchemaVersion) {
    throw InputError(path_, 0,
                     "was written with schema version " + std::to_string(found) +
                         ", newer than this slamtune reads (" + std::to_string(kSchemaVersion) +
                         "); use a newer slamtune");
  }
  for (auto from = std::max<std::int64_t>(found, 1); from < kSchemaVersion; ++from)
    db_.exec(kMigrations[from - 1]);
  if (found != kSchemaVersion) db_.exec("PRAGMA user_version=" + std::to_string(kSchemaVersion));
  // Indexes for the dashboard reads, added to files of any version (IF NOT EXISTS): a file
  // written before they existed gets them the next time a writer opens it.
  db_.exec(kDashboardIndexes);
  tx.commit();
}

void SqliteStorage::check_schema_read_only() {
  Statement version(db_, "PRAGMA user_version");
  version.step();
  const auto found = version.int64(0);
  if (found == 0) {
    throw InputError(path_, 0,
                     "is not a slamtune study file (no schema version); give the file that "
                     "'slamtune study run' writes");
  }
  if (found > kSchemaVersion) {
    throw InputError(path_, 0,
                     "was written with schema version " + std::to_string(found) +
                         ", newer than this slamtune reads (" + std::to_string(kSchemaVersion) +
                         "); use a newer slamtune");
  }
  Statement tables(db_,
                   "SELECT count(*) FROM sqlite_master WHERE type='table' AND name IN "
                   "('studies','study_values','trials','workers','runs')");
  tables.step();
  if (tables.int64(0) != 5)
    throw InputError(path_, 0, "is not a slamtune study file (tables missing)");
}

StudyInfo SqliteStorage::open_study(const std::string& name, const nlohmann::json& attributes) {
  std::lock_guard lock(mutex_);
  WriteTransaction tx(db_);
  Statement insert(db_,
                   "INSERT INTO studies(name, attributes, created_at) VALUES(?,?,?) "
                   "ON CONFLICT(name) DO NOTHING");
  insert.bind(1, name).bind(2, attributes.dump()).bind(3, now_unix()).run();
  Statement select(db_, "SELECT id, name, attributes, created_at FROM studies WHERE name=?");
  select.bind(1, name);
  select.step();
  StudyInfo info = read_study(select);
  tx.commit();
  return info;
}

std::optional<StudyInfo> SqliteStorage::find_study(const std::string& name) {
  std::lock_guard lock(mutex_);
  Statement select(db_, "SELECT id, name, attributes, created_at FROM studies WHERE name=?");
  select.bind(1, name);
  if (!select.step()) return std::nullopt;
  return read_study(select);
}

std::vector<StudyInfo> SqliteStorage::list_studies() {
  std::lock_guard lock(mutex_);
  Statement select(db_, "SELECT id, name, attributes, created_at FROM studies ORDER BY id");
  std::vector<StudyInfo> studies;
  while (select.step()) studies.push_back(read_study(select));
  return studies;
}

void SqliteStorage::set_study_value(StudyId study, const std::string& key,
                                    const nlohmann::json& value) {
  std::lock_guard lock(mutex_);
  WriteTransaction tx(db_);
  Statement upsert(db_,
                   "INSERT INTO study_values(study_id, key, value) VALUES(?,?,?) "
                   "ON CONFLICT(study_id, key) DO UPDATE SET value=excluded.value");
  upsert.bind(1, study).bind(2, key).bind(3, value.dump()).run();
  tx.commit();
}

std::optional<nlohmann::json> SqliteStorage::study_value(StudyId study, const std::string& key) {
  std::lock_guard lock(mutex_);
  Statement select(db_, "SELECT value FROM study_values WHERE study_id=? AND key=?");
  select.bind(1, study).bind(2, key);
  if (!select.step()) return std::nullopt;
  return nlohmann::json::parse(select.text(0));
}

std::map<std::string, nlohmann::json> SqliteStorage::study_values(StudyId study) {
  std::lock_guard lock(mutex_);
  Statement select(db_, "SELECT key, value FROM study_values WHERE study_id=? ORDER BY key");
  select.bind(1, study);
  std::map<std::string, nlohmann::json> values;
  while (select.step()) values[select.text(0)] = nlohmann::json::parse(select.text(1));
  return values;
}

TrialRecord SqliteStorage::add_trial(StudyId study, const TrialSpec& spec) {
  std::lock_guard lock(mutex_);
  const std::string key = spec.key.empty() ? config_key(spec.config) : spec.key;
  WriteTransaction tx(db_);
  Statement insert(db_,
                   "INSERT INTO trials(study_id, number, step, key, config, state, attributes, "
                   "created_at) SELECT ?1, coalesce(max(number) + 1, 0), ?2, ?3, ?4, ?5, ?6, ?7 "
                   "FROM trials WHERE study_id=?1 ON CONFLICT(study_id, step, key) DO NOTHING");
  insert.bind(1, study)
      .bind(2, spec.step)
      .bind(3, key)
      .bind(4, to_json(spec.config).dump())
      .bind(5, to_string(TrialState::pending))
      .bind(6, spec.attributes.dump())
      .bind(7, now_unix())
      .run();
  Statement select(db_, std::string("SELECT ") + kTrialColumns +
                            " FROM trials WHERE study_id=? AND step=? AND key=?");
  select.bind(1, study).bind(2, spec.step).bind(3, key);
  if (!select.step()) throw std::runtime_error("trial vanished after insert");
  TrialRecord record = read_trial(select);
  tx.commit();
  return record;
}

TrialRecord SqliteStorage::trial(TrialId id) {
  std::lock_guard lock(mutex_);
  Statement select(db_, std::string("SELECT ") + kTrialColumns + " FROM trials WHERE id=?");
  select.bind(1, id);
  if (!select.step()) throw std::out_of_range("no trial " + std::to_string(id));
  return read_trial(select);
}

std::vector<TrialRecord> SqliteStorage::list_trials(StudyId study,
                                                    std::optional<std::string> step) {
  std::lock_guard lock(mutex_);
  // Two statements, not one with "(?2 IS NULL OR step=?2)": SQLite plans a statement once for
  // any ?2, and that plan walks every trial of the study, so the one trial of a test step was
  // found by reading a million (0.1 s per call in a study of that size).
  Statement select(db_, fmt::format("SELECT {} FROM trials WHERE study_id=?1{} ORDER BY number",
                                    kTrialColumns, step ? " AND step=?2" : ""));
  select.bind(1, study);
  if (step) select.bind(2, *step);
  std::vector<TrialRecord> trials;
  while (select.step()) trials.push_back(read_trial(select));
  return trials;
}

std::int64_t SqliteStorage::trials_upper_bound(StudyId study) {
  std::lock_guard lock(mutex_);
  // Two subqueries: SQLite reads min() or max() from an index end only when it is alone.
  Statement bound(db_,
                  "SELECT coalesce((SELECT max(number) FROM trials WHERE study_id=?1) - "
                  "(SELECT min(number) FROM trials WHERE study_id=?1) + 1, 0)");
  bound.bind(1, study);
  bound.step();
  return bound.int64(0);
}

std::optional<NumberRange> SqliteStorage::step_numbers(StudyId study, const std::string& step) {
  std::lock_guard lock(mutex_);
  // Two subqueries: SQLite reads min() or max() from an index end only when it is alone.
  Statement ends(db_,
                 "SELECT (SELECT min(number) FROM trials WHERE study_id=?1 AND step=?2), "
                 "(SELECT max(number) FROM trials WHERE study_id=?1 AND step=?2)");
  ends.bind(1, study).bind(2, step);
  ends.step();
  if (ends.is_null(0)) return std::nullopt;
  return NumberRange{ends.int64(0), ends.int64(1)};
}

void SqliteStorage::visit_stored_trial_range(StudyId study, const std::string& step,
                                             NumberRange numbers,
                                             const std::function<void(const StoredTrial&)>& visit) {
  std::lock_guard lock(mutex_);
  Statement select(db_,
                   "SELECT id, number, key, config, state, objective, attributes FROM trials "
                   "WHERE study_id=? AND step=? AND number BETWEEN ? AND ? ORDER BY number");
  select.bind(1, study).bind(2, step).bind(3, numbers.first).bind(4, numbers.last);
  while (select.step()) {
    StoredTrial row;
    row.id = select.int64(0);
    row.number = select.int64(1);
    row.key = select.text_view(2);
    row.config = select.text_view(3);
    row.state = parse_trial_state(select.text_view(4)).value_or(TrialState::pending);
    row.objective = select.optional_real(5);
    row.attributes = select.text_view(6);
    visit(row);
  }
}

void SqliteStorage::set_trial_states(std::span<const TrialStateChange> changes) {
  std::lock_guard lock(mutex_);
  if (changes.empty()) return;
  WriteTransaction tx(db_);
  Statement update(db_,
                   "UPDATE trials SET state=?, objective=?, attributes=coalesce(?, attributes) "
                   "WHERE id=?");
  for (const auto& change : changes) {
    const std::optional<std::string> attributes =
        change.attributes ? std::optional<std::string>(change.attributes->dump()) : std::nullopt;
    update.bind(1, to_string(change.state))
        .bind(2, change.objective)
        .bind(3, attributes)
        .bind(4, change.trial)
        .run();
    update.reset();
  }
  tx.commit();
}

std::vector<RunId> SqliteStorage::enqueue_runs(TrialId trial, std::span<const RunSpec> runs) {
  std::lock_guard lock(mutex_);
  WriteTransaction tx(db_);
  Statement study_of(db_, "SELECT study_id FROM trials WHERE id=?");
  study_of.bind(1, trial);
  if (!study_of.step()) throw std::out_of_range("no trial " + std::to_string(trial));
  const StudyId study = study_of.int64(0);
  Statement insert(db_,
                   "INSERT INTO runs(study_id, trial_id, sequence, sequence_path, first_frame, "
                   "end_frame, seed, fidelity, repeat, state, queued_at) "
                   "VALUES(?,?,?,?,?,?,?,?,?,'queued',?) ON CONFLICT DO NOTHING");
  Statement select(db_,
                   "SELECT id FROM runs WHERE trial_id=? AND sequence=? AND first_frame=? AND "
                   "end_frame=? AND fidelity=? AND repeat=?");
  std::vector<RunId> ids;
  ids.reserve(runs.size());
  const double now = now_unix();
  for (const RunSpec& spec : runs) {
    insert.reset();
    insert.bind(1, study)
        .bind(2, trial)
        .bind(3, spec.sequence)
        .bind(4, spec.sequence_path)
        .bind(5, spec.first_frame)
        .bind(6, spec.end_frame)
        .bind(7, std::bit_cast<std::int64_t>(spec.seed))
        .bind(8, spec.fidelity)
        .bind(9, spec.repeat)
        .bind(10, now)
        .run();
    select.reset();
    select.bind(1, trial)
        .bind(2, spec.sequence)
        .bind(3, spec.first_frame)
        .bind(4, spec.end_frame)
        .bind(5, spec.fidelity)
        .bind(6, spec.repeat);
    if (!select.step()) throw std::runtime_error("run vanished after insert");
    ids.push_back(select.int64(0));
  }
  tx.commit();
  return ids;
}

RunRecord SqliteStorage::run(RunId id) {
  std::lock_guard lock(mutex_);
  Statement select(db_, std::string("SELECT ") + kRunColumns + " FROM runs r WHERE r.id=?");
  select.bind(1, id);
  if (!select.step()) throw std::out_of_range("no run " + std::to_string(id));
  return read_run(select);
}

RunId SqliteStorage::import_run(TrialId trial, const RunRecord& run) {
  std::lock_guard lock(mutex_);
  WriteTransaction tx(db_);
  Statement study_of(db_, "SELECT study_id FROM trials WHERE id=?");
  study_of.bind(1, trial);
  if (!study_of.step()) throw std::out_of_range("no trial " + std::to_string(trial));
  const StudyId study = study_of.int64(0);
  const bool finished = run.state == RunState::finished && run.result.has_value();
  const RunResultRecord empty;
  const RunResultRecord& r = finished ? *run.result : empty;
  Statement insert(db_,
                   "INSERT INTO runs(study_id, trial_id, sequence, sequence_path, first_frame, "
                   "end_frame, seed, fidelity, repeat, state, attempts, queued_at, started_at, "
                   "finished_at, outcome, cause, exit_code, signal, metrics, wall_seconds, "
                   "cpu_seconds, peak_rss_kb, workdir, stdout_log, stderr_log, trajectory, "
                   "stderr_tail) VALUES(?1,?2,?3,?4,?5,?6,?7,?8,?9,?10,?11,?12,?13,?14,?15,?16,"
                   "?17,?18,?19,?20,?21,?22,?23,?24,?25,?26,?27) ON CONFLICT DO NOTHING");
  insert.bind(1, study)
      .bind(2, trial)
      .bind(3, run.spec.sequence)
      .bind(4, run.spec.sequence_path)
      .bind(5, run.spec.first_frame)
      .bind(6, run.spec.end_frame)
      .bind(7, std::bit_cast<std::int64_t>(run.spec.seed))
      .bind(8, run.spec.fidelity)
      .bind(9, run.spec.repeat)
      .bind(10, std::string(to_string(finished ? RunState::finished : RunState::queued)))
      .bind(11, run.attempts)
      .bind(12, run.queued_at)
      .bind(13, finished ? run.started_at : 0.0)
      .bind(14, finished ? run.finished_at : 0.0);
  if (finished) {
    bind_result(insert, 15, r);
  } else {
    for (int i = 15; i < 15 + kResultColumns; ++i) insert.bind_null(i);
  }
  insert.run();
  if (db_.changes() != 1)
    throw std::invalid_argument(
        fmt::format("trial {} already has the run of sequence '{}' "
                    "repeat {}",
                    trial, run.spec.sequence, run.spec.repeat));
  const RunId id = db_.last_insert_rowid();
  tx.commit();
  return id;
}

std::vector<RunRecord> SqliteStorage::list_runs(StudyId study, const RunFilter& filter) {
  std::vector<RunRecord> runs;
  visit_runs(study, filter, [&](RunRecord&& run) { runs.push_back(std::move(run)); });
  return runs;
}

void SqliteStorage::visit_runs(StudyId study, const RunFilter& filter,
                               const std::function<void(RunRecord&&)>& visit) {
  std::lock_guard lock(mutex_);
  // A filter not asked for is "?N IS NULL" (true), not "(?N IS NULL OR ...)": an OR keeps
  // SQLite from the index of the filter that is asked for (a trial's runs: runs_by_trial).
  // A step's runs are found from its trials (trials_by_step, then runs_by_trial; CROSS JOIN
  // fixes that order): without statistics SQLite otherwise went through every run of the study
  // and looked up its trial, 1.2 s for the baseline's 12 runs of a study of a million.
  const std::string from =
      filter.step ? " FROM trials t CROSS JOIN runs r ON r.trial_id = t.id "
                    "WHERE t.study_id=?1 AND r.study_id=?1 "
                  : " FROM runs r JOIN trials t ON t.id = r.trial_id WHERE r.study_id=?1 ";
  Statement select(db_, std::string("SELECT ") + kRunColumns + from +
                            (filter.trial ? "AND r.trial_id=?2 " : "AND ?2 IS NULL ") +
                            (filter.step ? "AND t.step=?3 " : "AND ?3 IS NULL ") +
                            (filter.state ? "AND r.state=?4 " : "AND ?4 IS NULL ") +
                            "ORDER BY r.id");
  select.bind(1, study).bind(2, filter.trial).bind(3, filter.step);
  if (filter.state)
    select.bind(4, to_string(*filter.state));
  else
    select.bind_null(4);
  while (select.step()) visit(read_run(select));
}

WorkerInfo SqliteStorage::register_worker(StudyId study) {
  std::lock_guard lock(mutex_);
  WorkerInfo info;
  info.host = this_host_name();
  info.pid = static_cast<std::int64_t>(getpid());
  info.job_id = this_batch_job_id();
  info.started_at = info.heartbeat_at = now_unix();
  WriteTransaction tx(db_);
  Statement insert(db_,
                   "INSERT INTO workers(study_id, host, pid, process_start, started_at, "
                   "heartbeat_at, job_id) VALUES(?,?,?,?,?,?,?)");
  insert.bind(1, study)
      .bind(2, info.host)
      .bind(3, info.pid)
      .bind(4, process_start_token(info.pid))
      .bind(5, info.started_at)
      .bind(6, info.heartbeat_at)
      .bind(7, info.job_id)
      .run();
  info.id = db_.last_insert_rowid();
  tx.commit();
  return info;
}

void SqliteStorage::heartbeat(WorkerId worker) {
  std::lock_guard lock(mutex_);
  WriteTransaction tx(db_);
  Statement update(db_, "UPDATE workers SET heartbeat_at=?, stopped_at=NULL WHERE id=?");
  update.bind(1, now_unix()).bind(2, worker).run();
  tx.commit();
}

void SqliteStorage::unregister_worker(WorkerId worker) {
  std::lock_guard lock(mutex_);
  WriteTransaction tx(db_);
  Statement update(db_,
                   "UPDATE workers SET stopped_at=?1, heartbeat_at=?1 WHERE id=?2 AND stopped_at "
                   "IS NULL");
  update.bind(1, now_unix()).bind(2, worker).run();
  tx.commit();
}

void SqliteStorage::mark_worker_lost(WorkerId worker) {
  std::lock_guard lock(mutex_);
  WriteTransaction tx(db_);
  Statement update(db_, "UPDATE workers SET stopped_at=coalesce(stopped_at, ?) WHERE id=?");
  update.bind(1, now_unix()).bind(2, worker).run();
  tx.commit();
}

std::vector<RunRecord> SqliteStorage::claim_runs(StudyId study, WorkerId worker,
                                                 std::size_t max_runs,
                                                 std::optional<std::string> step) {
  std::lock_guard lock(mutex_);
  std::vector<RunRecord> claimed;
  if (max_runs == 0) return claimed;
  WriteTransaction tx(db_);
  // Inside BEGIN IMMEDIATE no other connection can write, so select-then-update is atomic.
  Statement pick(db_, step ? "SELECT r.id FROM runs r JOIN trials t ON t.id = r.trial_id "
                             "WHERE r.study_id=? AND r.state='queued' AND t.step=? "
                             "ORDER BY r.id LIMIT ?"
                           : "SELECT id FROM runs WHERE study_id=? AND state='queued' "
                             "ORDER BY id LIMIT ?");
  pick.bind(1, study);
  if (step) pick.bind(2, *step);
  pick.bind(step ? 3 : 2, static_cast<std::int64_t>(max_runs));
  std::vector<RunId> ids;
  while (pick.step()) ids.push_back(pick.int64(0));
  if (ids.empty()) return claimed;
  const double now = now_unix();
  Statement update(db_,
                   "UPDATE runs SET state='running', worker_id=?, attempts=attempts+1, "
                   "started_at=? WHERE id=? AND state='queued'");
  Statement select(db_, std::string("SELECT ") + kRunColumns + " FROM runs r WHERE r.id=?");
  for (const RunId id : ids) {
    update.reset();
    update.bind(1, worker).bind(2, now).bind(3, id).run();
    select.reset();
    select.bind(1, id);
    select.step();
    claimed.push_back(read_run(select));
  }
  tx.commit();
  return claimed;
}

bool SqliteStorage::store_result(RunId id, WorkerId worker, const RunResultRecord& result,
                                 RunState state) {
  WriteTransaction tx(db_);
  Statement update(db_,
                   "UPDATE runs SET state=?1, finished_at=?2, outcome=?3, cause=?4, exit_code=?5, "
                   "signal=?6, metrics=?7, wall_seconds=?8, cpu_seconds=?9, peak_rss_kb=?10, "
                   "workdir=?11, stdout_log=?12, stderr_log=?13, trajectory=?14, stderr_tail=?15 "
                   "WHERE id=?16 AND state='running' AND worker_id=?17");
  update.bind(1, to_string(state)).bind(2, state == RunState::finished ? now_unix() : 0.0);
  bind_result(update, 3, result);
  update.bind(16, id).bind(17, worker).run();
  const bool stored = db_.changes() == 1;
  tx.commit();
  return stored;
}

bool SqliteStorage::finish_run(RunId id, WorkerId worker, const RunResultRecord& result) {
  std::lock_guard lock(mutex_);
  return store_result(id, worker, result, RunState::finished);
}

bool SqliteStorage::interrupt_run(RunId id, WorkerId worker, const RunResultRecord& partial) {
  std::lock_guard lock(mutex_);
  RunResultRecord record = partial;
  record.outcome = target::Outcome::interrupted;
  return store_result(id, worker, record, RunState::interrupted);
}

std::int64_t SqliteStorage::requeue_stale_runs(StudyId study, std::chrono::seconds stale_after) {
  std::lock_guard lock(mutex_);
  WriteTransaction tx(db_);
  const std::string host = this_host_name();
  const double silent_since = now_unix() - static_cast<double>(stale_after.count());
  Statement holders(db_,
                    "SELECT DISTINCT w.id, w.host, w.pid, w.process_start, w.heartbeat_at, "
                    "w.stopped_at FROM runs r JOIN workers w ON w.id = r.worker_id "
                    "WHERE r.study_id=? AND r.state='running'");
  holders.bind(1, study);
  std::set<WorkerId> dead;
  while (holders.step()) {
    const RunHolder holder{holders.text(1), holders.int64(2), holders.text(3),
                           holders.real(4) < silent_since, !holders.is_null(5)};
    if (holder_is_dead(holder, host)) dead.insert(holders.int64(0));
  }
  std::int64_t requeued = 0;
  // Their runs go back, so they are no longer "working": stopped (lost) from now on.
  Statement mark_lost(db_, "UPDATE workers SET stopped_at=coalesce(stopped_at, ?) WHERE id=?");
  for (const WorkerId worker : dead) {
    mark_lost.reset();
    mark_lost.bind(1, now_unix()).bind(2, worker).run();
  }
  Statement requeue_running(db_,
                            "UPDATE runs SET state='queued', worker_id=NULL, outcome=NULL "
                            "WHERE study_id=? AND state='running' AND worker_id=?");
  for (const WorkerId worker : dead) {
    requeue_running.reset();
    requeue_running.bind(1, study).bind(2, worker).run();
    requeued += db_.changes();
  }
  Statement requeue_interrupted(db_,
                                "UPDATE runs SET state='queued', worker_id=NULL, outcome=NULL "
                                "WHERE study_id=? AND state='interrupted'");
  requeue_interrupted.bind(1, study).run();
  requeued += db_.changes();
  tx.commit();
  return requeued;
}

StudyCounts SqliteStorage::counts(StudyId study) {
  std::lock_guard lock(mutex_);
  StudyCounts counts;
  Statement trials(db_, "SELECT count(*) FROM trials WHERE study_id=?");
  trials.bind(1, study);
  trials.step();
  counts.trials = trials.int64(0);
  Statement by_state(db_, "SELECT state, count(*) FROM runs WHERE study_id=? GROUP BY state");
  by_state.bind(1, study);
  while (by_state.step())
    if (const auto state = parse_run_state(by_state.text(0)))
      counts.runs_by_state[*state] = by_state.int64(1);
  Statement by_outcome(db_,
                       "SELECT outcome, count(*) FROM runs WHERE study_id=? AND "
                       "state='finished' GROUP BY outcome");
  by_outcome.bind(1, study);
  while (by_outcome.step())
    if (const auto outcome = target::parse_outcome(by_outcome.text(0)))
      counts.finished_by_outcome[*outcome] = by_outcome.int64(1);
  return counts;
}

std::map<RunState, std::int64_t> SqliteStorage::unfinished_runs(StudyId study) {
  std::lock_guard lock(mutex_);
  // runs_by_state (study_id, state, id) finds the few unfinished rows directly.
  Statement select(db_,
                   "SELECT state, count(*) FROM runs WHERE study_id=? AND state IN "
                   "('queued', 'running', 'interrupted') GROUP BY state");
  select.bind(1, study);
  std::map<RunState, std::int64_t> out;
  while (select.step())
    if (const auto state = parse_run_state(select.text(0))) out[*state] = select.int64(1);
  return out;
}

}  // namespace slamtune::storage
