// The driver's batch writes and reads on PostgreSQL (Storage::add_trials and the rest): a batch
// of asks costs a handful of round trips instead of a handful per trial. With 100 workers the
// driver asks 100 trials at a time, and one round trip per trial and call was what held a study
// of quick runs below the workers' pace (bench/driver_loop).
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <map>
#include <pqxx/pqxx>
#include <set>

#include "storage/postgres_rows.hpp"
#include "storage/postgres_statements.hpp"
#include "storage/postgres_storage.hpp"
#include "storage/postgres_transact.hpp"

namespace slamtune::storage {

using namespace postgres_rows;
using postgres_statements::kNow;

namespace {

// Rows per statement: one round trip per chunk; a few hundred keeps a statement well below
// the server's limits on parameters and query size.
constexpr std::size_t kChunk = 500;

std::string id_array(std::span<const std::int64_t> ids) {
  std::string array = "{";
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i > 0) array += ',';
    array += std::to_string(ids[i]);
  }
  array += '}';
  return array;
}

}  // namespace

std::vector<TrialRecord> PostgresStorage::add_trials(StudyId study,
                                                     std::span<const TrialSpec> specs) {
  std::lock_guard lock(mutex_);
  if (specs.empty()) return {};
  // (step, key) of each spec, as add_trial keys it; a key asked twice in a batch is one trial.
  std::vector<std::pair<std::string, std::string>> keys;
  keys.reserve(specs.size());
  for (const auto& spec : specs)
    keys.emplace_back(spec.step, spec.key.empty() ? config_key(spec.config) : spec.key);
  return transact<pqxx::work>("adding trials", [&](pqxx::transaction_base& tx, bool) {
    // Numbers are max + 1, in the order given, for the trials not stored yet: two drivers
    // adding trials at once take turns on the study's lock.
    tx.exec_params("SELECT pg_advisory_xact_lock($1)", study);
    std::map<std::pair<std::string, std::string>, TrialRecord> stored;
    std::set<std::pair<std::string, std::string>> seen;
    for (std::size_t begin = 0; begin < specs.size(); begin += kChunk) {
      const std::size_t end = std::min(specs.size(), begin + kChunk);
      std::string values;
      for (std::size_t i = begin; i < end; ++i) {
        if (!seen.insert(keys[i]).second) continue;
        values += fmt::format("{}({}, {}, {}, {}, {})", values.empty() ? "" : ",", i,
                              quoted(tx, keys[i].first), quoted(tx, keys[i].second),
                              quoted(tx, to_json(specs[i].config).dump()),
                              quoted(tx, specs[i].attributes.dump()));
      }
      if (values.empty()) continue;
      const std::string input =
          fmt::format("(VALUES {}) AS input(ord, step, key, config, attributes)", values);
      tx.exec(fmt::format(
          "INSERT INTO trials(study_id, number, step, key, config, state, attributes, created_at) "
          "SELECT {0}, base.next + row_number() OVER (ORDER BY fresh.ord) - 1, fresh.step, "
          "fresh.key, fresh.config, 'pending', fresh.attributes, {1} FROM (SELECT * FROM {2} "
          "WHERE NOT EXISTS (SELECT 1 FROM trials t WHERE t.study_id={0} AND t.step=input.step "
          "AND t.key=input.key)) fresh, (SELECT coalesce(max(number) + 1, 0) AS next FROM "
          "trials WHERE study_id={0}) base ORDER BY fresh.ord",
          study, kNow, input));
      for (const auto& row : tx.exec(fmt::format(
               "SELECT {} FROM trials WHERE id IN (SELECT t.id FROM trials t JOIN {} ON "
               "t.study_id={} AND t.step=input.step AND t.key=input.key)",
               kTrialColumns, input, study))) {
        TrialRecord trial = read_trial(row);
        auto key = std::make_pair(trial.step, trial.key);
        stored.emplace(std::move(key), std::move(trial));
      }
    }
    std::vector<TrialRecord> trials;
    trials.reserve(specs.size());
    for (const auto& key : keys) trials.push_back(stored.at(key));
    return trials;
  });
}

