#pragma once
// The SQLite backend of Storage: one database file per set of studies, in WAL mode (readers
// never block the writer), foreign keys on, a long busy timeout and only short BEGIN IMMEDIATE
// transactions, so several processes can work on one study file at once.

#include <memory>
#include <mutex>
#include <string>

#include "storage/sqlite_connection.hpp"
#include "storage/storage.hpp"

namespace slamtune::storage {

class SqliteStorage final : public Storage {
 public:
  // `path` is a file (created with its schema if absent) or ":memory:". Read-only: the file
  // must exist and hold a slamtune schema; nothing is created and every write throws.
  explicit SqliteStorage(const std::string& path,
                         sqlite::Access access = sqlite::Access::read_write);

  static constexpr int kSchemaVersion = 2;

  std::string url() const override { return "sqlite:" + path_; }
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
  std::map<RunState, std::int64_t> unfinished_runs(StudyId study) override;

  // --- reads for dashboards (sqlite_dashboard_reads.cpp)
  std::vector<StepSummary> step_summaries(StudyId study) override;
  std::vector<FailureCause> failure_causes(StudyId study, std::optional<std::string> step,
                                           std::int64_t limit) override;
  TrialPage trial_page(StudyId study, const TrialQuery& query) override;
  std::optional<TrialRecord> trial_by_number(StudyId study, std::int64_t number) override;
  std::vector<WorkerRow> list_workers(StudyId study, std::int64_t limit) override;
  std::string change_token(StudyId study) override;
  void visit_runs(StudyId study, const RunFilter& filter,
                  const std::function<void(RunRecord&&)>& visit) override;

 private:
  void create_or_check_schema();
  void check_schema_read_only();
  // " INDEXED BY name" when the file has the dashboard indexes, else "" (a file written before
  // them and opened read-only since: the reads are slower, never wrong).
  std::string indexed_by(const char* index) const;
  void find_dashboard_indexes();
  bool store_result(RunId id, WorkerId worker, const RunResultRecord& result, RunState state);

  std::string path_;
  sqlite::Access access_ = sqlite::Access::read_write;
  bool dashboard_indexes_ = false;
  std::mutex mutex_;  // one connection, shared by the threads of this process
  sqlite::Connection db_;
};

}  // namespace slamtune::storage
