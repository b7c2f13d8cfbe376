#include "storage/postgres_storage.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <future>
#include <iterator>
#include <map>
#include <pqxx/pqxx>
#include <random>
#include <set>
#include <thread>
#include <tuple>

#include "core/input_error.hpp"
#include "storage/postgres_connection_hint.hpp"
#include "storage/postgres_rows.hpp"
#include "storage/postgres_statements.hpp"
#include "storage/postgres_transact.hpp"
#include "storage/process_liveness.hpp"

namespace slamtune::storage {

using namespace postgres_rows;
using postgres_statements::kNow;

namespace {

// Version 2 of the schema (the same tables and meaning as SQLite's version 2, plus the claim
// token that makes a claim safe to repeat after a lost commit). The claim reads the queue
// through runs_queued, a partial index of queued runs by id: with the primary key instead, the
// planner walks every run already claimed, and a claim slows down as the study grows.
constexpr const char* kSchema = R"sql(
CREATE TABLE slamtune_schema(version INTEGER NOT NULL);
CREATE TABLE studies(
  id BIGSERIAL PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  attributes TEXT NOT NULL,
  created_at DOUBLE PRECISION NOT NULL);
CREATE TABLE study_values(
  study_id BIGINT NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  key TEXT NOT NULL,
  value TEXT NOT NULL,
  PRIMARY KEY(study_id, key));
CREATE TABLE trials(
  id BIGSERIAL PRIMARY KEY,
  study_id BIGINT NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  number BIGINT NOT NULL,
  step TEXT NOT NULL,
  key TEXT NOT NULL,
  config TEXT NOT NULL,
  state TEXT NOT NULL,
  objective DOUBLE PRECISION,
  attributes TEXT NOT NULL,
  created_at DOUBLE PRECISION NOT NULL,
  UNIQUE(study_id, step, key),
  UNIQUE(study_id, number));
CREATE TABLE workers(
  id BIGSERIAL PRIMARY KEY,
  study_id BIGINT NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  host TEXT NOT NULL,
  pid BIGINT NOT NULL,
  process_start TEXT NOT NULL,
  job_id TEXT NOT NULL DEFAULT '',
  started_at DOUBLE PRECISION NOT NULL,
  heartbeat_at DOUBLE PRECISION NOT NULL,
  stopped_at DOUBLE PRECISION);
CREATE TABLE runs(
  id BIGSERIAL PRIMARY KEY,
  study_id BIGINT NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  trial_id BIGINT NOT NULL REFERENCES trials(id) ON DELETE CASCADE,
  sequence TEXT NOT NULL,
  sequence_path TEXT NOT NULL,
  first_frame BIGINT NOT NULL,
  end_frame BIGINT NOT NULL,
  seed BIGINT NOT NULL,
  fidelity DOUBLE PRECISION NOT NULL,
  repeat BIGINT NOT NULL,
  state TEXT NOT NULL,
  attempts BIGINT NOT NULL DEFAULT 0,
  worker_id BIGINT REFERENCES workers(id),
  claim_token TEXT,
  queued_at DOUBLE PRECISION NOT NULL,
  started_at DOUBLE PRECISION NOT NULL DEFAULT 0,
  finished_at DOUBLE PRECISION NOT NULL DEFAULT 0,
  outcome TEXT,
  cause TEXT,
  exit_code INTEGER,
  signal INTEGER,
  metrics TEXT,
  wall_seconds DOUBLE PRECISION,
  cpu_seconds DOUBLE PRECISION,
  peak_rss_kb BIGINT,
  workdir TEXT,
  stdout_log TEXT,
  stderr_log TEXT,
  trajectory TEXT,
  stderr_tail TEXT,
  UNIQUE(trial_id, sequence, first_frame, end_frame, fidelity, repeat));
CREATE INDEX runs_queued ON runs(id) WHERE state = 'queued';  -- replaced by version 4
CREATE INDEX runs_by_state ON runs(study_id, state);
CREATE INDEX runs_by_trial ON runs(trial_id);
CREATE INDEX runs_by_worker ON runs(worker_id, state);
CREATE INDEX workers_by_study ON workers(study_id);
)sql";

// What each later version changes, in order. A new database is created at version 2 (kSchema)
// and then takes every migration, an older one those above its version: the current schema is
// made one way only. Each runs in the schema check's transaction, under its lock.
struct Migration {
  int to_version;
  const char* sql;
};
constexpr Migration kMigrations[] = {
    // Each run's step, copied from its trial by a trigger when the run is inserted (whatever
    // inserts it), so that the step summary of `study status` counts a study's runs without
    // joining a million runs with their trials. A trial's step never changes.
    {3, R"sql(
ALTER TABLE runs ADD COLUMN step TEXT;
UPDATE runs r SET step = t.step FROM trials t WHERE t.id = r.trial_id;
ALTER TABLE runs ALTER COLUMN step SET NOT NULL;
CREATE FUNCTION slamtune_run_step() RETURNS trigger LANGUAGE plpgsql AS $$
BEGIN
  SELECT t.step INTO NEW.step FROM trials t WHERE t.id = NEW.trial_id;
  RETURN NEW;
END $$;
CREATE TRIGGER runs_step BEFORE INSERT ON runs FOR EACH ROW EXECUTE FUNCTION slamtune_run_step();
)sql"},
    // The queue index by study and by (id + 0), an order that no other index gives, so that
    // the claim's plan cannot depend on how stale the table's statistics are. With runs_queued
    // on id alone, a claim planned from statistics taken while most runs were queued walks the
    // primary key from its first run, through every run already finished (PostgreSQL assumes
    // the queued runs are spread over all ids, when they all sit at the end); one planned
    // while the table looked empty took the queued runs by runs_by_state and sorted them all.
    // Either plan costs a claim milliseconds to a third of a second once a study has 100,000
    // runs, and a cached plan stays until the next ANALYZE.
    {4, R"sql(
DROP INDEX runs_queued;
CREATE INDEX runs_queued ON runs(study_id, (id + 0)) WHERE state = 'queued';
)sql"},
    // runs_by_state leaves the queued runs to runs_queued. Before any ANALYZE of a study that
    // queued 100,000 runs faster than autovacuum looks, the planner guesses one queued run (the
    // default selectivities of study and state, multiplied) and finds a sort of it as cheap as
    // the queue index: each claim then sorted the whole queue, spilling it to disk, 40 claims
    // a second for the first minute (storage_throughput). Without queued runs in
    // runs_by_state, the only other way to the queue is a scan of the whole table, whose size
    // the planner reads from the file, not from the statistics.
    {5, R"sql(
DROP INDEX runs_by_state;
CREATE INDEX runs_by_state ON runs(study_id, state) WHERE state <> 'queued';
)sql"},
};
static_assert(std::size(kMigrations) > 0 &&
              std::end(kMigrations)[-1].to_version == PostgresStorage::kSchemaVersion);

// Takes a schema of `from_version` (2 or later) to the current one, in `tx`.
void migrate(pqxx::transaction_base& tx, int from_version) {
  for (const auto& migration : kMigrations)
    if (migration.to_version > from_version) tx.exec(migration.sql);
  tx.exec_params("INSERT INTO slamtune_schema(version) VALUES($1)",
                 PostgresStorage::kSchemaVersion);
}

// Any constant: the lock that serialises schema creation between processes starting at once.
constexpr std::int64_t kSchemaLock = 0x51a3700e;

std::string claim_token() {
  thread_local std::mt19937_64 random{std::random_device{}() ^
                                      (static_cast<std::uint64_t>(getpid()) << 32)};
  return fmt::format("{:016x}{:016x}", random(), random());
}

// The URL without its password, for logs and messages.
std::string redact(const std::string& url) {
  const auto scheme = url.find("://");
  const auto at = url.find('@');
  if (scheme == std::string::npos || at == std::string::npos || at < scheme) return url;
  const auto colon = url.find(':', scheme + 3);
  if (colon == std::string::npos || colon > at) return url;
  return url.substr(0, colon) + ":***" + url.substr(at);
}

}  // namespace

