#pragma once
// The PostgreSQL backend of Storage, for studies shared by many machines (a cluster's workers,
// a driver on the login node). Same guarantees as SQLite, by other means:
// - every call is one short transaction (READ COMMITTED), so no lock is held across a run;
// - claim_run() is one UPDATE of the oldest queued row (after this process's last claim, see
//   claim_runs) picked FOR UPDATE SKIP LOCKED: workers never wait on each other's claims and
//   no run is handed out twice;
// - a result is durable when finish_run() returns; other writes commit asynchronously (see
//   use_asynchronous_commits() for why that loses nothing);
// - a lost connection is retried with backoff (a server restart, a network blip). A statement
//   whose commit is in doubt is made safe to repeat: a claim carries a token, so a claim that
//   did commit is found again instead of claiming a second run, and a finish that did commit is
//   recognised as ours instead of being reported as refused.
// - trial numbers are handed out under a per-study advisory lock, so two drivers adding trials
//   at once do not collide.

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "storage/storage.hpp"

namespace slamtune::storage {

struct PostgresConnection;  // libpqxx's connection, kept out of this header

struct PostgresOptions {
  // How long a lost connection is retried before the call fails.
  std::chrono::milliseconds retry_for{120'000};
  // Dashboards: every transaction read-only (the server refuses writes), no schema created.
  bool read_only = false;
  // Trials per page of visit_stored_trials (tests make it small to cross pages).
  std::int64_t trial_page_rows = 50'000;
  // A claim looks after this process's last claim (see claim_runs), and at the whole queue, so
  // that runs queued again behind that point go first, at least this often. 0: every claim
  // takes the oldest queued runs.
  std::chrono::milliseconds whole_queue_every{10'000};
};

class PostgresStorage final : public Storage {
 public:
  // `url` is a libpq URI (postgresql://USER@HOST:PORT/DB). Connects, then creates the schema in
  // an empty database or checks the version of an existing one.
  explicit PostgresStorage(const std::string& url, PostgresOptions options = {});
  ~PostgresStorage() override;

  // Version 2 has the tables of SQLite's version 2; version 3 adds each run's step; versions 4
  // and 5 make the queue index the only one that finds queued runs in order, so that a claim's
  // plan does not depend on the statistics.
  static constexpr int kSchemaVersion = 5;

  std::string url() const override { return url_; }
  int schema_version() const override { return kSchemaVersion; }

  StudyInfo open_study(const std::string& name, const nlohmann::json& attributes) override;
  std::optional<StudyInfo> find_study(const std::string& name) override;
  std::vector<StudyInfo> list_studies() override;
  void set_study_value(StudyId study, const std::string& key, const nlohmann::json& value) override;
  std::optional<nlohmann::json> study_value(StudyId study, const std::string& key) override;
  std::map<std::string, nlohmann::json> study_values(StudyId study) override;

  TrialRecord add_trial(StudyId study, const TrialSpec& spec) override;
  TrialRecord trial(TrialId id) override;
  std::vector<TrialRecord> list_trials(StudyId study, std::optional<std::string> step) override;
  void visit_stored_trial_range(StudyId study, const std::string& step, NumberRange numbers,
                                const std::function<void(const StoredTrial&)>& visit) override;
  std::optional<NumberRange> step_numbers(StudyId study, const std::string& step) override;
  std::int64_t trials_upper_bound(StudyId study) override;
  std::vector<TrialRecord> add_trials(StudyId study, std::span<const TrialSpec> specs) override;
  void enqueue_runs_of_trials(std::span<const TrialRuns> batches) override;
  std::vector<RunRecord> runs_of_trials(StudyId study, std::span<const TrialId> trials) override;
  void set_trial_states(std::span<const TrialStateChange> changes) override;

  std::vector<RunId> enqueue_runs(TrialId trial, std::span<const RunSpec> runs) override;
  RunRecord run(RunId id) override;
  RunId import_run(TrialId trial, const RunRecord& run) override;
  std::vector<RunRecord> list_runs(StudyId study, const RunFilter& filter) override;

  WorkerInfo register_worker(StudyId study) override;
  void heartbeat(WorkerId worker) override;
  void unregister_worker(WorkerId worker) override;
  void mark_worker_lost(WorkerId worker) override;
  std::vector<RunRecord> claim_runs(StudyId study, WorkerId worker, std::size_t max_runs,
                                    std::optional<std::string> step) override;
  bool finish_run(RunId id, WorkerId worker, const RunResultRecord& result) override;
  bool interrupt_run(RunId id, WorkerId worker, const RunResultRecord& partial) override;
  std::int64_t requeue_stale_runs(StudyId study, std::chrono::seconds stale_after) override;

  StudyCounts counts(StudyId study) override;

  // Reads for dashboards (postgres_dashboard_reads.cpp).
  std::vector<StepSummary> step_summaries(StudyId study) override;
  std::vector<FailureCause> failure_causes(StudyId study, std::optional<std::string> step,
                                           std::int64_t limit) override;
  TrialPage trial_page(StudyId study, const TrialQuery& query) override;
  std::optional<TrialRecord> trial_by_number(StudyId study, std::int64_t number) override;
  std::vector<WorkerRow> list_workers(StudyId study, std::int64_t limit) override;
  std::string change_token(StudyId study) override;
  void visit_runs(StudyId study, const RunFilter& filter,
                  const std::function<void(RunRecord&&)>& visit) override;
  std::map<RunState, std::int64_t> unfinished_runs(StudyId study) override;

  // How many times a lost connection was re-established (for tests and `study status`).
  std::int64_t reconnects() const { return reconnects_; }

 private:
  // Runs `body(tx, retrying)` in one transaction and commits it, reconnecting and repeating
  // when the connection is lost. `retrying` is true on every attempt after the first, when the
  // previous one may have committed; bodies use it to find their own earlier effect.
  // Transaction: pqxx::work, or pqxx::nontransaction for one statement that commits alone.
  template <class Transaction, class Body>
  auto transact(const char* what, Body&& body);
  void connect();
  void use_asynchronous_commits();
  void create_or_check_schema();
  bool store_result(RunId id, WorkerId worker, const RunResultRecord& result, RunState state);

  std::string conninfo_;  // as given, password included
  std::string url_;       // as shown: the password replaced by ***
  PostgresOptions options_;
  std::mutex mutex_;  // one connection, shared by the threads of this process
  std::unique_ptr<PostgresConnection> connection_;
  std::int64_t reconnects_ = 0;
  // Where this process's next claim starts looking in the queue: after the last run it claimed,
  // and from the start for what that does not find or when options_.whole_queue_every has
  // passed.
  RunId claim_after_ = 0;
  std::chrono::steady_clock::time_point whole_queue_at_{};
};

}  // namespace slamtune::storage
