#include "storage/storage.hpp"

#include <algorithm>
#include <filesystem>

#include "core/input_error.hpp"
#include "storage/postgres_storage.hpp"
#include "storage/sqlite_storage.hpp"

namespace slamtune::storage {
namespace {

constexpr std::pair<TrialState, std::string_view> kTrialStates[] = {
    {TrialState::pending, "pending"},
    {TrialState::running, "running"},
    {TrialState::complete, "complete"},
    {TrialState::failed, "failed"},
    {TrialState::pruned, "pruned"}};
constexpr std::pair<RunState, std::string_view> kRunStates[] = {
    {RunState::queued, "queued"},
    {RunState::running, "running"},
    {RunState::finished, "finished"},
    {RunState::interrupted, "interrupted"}};

constexpr std::pair<TrialSort, std::string_view> kTrialSorts[] = {
    {TrialSort::number, "number"},
    {TrialSort::objective, "objective"},
    {TrialSort::state, "state"},
    {TrialSort::finished_at, "finished_at"}};

template <class Enum, std::size_t N>
std::string_view name_of(const std::pair<Enum, std::string_view> (&table)[N], Enum value) {
  for (const auto& [item, name] : table)
    if (item == value) return name;
  return "unknown";
}

template <class Enum, std::size_t N>
std::optional<Enum> value_of(const std::pair<Enum, std::string_view> (&table)[N],
                             std::string_view word) {
  for (const auto& [item, name] : table)
    if (name == word) return item;
  return std::nullopt;
}

}  // namespace

std::string_view to_string(TrialState state) {
  return name_of(kTrialStates, state);
}
std::string_view to_string(RunState state) {
  return name_of(kRunStates, state);
}
std::optional<TrialState> parse_trial_state(std::string_view word) {
  return value_of(kTrialStates, word);
}
std::optional<RunState> parse_run_state(std::string_view word) {
  return value_of(kRunStates, word);
}

std::string_view to_string(TrialSort sort) {
  return name_of(kTrialSorts, sort);
}
std::optional<TrialSort> parse_trial_sort(std::string_view word) {
  return value_of(kTrialSorts, word);
}

std::optional<double> RunResultRecord::ate_rmse() const {
  if (outcome != target::Outcome::ok) return std::nullopt;
  const auto it = metrics.find("ate_rmse");
  if (it == metrics.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

nlohmann::json parse_json_column(const std::string& text) {
  if (text.empty()) return nlohmann::json::object();
  auto parsed = nlohmann::json::parse(text);
  return parsed.is_null() ? nlohmann::json::object() : parsed;
}

std::vector<TrialRecord> Storage::add_trials(StudyId study, std::span<const TrialSpec> specs) {
  std::vector<TrialRecord> trials;
  trials.reserve(specs.size());
  for (const auto& spec : specs) trials.push_back(add_trial(study, spec));
  return trials;
}

void Storage::enqueue_runs_of_trials(std::span<const TrialRuns> batches) {
  for (const auto& batch : batches) enqueue_runs(batch.trial, batch.runs);
}

std::vector<RunRecord> Storage::runs_of_trials(StudyId study, std::span<const TrialId> trials) {
  std::vector<RunRecord> runs;
  for (const TrialId trial : trials) {
    RunFilter filter;
    filter.trial = trial;
    for (auto& run : list_runs(study, filter)) runs.push_back(std::move(run));
  }
  std::sort(runs.begin(), runs.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.id < b.id; });
  return runs;
}

void Storage::set_trial_state(TrialId id, TrialState state, std::optional<double> objective) {
  const TrialStateChange change{id, state, objective, std::nullopt};
  set_trial_states({&change, 1});
}

std::optional<RunRecord> Storage::claim_run(StudyId study, WorkerId worker,
                                            std::optional<std::string> step) {
  auto claimed = claim_runs(study, worker, 1, std::move(step));
  if (claimed.empty()) return std::nullopt;
  return std::move(claimed.front());
}

std::int64_t StudyCounts::runs() const {
  std::int64_t total = 0;
  for (const auto& [state, count] : runs_by_state) total += count;
  return total;
}

std::unique_ptr<Storage> open_storage(std::string_view url) {
  constexpr std::string_view sqlite_scheme = "sqlite:";
  if (url.starts_with(sqlite_scheme)) {
    const std::string path(url.substr(sqlite_scheme.size()));
    if (path.empty())
      throw InputError("--storage", 0, "'sqlite:' needs a file path, e.g. sqlite:study.db");
    try {
      return std::make_unique<SqliteStorage>(path);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError(path, 0, std::string("cannot use as a study database: ") + e.what());
    }
  }
  if (url.starts_with("postgresql://") || url.starts_with("postgres://")) {
    return std::make_unique<PostgresStorage>(std::string(url));
  }
  if (url.starts_with("postgresql:") || url.starts_with("postgres:")) {
    throw InputError("--storage", 0,
                     "'" + std::string(url) +
                         "' is not a PostgreSQL URL; write postgresql://USER@HOST:PORT/DATABASE");
  }
  throw InputError("--storage", 0,
                   "unknown storage '" + std::string(url) +
                       "'; use sqlite:PATH or postgresql://USER@HOST:PORT/DATABASE");
}

std::unique_ptr<Storage> open_storage_read_only(std::string_view url) {
  constexpr std::string_view sqlite_scheme = "sqlite:";
  if (url.starts_with(sqlite_scheme)) {
    const std::string path(url.substr(sqlite_scheme.size()));
    if (path.empty() || path == ":memory:")
      throw InputError("--storage", 0, "'sqlite:' needs the path of an existing study file");
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      throw InputError(path, 0, "no such SQLite storage file (a read-only open creates nothing)");
    try {
      return std::make_unique<SqliteStorage>(path, sqlite::Access::read_only);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw InputError(path, 0, std::string("cannot read as a study database: ") + e.what());
    }
  }
  if (url.starts_with("postgresql://") || url.starts_with("postgres://")) {
    PostgresOptions options;
    options.read_only = true;
    return std::make_unique<PostgresStorage>(std::string(url), options);
  }
  // Every other scheme is refused with the same words as a writable open.
  return open_storage(url);
}

}  // namespace slamtune::storage