PostgresStorage::PostgresStorage(const std::string& url, PostgresOptions options)
    : conninfo_(url), url_(redact(url)), options_(options) {
  try {
    connection_ = std::make_unique<PostgresConnection>(conninfo_);
    use_asynchronous_commits();
  } catch (const std::exception& e) {
    // libpq's message spans lines ("...failed: Connection refused\n\tIs the server running...").
    std::string why;
    for (const char c : std::string(e.what())) {
      if (c == '\n' || c == '\t') {
        if (!why.empty() && why.back() != ' ') why += ' ';
      } else {
        why += c;
      }
    }
    while (!why.empty() && why.back() == ' ') why.pop_back();
    throw InputError(url_, 0, fmt::format("cannot connect: {}; {}", why, connection_hint(why)));
  }
  create_or_check_schema();
}

PostgresStorage::~PostgresStorage() = default;

void PostgresStorage::connect() {
  connection_.reset();
  connection_ = std::make_unique<PostgresConnection>(conninfo_);
  use_asynchronous_commits();
  ++reconnects_;
}

// Only results must survive a server crash the moment they are stored; finish_run() asks for
// that itself (kFinish in postgres_statements.cpp, in the same round trip). Everything else commits
// without waiting for the disk: PostgreSQL then loses at most the last fraction of a second of such
// commits, always a suffix of the history, never a hole. A lost claim puts its run back in the
// queue (the worker's finish is then refused and someone runs it again); lost trials, queued runs
// and step state are re-created by the driver's --resume, which replays the same asks. Without this
// each of the driver's writes waited for an fsync (3 ms here), and the driver, not the workers, set
// the pace of a study.
void PostgresStorage::use_asynchronous_commits() {
  pqxx::nontransaction tx(connection_->connection);
  tx.exec("SET synchronous_commit TO OFF");
  if (options_.read_only) tx.exec("SET default_transaction_read_only TO ON");
}