void PostgresStorage::enqueue_runs_of_trials(std::span<const TrialRuns> batches) {
  std::lock_guard lock(mutex_);
  std::vector<std::pair<TrialId, const RunSpec*>> rows;
  for (const auto& batch : batches)
    for (const auto& spec : batch.runs) rows.emplace_back(batch.trial, &spec);
  if (rows.empty()) return;
  transact<pqxx::work>("queueing runs", [&](pqxx::transaction_base& tx, bool) {
    for (std::size_t begin = 0; begin < rows.size(); begin += kChunk) {
      const std::size_t end = std::min(rows.size(), begin + kChunk);
      std::string values;
      for (std::size_t i = begin; i < end; ++i) {
        const RunSpec& spec = *rows[i].second;
        values += fmt::format(
            "{}({}, {}::bigint, {}, {}, {}::bigint, {}::bigint, {}::bigint, {}, {}::bigint)",
            i == begin ? "" : ",", i, rows[i].first, quoted(tx, spec.sequence),
            quoted(tx, spec.sequence_path), spec.first_frame, spec.end_frame,
            std::bit_cast<std::int64_t>(spec.seed), literal(spec.fidelity), spec.repeat);
      }
      // The study comes from each trial, so a trial id that does not exist inserts nothing;
      // that is checked below.
      tx.exec(fmt::format(
          "INSERT INTO runs(study_id, trial_id, sequence, sequence_path, first_frame, end_frame, "
          "seed, fidelity, repeat, state, queued_at) SELECT t.study_id, input.trial, "
          "input.sequence, input.sequence_path, input.first_frame, input.end_frame, input.seed, "
          "input.fidelity, input.repeat, 'queued', {} FROM (VALUES {}) AS input(ord, trial, "
          "sequence, sequence_path, first_frame, end_frame, seed, fidelity, repeat) JOIN trials "
          "t ON t.id = input.trial ORDER BY input.ord ON CONFLICT DO NOTHING",
          kNow, values));
    }
    std::vector<std::int64_t> trial_ids;
    for (const auto& batch : batches) trial_ids.push_back(batch.trial);
    const auto found = tx.exec_params1("SELECT count(*) FROM trials WHERE id = ANY($1::bigint[])",
                                       id_array(trial_ids))[0]
                           .as<std::int64_t>();
    const std::set<std::int64_t> distinct(trial_ids.begin(), trial_ids.end());
    if (found != static_cast<std::int64_t>(distinct.size()))
      throw std::out_of_range("queueing runs: a trial of the batch does not exist");
    return 0;
  });
}

std::vector<RunRecord> PostgresStorage::runs_of_trials(StudyId study,
                                                       std::span<const TrialId> trials) {
  std::lock_guard lock(mutex_);
  if (trials.empty()) return {};
  const std::vector<std::int64_t> ids(trials.begin(), trials.end());
  return transact<pqxx::nontransaction>(
      "reading the runs of trials", [&](pqxx::transaction_base& tx, bool) {
        const auto rows =
            tx.exec_params(fmt::format("SELECT {} FROM runs r WHERE r.study_id=$1 AND r.trial_id = "
                                       "ANY($2::bigint[]) ORDER BY r.id",
                                       kRunColumns),
                           study, id_array(ids));
        std::vector<RunRecord> runs;
        runs.reserve(rows.size());
        for (const auto& row : rows) runs.push_back(read_run(row));
        return runs;
      });
}

void PostgresStorage::set_trial_states(std::span<const TrialStateChange> changes) {
  std::lock_guard lock(mutex_);
  if (changes.empty()) return;
  transact<pqxx::work>("updating trials", [&](pqxx::transaction_base& tx, bool) {
    for (std::size_t begin = 0; begin < changes.size(); begin += kChunk) {
      const std::size_t end = std::min(changes.size(), begin + kChunk);
      std::string values;
      for (std::size_t i = begin; i < end; ++i) {
        const auto& change = changes[i];
        values += fmt::format(
            "{}({}::bigint, {}, {}, {})", i == begin ? "" : ",", change.trial,
            quoted(tx, std::string(to_string(change.state))),
            change.objective ? literal(*change.objective) : std::string("NULL::double precision"),
            change.attributes ? quoted(tx, change.attributes->dump()) : std::string("NULL::text"));
      }
      tx.exec(
          fmt::format("UPDATE trials t SET state=input.state, objective=input.objective, "
                      "attributes=coalesce(input.attributes, t.attributes) FROM (VALUES {}) AS "
                      "input(id, state, objective, attributes) WHERE t.id = input.id",
                      values));
    }
    return 0;
  });
}

}  // namespace slamtune::storage