void PostgresStorage::create_or_check_schema() {
  transact<pqxx::work>("checking the schema", [&](pqxx::transaction_base& tx, bool) {
    // Processes starting at once on an empty database: one creates, the others wait and see it.
    // (An advisory lock is no write: a read-only session may take it.)
    tx.exec_params("SELECT pg_advisory_xact_lock($1)", kSchemaLock);
    const auto found = tx.exec("SELECT to_regclass('slamtune_schema') IS NOT NULL");
    if (!found[0][0].as<bool>()) {
      if (options_.read_only)
        throw InputError(url_, 0,
                         "holds no slamtune studies (no schema); give the database that "
                         "'slamtune study run' writes to");
      const auto tables =
          tx.exec("SELECT count(*) FROM pg_tables WHERE schemaname = current_schema()");
      if (tables[0][0].as<std::int64_t>() != 0) {
        throw InputError(url_, 0,
                         "is a PostgreSQL database with tables of its own, not a slamtune "
                         "one; create an empty database for slamtune (createdb slamtune)");
      }
      tx.exec(kSchema);
      migrate(tx, 2);
      return 0;
    }
    const auto version = tx.exec("SELECT max(version) FROM slamtune_schema");
    const auto value = version[0][0].is_null() ? 0 : version[0][0].as<int>();
    if (value > kSchemaVersion) {
      throw InputError(url_, 0,
                       fmt::format("was written with schema version {}, newer than this "
                                   "slamtune reads ({}); use a newer slamtune",
                                   value, kSchemaVersion));
    }
    if (value < 2) {
      throw InputError(url_, 0,
                       fmt::format("has schema version {}, which this slamtune does not "
                                   "migrate (it starts PostgreSQL storage at version 2)",
                                   value));
    }
    if (value < kSchemaVersion) {
      if (options_.read_only)
        throw InputError(url_, 0,
                         fmt::format("has schema version {} from an older slamtune, and a "
                                     "read-only reader does not upgrade it to version {}; run "
                                     "'slamtune study status' on it once (that upgrades it)",
                                     value, kSchemaVersion));
      migrate(tx, value);
    }
    return 0;
  });
}

StudyInfo PostgresStorage::open_study(const std::string& name, const nlohmann::json& attributes) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::work>("opening a study", [&](pqxx::transaction_base& tx, bool) {
    tx.exec_params(std::string("INSERT INTO studies(name, attributes, created_at) VALUES($1,$2,") +
                       kNow + ") ON CONFLICT(name) DO NOTHING",
                   name, attributes.dump());
    return read_study(tx.exec_params1(
        "SELECT id, name, attributes, created_at FROM studies WHERE name=$1", name));
  });
}

std::optional<StudyInfo> PostgresStorage::find_study(const std::string& name) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::work>(
      "reading a study", [&](pqxx::transaction_base& tx, bool) -> std::optional<StudyInfo> {
        const auto rows = tx.exec_params(
            "SELECT id, name, attributes, created_at FROM studies WHERE name=$1", name);
        if (rows.empty()) return std::nullopt;
        return read_study(rows[0]);
      });
}

std::vector<StudyInfo> PostgresStorage::list_studies() {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>("listing studies", [&](pqxx::transaction_base& tx, bool) {
    std::vector<StudyInfo> studies;
    for (const auto& row : tx.exec("SELECT id, name, attributes, created_at FROM studies "
                                   "ORDER BY id"))
      studies.push_back(read_study(row));
    return studies;
  });
}

void PostgresStorage::set_study_value(StudyId study, const std::string& key,
                                      const nlohmann::json& value) {
  std::lock_guard lock(mutex_);
  transact<pqxx::nontransaction>("storing a study value", [&](pqxx::transaction_base& tx, bool) {
    tx.exec_params(
        "INSERT INTO study_values(study_id, key, value) VALUES($1,$2,$3) "
        "ON CONFLICT(study_id, key) DO UPDATE SET value=excluded.value",
        study, key, value.dump());
    return 0;
  });
}

std::optional<nlohmann::json> PostgresStorage::study_value(StudyId study, const std::string& key) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>(
      "reading a study value", [&](pqxx::transaction_base& tx, bool) {
        const auto rows = tx.exec_params(
            "SELECT value FROM study_values WHERE study_id=$1 AND key=$2", study, key);
        std::optional<nlohmann::json> value;
        if (!rows.empty()) value = nlohmann::json::parse(text(rows[0][0]));
        return value;
      });
}

std::map<std::string, nlohmann::json> PostgresStorage::study_values(StudyId study) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>(
      "reading study values", [&](pqxx::transaction_base& tx, bool) {
        std::map<std::string, nlohmann::json> values;
        for (const auto& row : tx.exec_params(
                 "SELECT key, value FROM study_values WHERE study_id=$1 ORDER BY key", study))
          values[text(row[0])] = nlohmann::json::parse(text(row[1]));
        return values;
      });
}

TrialRecord PostgresStorage::add_trial(StudyId study, const TrialSpec& spec) {
  std::lock_guard lock(mutex_);
  const std::string key = spec.key.empty() ? config_key(spec.config) : spec.key;
  return transact<pqxx::work>("adding a trial", [&](pqxx::transaction_base& tx, bool) {
    // Numbers are max + 1: two drivers adding trials at once take turns on the study's lock.
    tx.exec_params("SELECT pg_advisory_xact_lock($1)", study);
    tx.exec_params(
        std::string("INSERT INTO trials(study_id, number, step, key, config, state, attributes, "
                    "created_at) SELECT $1, coalesce(max(number) + 1, 0), $2, $3, $4, $5, $6, ") +
            kNow + " FROM trials WHERE study_id=$1 ON CONFLICT(study_id, step, key) DO NOTHING",
        study, spec.step, key, to_json(spec.config).dump(),
        std::string(to_string(TrialState::pending)), spec.attributes.dump());
    return read_trial(tx.exec_params1(std::string("SELECT ") + kTrialColumns +
                                          " FROM trials WHERE study_id=$1 AND step=$2 AND key=$3",
                                      study, spec.step, key));
  });
}

TrialRecord PostgresStorage::trial(TrialId id) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>("reading a trial", [&](pqxx::transaction_base& tx, bool) {
    const auto rows = tx.exec_prepared(postgres_statements::kTrialById, id);
    if (rows.empty()) throw std::out_of_range("no trial " + std::to_string(id));
    return read_trial(rows[0]);
  });
}

std::vector<TrialRecord> PostgresStorage::list_trials(StudyId study,
                                                      std::optional<std::string> step) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>("listing trials", [&](pqxx::transaction_base& tx, bool) {
    std::vector<TrialRecord> trials;
    const auto rows =
        step ? tx.exec_params(std::string("SELECT ") + kTrialColumns +
                                  " FROM trials WHERE study_id=$1 AND step=$2 ORDER BY number",
                              study, *step)
             : tx.exec_params(std::string("SELECT ") + kTrialColumns +
                                  " FROM trials WHERE study_id=$1 ORDER BY number",
                              study);
    trials.reserve(rows.size());
    for (const auto& row : rows) trials.push_back(read_trial(row));
    return trials;
  });
}

std::int64_t PostgresStorage::trials_upper_bound(StudyId study) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>("bounding trials", [&](pqxx::transaction_base& tx, bool) {
    return tx
        .exec_params1(
            "SELECT coalesce(max(number) - min(number) + 1, 0) FROM trials WHERE "
            "study_id=$1",
            study)[0]
        .as<std::int64_t>();
  });
}

std::optional<NumberRange> PostgresStorage::step_numbers(StudyId study, const std::string& step) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>(
      "reading a step's trial numbers",
      [&](pqxx::transaction_base& tx, bool) -> std::optional<NumberRange> {
        const auto ends = tx.exec_params(
            "SELECT min(number), max(number) FROM trials WHERE study_id=$1 AND step=$2", study,
            step);
        if (ends[0][0].is_null()) return std::nullopt;
        return NumberRange{ends[0][0].as<std::int64_t>(), ends[0][1].as<std::int64_t>()};
      });
}

void PostgresStorage::visit_stored_trial_range(
    StudyId study, const std::string& step, NumberRange numbers,
    const std::function<void(const StoredTrial&)>& visit) {
  std::lock_guard lock(mutex_);
  // Pages of 50,000 by number (the unique index on study and number): memory stays at two pages
  // whatever the step's size, and each page is one round trip. The next page is fetched on a
  // second thread while this one visits the current page: the server's work and the visitor's
  // overlap. (Only the fetching thread uses the connection; `visit` must not use the storage.)
  const std::int64_t page = std::max<std::int64_t>(options_.trial_page_rows, 1);
  const auto fetch = [&](std::int64_t after) {
    return transact<pqxx::nontransaction>("listing trials", [&](pqxx::transaction_base& tx, bool) {
      return tx.exec_params(
          "SELECT id, number, key, config, state, objective, attributes FROM trials "
          "WHERE study_id=$1 AND step=$2 AND number > $3 AND number <= $5 ORDER BY number "
          "LIMIT $4",
          study, step, after, page, numbers.last);
    });
  };
  // Numbers are at least 0, so "after -1" starts a full range at its first trial.
  pqxx::result rows = fetch(std::max<std::int64_t>(numbers.first, 0) - 1);
  for (;;) {
    const bool more = static_cast<std::int64_t>(rows.size()) == page;
    std::future<pqxx::result> next;
    if (more)
      next = std::async(std::launch::async, fetch, rows[rows.size() - 1][1].as<std::int64_t>());
    for (const auto& r : rows) {
      StoredTrial row;
      row.id = r[0].as<std::int64_t>();
      row.number = r[1].as<std::int64_t>();
      row.key = {r[2].c_str(), r[2].size()};
      row.config = {r[3].c_str(), r[3].size()};
      row.state = parse_trial_state({r[4].c_str(), r[4].size()}).value_or(TrialState::pending);
      if (!r[5].is_null()) row.objective = postgres_rows::number(r[5]);
      row.attributes = {r[6].c_str(), r[6].size()};
      visit(row);
    }
    if (!more) break;
    rows = next.get();
  }
}

std::vector<RunId> PostgresStorage::enqueue_runs(TrialId trial, std::span<const RunSpec> runs) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::work>("queueing runs", [&](pqxx::transaction_base& tx, bool) {
    const auto owner = tx.exec_params("SELECT study_id FROM trials WHERE id=$1", trial);
    if (owner.empty()) throw std::out_of_range("no trial " + std::to_string(trial));
    const StudyId study = owner[0][0].as<std::int64_t>();
    std::vector<RunId> ids(runs.size(), 0);
    // A few hundred rows per statement: one round trip per chunk, not per run. The same
    // literals serve the insert and the lookup, so a fidelity compares equal to itself.
    constexpr std::size_t kChunk = 500;
    for (std::size_t begin = 0; begin < runs.size(); begin += kChunk) {
      const std::size_t end = std::min(runs.size(), begin + kChunk);
      std::string values;
      for (std::size_t i = begin; i < end; ++i) {
        const RunSpec& spec = runs[i];
        values += fmt::format("{}({}, {}, {}, {}::bigint, {}::bigint, {}::bigint, {}, {}::bigint)",
                              i == begin ? "" : ",", i, quoted(tx, spec.sequence),
                              quoted(tx, spec.sequence_path), spec.first_frame, spec.end_frame,
                              std::bit_cast<std::int64_t>(spec.seed), literal(spec.fidelity),
                              spec.repeat);
      }
      const std::string input =
          "(VALUES " + values +
          ") AS input(ord, sequence, sequence_path, first_frame, end_frame, seed, fidelity, "
          "repeat)";
      tx.exec(fmt::format(
          "INSERT INTO runs(study_id, trial_id, sequence, sequence_path, first_frame, end_frame, "
          "seed, fidelity, repeat, state, queued_at) SELECT {}, {}, sequence, sequence_path, "
          "first_frame, end_frame, seed, fidelity, repeat, 'queued', {} FROM {} ORDER BY ord "
          "ON CONFLICT DO NOTHING",
          study, trial, kNow, input));
      for (const auto& row :
           tx.exec(fmt::format("SELECT input.ord, r.id FROM {} JOIN runs r ON r.trial_id={} AND "
                               "r.sequence=input.sequence AND r.first_frame=input.first_frame AND "
                               "r.end_frame=input.end_frame AND r.fidelity=input.fidelity AND "
                               "r.repeat=input.repeat",
                               input, trial)))
        ids[row[0].as<std::size_t>()] = row[1].as<std::int64_t>();
    }
    if (std::find(ids.begin(), ids.end(), 0) != ids.end())
      throw std::runtime_error("run vanished after insert");
    return ids;
  });
}

RunRecord PostgresStorage::run(RunId id) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>("reading a run", [&](pqxx::transaction_base& tx, bool) {
    const auto rows =
        tx.exec_params(std::string("SELECT ") + kRunColumns + " FROM runs r WHERE r.id=$1", id);
    if (rows.empty()) throw std::out_of_range("no run " + std::to_string(id));
    return read_run(rows[0]);
  });
}

RunId PostgresStorage::import_run(TrialId trial, const RunRecord& run) {
  std::lock_guard lock(mutex_);
  const bool finished = run.state == RunState::finished && run.result.has_value();
  const RunResultRecord empty;
  const RunResultRecord& r = finished ? *run.result : empty;
  const auto opt_text = [&](const std::string& value) {
    return finished ? std::optional<std::string>(value) : std::nullopt;
  };
  return transact<pqxx::work>("importing a run", [&](pqxx::transaction_base& tx, bool retrying) {
    tx.exec("SET LOCAL synchronous_commit TO ON");
    const auto owner = tx.exec_params("SELECT study_id FROM trials WHERE id=$1", trial);
    if (owner.empty()) throw std::out_of_range("no trial " + std::to_string(trial));
    const auto rows = tx.exec_params(
        "INSERT INTO runs(study_id, trial_id, sequence, sequence_path, first_frame, end_frame, "
        "seed, fidelity, repeat, state, attempts, queued_at, started_at, finished_at, outcome, "
        "cause, exit_code, signal, metrics, wall_seconds, cpu_seconds, peak_rss_kb, workdir, "
        "stdout_log, stderr_log, trajectory, stderr_tail) VALUES($1,$2,$3,$4,$5,$6,$7,$8,$9,$10,"
        "$11,$12,$13,$14,$15,$16,$17,$18,$19,$20,$21,$22,$23,$24,$25,$26,$27) "
        "ON CONFLICT DO NOTHING RETURNING id",
        owner[0][0].as<std::int64_t>(), trial, run.spec.sequence, run.spec.sequence_path,
        run.spec.first_frame, run.spec.end_frame, std::bit_cast<std::int64_t>(run.spec.seed),
        run.spec.fidelity, run.spec.repeat,
        std::string(to_string(finished ? RunState::finished : RunState::queued)), run.attempts,
        run.queued_at, finished ? run.started_at : 0.0, finished ? run.finished_at : 0.0,
        opt_text(std::string(target::to_string(r.outcome))), opt_text(r.cause),
        finished ? r.exit_code : std::nullopt, finished ? r.signal : std::nullopt,
        opt_text(r.metrics.dump()), finished ? std::optional<double>(r.wall_seconds) : std::nullopt,
        finished ? std::optional<double>(r.cpu_seconds) : std::nullopt,
        finished ? std::optional<std::int64_t>(r.peak_rss_kb) : std::nullopt, opt_text(r.workdir),
        opt_text(r.stdout_log), opt_text(r.stderr_log), opt_text(r.trajectory),
        opt_text(r.stderr_tail));
    if (!rows.empty()) return rows[0][0].as<std::int64_t>();
    // After a lost commit the row may be our own; otherwise the trial already had it.
    const auto existing = tx.exec_params(
        fmt::format("SELECT id FROM runs WHERE trial_id=$1 AND sequence=$2 AND first_frame=$3 "
                    "AND end_frame=$4 AND fidelity={} AND repeat=$5",
                    literal(run.spec.fidelity)),
        trial, run.spec.sequence, run.spec.first_frame, run.spec.end_frame, run.spec.repeat);
    if (retrying && !existing.empty()) return existing[0][0].as<std::int64_t>();
    throw std::invalid_argument(
        fmt::format("trial {} already has the run of sequence '{}' "
                    "repeat {}",
                    trial, run.spec.sequence, run.spec.repeat));
  });
}

std::vector<RunRecord> PostgresStorage::list_runs(StudyId study, const RunFilter& filter) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>("listing runs", [&](pqxx::transaction_base& tx, bool) {
    const std::optional<std::string> state =
        filter.state ? std::optional<std::string>(std::string(to_string(*filter.state)))
                     : std::nullopt;
    const auto rows =
        tx.exec_params(fmt::format("SELECT {} FROM runs r WHERE {} ORDER BY r.id", kRunColumns,
                                   postgres_rows::run_filter_conditions(filter)),
                       study, filter.trial, filter.step, state);
    std::vector<RunRecord> out;
    out.reserve(rows.size());
    for (const auto& row : rows) out.push_back(read_run(row));
    return out;
  });
}

WorkerInfo PostgresStorage::register_worker(StudyId study) {
  std::lock_guard lock(mutex_);
  WorkerInfo info;
  info.host = this_host_name();
  info.pid = static_cast<std::int64_t>(getpid());
  info.job_id = this_batch_job_id();
  const std::string start = process_start_token(info.pid);
  // A lost commit here leaves at most a worker row that never holds a run.
  const auto row = transact<pqxx::work>("registering a worker", [&](pqxx::transaction_base& tx,
                                                                    bool) {
    return tx.exec_params1(
        fmt::format("INSERT INTO workers(study_id, host, pid, process_start, job_id, started_at, "
                    "heartbeat_at) VALUES($1,$2,$3,$4,$5,{0},{0}) RETURNING id, started_at",
                    kNow),
        study, info.host, info.pid, start, info.job_id);
  });
  info.id = row[0].as<std::int64_t>();
  info.started_at = info.heartbeat_at = postgres_rows::number(row[1]);
  return info;
}

void PostgresStorage::heartbeat(WorkerId worker) {
  std::lock_guard lock(mutex_);
  transact<pqxx::nontransaction>("sending a heartbeat", [&](pqxx::transaction_base& tx, bool) {
    tx.exec_prepared(postgres_statements::kHeartbeat, worker);
    return 0;
  });
}

void PostgresStorage::unregister_worker(WorkerId worker) {
  std::lock_guard lock(mutex_);
  transact<pqxx::nontransaction>("stopping a worker", [&](pqxx::transaction_base& tx, bool) {
    // One clock reading for both: a stop at the last heartbeat is what tells it from a loss.
    tx.exec_params(fmt::format("UPDATE workers SET stopped_at=t.now, heartbeat_at=t.now FROM "
                               "(SELECT {} AS now) t WHERE id=$1 AND stopped_at IS NULL",
                               kNow),
                   worker);
    return 0;
  });
}

void PostgresStorage::mark_worker_lost(WorkerId worker) {
  std::lock_guard lock(mutex_);
  transact<pqxx::nontransaction>("marking a worker lost", [&](pqxx::transaction_base& tx, bool) {
    tx.exec_params(
        std::string("UPDATE workers SET stopped_at=coalesce(stopped_at, ") + kNow + ") WHERE id=$1",
        worker);
    return 0;
  });
}

std::vector<WorkerRow> PostgresStorage::list_workers(StudyId study, std::int64_t limit) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>("listing workers", [&](pqxx::transaction_base& tx, bool) {
    std::vector<WorkerRow> workers;
    for (const auto& row : tx.exec_params(
             "SELECT w.id, w.host, w.pid, w.job_id, w.started_at, w.heartbeat_at, w.stopped_at, "
             "(SELECT count(*) FROM runs r WHERE r.worker_id = w.id AND r.state='running'), "
             "(SELECT count(*) FROM runs r WHERE r.worker_id = w.id AND r.state='finished') "
             "FROM workers w WHERE w.study_id=$1 ORDER BY w.id DESC LIMIT $2",
             study, limit)) {
      WorkerRow w;
      w.worker = WorkerInfo{row[0].as<std::int64_t>(),
                            text(row[1]),
                            row[2].as<std::int64_t>(),
                            text(row[3]),
                            real(row[4]),
                            real(row[5])};
      if (!row[6].is_null()) w.stopped_at = postgres_rows::number(row[6]);
      w.running = row[7].as<std::int64_t>();
      w.finished = row[8].as<std::int64_t>();
      workers.push_back(std::move(w));
    }
    return workers;
  });
}

// A claim looks for queued runs after the last run this process claimed, not from the start of
// the queue. The queue index keeps the entries of claimed runs until VACUUM, and a scan from
// the start steps over every one of them: a million-run study's claims slowed from 1,900 to
// 1,250 pairs/s within its first 100,000 claims, and the server spent 45 % of its time in that
// walk (_bt_killitems, heap_hot_search_buffer). Runs queued again behind the cursor (a dead
// worker's, an interrupted one) are found when the look ahead finds too few, and at least every
// options_.whole_queue_every.

std::vector<RunRecord> PostgresStorage::claim_runs(StudyId study, WorkerId worker,
                                                   std::size_t max_runs,
                                                   std::optional<std::string> step) {
  std::lock_guard lock(mutex_);
  if (max_runs == 0) return {};
  const std::string token = claim_token();
  const auto limit = static_cast<std::int64_t>(max_runs);
  const auto now = std::chrono::steady_clock::now();
  if (now - whole_queue_at_ >= options_.whole_queue_every) {
    claim_after_ = 0;
    whole_queue_at_ = now;
  }
  return transact<pqxx::nontransaction>(
      "claiming runs", [&](pqxx::transaction_base& tx, bool retrying) -> std::vector<RunRecord> {
        std::vector<RunRecord> claimed;
        const auto read = [&](const pqxx::result& rows) {
          for (const auto& row : rows) claimed.push_back(read_run(row));
          std::sort(claimed.begin(), claimed.end(),
                    [](const RunRecord& a, const RunRecord& b) { return a.id < b.id; });
          return claimed;
        };
        if (retrying) {
          // The previous attempt may have committed: those runs are ours, do not take more.
          const auto mine = tx.exec_prepared(postgres_statements::kClaimedWithToken, worker, token);
          if (!mine.empty()) return read(mine);
        }
        const auto claim_after = [&](RunId after, std::int64_t how_many) {
          return step ? tx.exec_prepared(postgres_statements::kClaimOfStep, study, worker, token,
                                         how_many, after, *step)
                      : tx.exec_prepared(postgres_statements::kClaim, study, worker, token,
                                         how_many, after);
        };
        read(claim_after(claim_after_, limit));
        // Too few ahead: the free slots are filled from the start of the queue.
        if (claimed.size() < max_runs && claim_after_ != 0)
          read(claim_after(0, limit - static_cast<std::int64_t>(claimed.size())));
        // Nothing queued at all: an idle worker's next polls look from the start, one
        // statement each.
        claim_after_ = claimed.empty() ? 0 : claimed.back().id;
        return claimed;
      });
}

bool PostgresStorage::store_result(RunId id, WorkerId worker, const RunResultRecord& result,
                                   RunState state) {
  const std::string state_name(to_string(state));
  // One UPDATE, committed on its own (the lookup after a lost connection only reads).
  return transact<pqxx::nontransaction>(
      "storing a result", [&](pqxx::transaction_base& tx, bool retrying) {
        const auto updated = tx.exec_prepared(
            state == RunState::finished ? postgres_statements::kFinish
                                        : postgres_statements::kInterrupt,
            state_name, std::string(target::to_string(result.outcome)), result.cause,
            result.exit_code, result.signal, result.metrics.dump(), result.wall_seconds,
            result.cpu_seconds, result.peak_rss_kb, result.workdir, result.stdout_log,
            result.stderr_log, result.trajectory, result.stderr_tail, id, worker);
        if (updated.affected_rows() == 1) return true;
        if (!retrying) return false;
        // The previous attempt may have committed: then the row is already ours and final.
        const auto row = tx.exec_params("SELECT state, worker_id FROM runs WHERE id=$1", id);
        return !row.empty() && text(row[0][0]) == state_name && !row[0][1].is_null() &&
               row[0][1].as<std::int64_t>() == worker;
      });
}

bool PostgresStorage::finish_run(RunId id, WorkerId worker, const RunResultRecord& result) {
  std::lock_guard lock(mutex_);
  return store_result(id, worker, result, RunState::finished);
}

bool PostgresStorage::interrupt_run(RunId id, WorkerId worker, const RunResultRecord& partial) {
  std::lock_guard lock(mutex_);
  RunResultRecord record = partial;
  record.outcome = target::Outcome::interrupted;
  return store_result(id, worker, record, RunState::interrupted);
}

std::int64_t PostgresStorage::requeue_stale_runs(StudyId study, std::chrono::seconds stale_after) {
  std::lock_guard lock(mutex_);
  const std::string host = this_host_name();
  return transact<pqxx::work>("re-queueing stale runs", [&](pqxx::transaction_base& tx, bool) {
    const auto holders = tx.exec_params(
        fmt::format("SELECT DISTINCT w.id, w.host, w.pid, w.process_start, "
                    "w.heartbeat_at < {} - $2, w.stopped_at IS NOT NULL FROM runs r JOIN "
                    "workers w ON w.id = r.worker_id WHERE r.study_id=$1 AND r.state='running'",
                    kNow),
        study, static_cast<double>(stale_after.count()));
    std::int64_t requeued = 0;
    for (const auto& row : holders) {
      const RunHolder holder{text(row[1]), row[2].as<std::int64_t>(), text(row[3]),
                             row[4].as<bool>(), row[5].as<bool>()};
      if (!holder_is_dead(holder, host)) continue;
      // Its runs go back, so it is no longer "working": stopped (lost) from now on.
      tx.exec_params(std::string("UPDATE workers SET stopped_at=coalesce(stopped_at, ") + kNow +
                         ") WHERE id=$1",
                     row[0].as<std::int64_t>());
      requeued += tx.exec_params(
                        "UPDATE runs SET state='queued', worker_id=NULL, outcome=NULL, "
                        "claim_token=NULL WHERE study_id=$1 AND state='running' AND worker_id=$2",
                        study, row[0].as<std::int64_t>())
                      .affected_rows();
    }
    requeued += tx.exec_params(
                      "UPDATE runs SET state='queued', worker_id=NULL, outcome=NULL, "
                      "claim_token=NULL WHERE study_id=$1 AND state='interrupted'",
                      study)
                    .affected_rows();
    return requeued;
  });
}

StudyCounts PostgresStorage::counts(StudyId study) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>("counting runs", [&](pqxx::transaction_base& tx, bool) {
    StudyCounts counts;
    counts.trials = tx.exec_params1("SELECT count(*) FROM trials WHERE study_id=$1", study)[0]
                        .as<std::int64_t>();
    for (const auto& row :
         tx.exec_params("SELECT state, count(*) FROM runs WHERE study_id=$1 GROUP BY state", study))
      if (const auto state = parse_run_state(text(row[0])))
        counts.runs_by_state[*state] = row[1].as<std::int64_t>();
    for (const auto& row : tx.exec_params(
             "SELECT outcome, count(*) FROM runs WHERE study_id=$1 AND state='finished' GROUP BY "
             "outcome",
             study))
      if (const auto outcome = target::parse_outcome(text(row[0])))
        counts.finished_by_outcome[*outcome] = row[1].as<std::int64_t>();
    return counts;
  });
}

std::map<RunState, std::int64_t> PostgresStorage::unfinished_runs(StudyId study) {
  std::lock_guard lock(mutex_);
  return transact<pqxx::nontransaction>(
      "counting unfinished runs", [&](pqxx::transaction_base& tx, bool) {
        std::map<RunState, std::int64_t> out;
        // One count per state, so each reads its own index: the queued runs are in
        // runs_queued only, the others in runs_by_state.
        const auto row = tx.exec_params1(
            "SELECT (SELECT count(*) FROM runs WHERE study_id=$1 AND state='queued'), "
            "(SELECT count(*) FROM runs WHERE study_id=$1 AND state='running'), "
            "(SELECT count(*) FROM runs WHERE study_id=$1 AND state='interrupted')",
            study);
        const RunState states[] = {RunState::queued, RunState::running, RunState::interrupted};
        for (int i = 0; i < 3; ++i)
          if (const auto n = row[i].as<std::int64_t>(); n > 0) out[states[i]] = n;
        return out;
      });
}

}  // namespace slamtune::storage
