#include "storage/postgres_rows.hpp"

#include <charconv>
#include <string_view>

#include <fmt/format.h>

#include <bit>

namespace slamtune::storage::postgres_rows {

const char* const kRunColumns =
    "r.id, r.trial_id, r.study_id, r.sequence, r.sequence_path, r.first_frame, r.end_frame, "
    "r.seed, r.fidelity, r.repeat, r.state, r.attempts, r.worker_id, r.queued_at, r.started_at, "
    "r.finished_at, r.outcome, r.cause, r.exit_code, r.signal, r.metrics, r.wall_seconds, "
    "r.cpu_seconds, r.peak_rss_kb, r.workdir, r.stdout_log, r.stderr_log, r.trajectory, "
    "r.stderr_tail";

const char* const kTrialColumns =
    "id, study_id, number, step, key, config, state, objective, attributes";

std::string runs_of_step(std::string_view step_parameter) {
  // Through the trials' step index, then runs_by_trial: 0.5 ms for the baseline's 12 runs
  // among a million, where "r.step = $3" scans the study's runs (0.45 s). Callers write it
  // only when a step is asked for: "($3 IS NULL OR r.trial_id IN (...))" is planned as a
  // subquery run for every run of the study (1.4 s for the same 12 runs).
  return fmt::format("r.trial_id IN (SELECT t.id FROM trials t WHERE t.study_id=$1 AND t.step={})",
                     step_parameter);
}

std::string run_filter_conditions(const RunFilter& filter) {
  return fmt::format(
      "r.study_id=$1 AND ($2::bigint IS NULL OR r.trial_id=$2) AND {} AND ($4::text IS NULL OR "
      "r.state=$4)",
      filter.step ? runs_of_step("$3") : "$3::text IS NULL");
}

std::string text(const pqxx::field& f) {
  return f.is_null() ? std::string() : std::string(f.c_str());
}
std::optional<std::int64_t> optional_int(const pqxx::field& f) {
  if (f.is_null()) return std::nullopt;
  return f.as<std::int64_t>();
}
double number(const pqxx::field& f) {
  // std::from_chars, not pqxx's conversion through an istream: that was a tenth of the client's
  // time reading a step of a million trials (perf). PostgreSQL prints a double exactly, and
  // from_chars reads it back exactly, Infinity and NaN included.
  const std::string_view digits(f.c_str(), f.size());
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size()) return f.as<double>();
  return value;
}
double real(const pqxx::field& f) {
  return f.is_null() ? 0.0 : number(f);
}

RunRecord read_run(const pqxx::row& row) {
  RunRecord r;
  r.id = row[0].as<std::int64_t>();
  r.trial = row[1].as<std::int64_t>();
  r.study = row[2].as<std::int64_t>();
  r.spec.sequence = text(row[3]);
  r.spec.sequence_path = text(row[4]);
  r.spec.first_frame = row[5].as<std::int64_t>();
  r.spec.end_frame = row[6].as<std::int64_t>();
  r.spec.seed = std::bit_cast<std::uint64_t>(row[7].as<std::int64_t>());
  r.spec.fidelity = number(row[8]);
  r.spec.repeat = row[9].as<std::int64_t>();
  r.state = parse_run_state(text(row[10])).value_or(RunState::queued);
  r.attempts = row[11].as<std::int64_t>();
  r.worker = optional_int(row[12]);
  r.queued_at = real(row[13]);
  r.started_at = real(row[14]);
  r.finished_at = real(row[15]);
  if (!row[16].is_null()) {
    RunResultRecord result;
    result.outcome = target::parse_outcome(text(row[16])).value_or(target::Outcome::crashed);
    result.cause = text(row[17]);
    if (const auto code = optional_int(row[18])) result.exit_code = static_cast<int>(*code);
    if (const auto sig = optional_int(row[19])) result.signal = static_cast<int>(*sig);
    result.metrics = parse_json_column(text(row[20]));
    result.wall_seconds = real(row[21]);
    result.cpu_seconds = real(row[22]);
    result.peak_rss_kb = optional_int(row[23]).value_or(0);
    result.workdir = text(row[24]);
    result.stdout_log = text(row[25]);
    result.stderr_log = text(row[26]);
    result.trajectory = text(row[27]);
    result.stderr_tail = text(row[28]);
    r.result = std::move(result);
  }
  return r;
}

TrialRecord read_trial(const pqxx::row& row) {
  TrialRecord t;
  t.id = row[0].as<std::int64_t>();
  t.study = row[1].as<std::int64_t>();
  t.number = row[2].as<std::int64_t>();
  t.step = text(row[3]);
  t.key = text(row[4]);
  t.config = config_from_json(nlohmann::json::parse(text(row[5])));
  t.state = parse_trial_state(text(row[6])).value_or(TrialState::pending);
  if (!row[7].is_null()) t.objective = number(row[7]);
  t.attributes = parse_json_column(text(row[8]));
  return t;
}

StudyInfo read_study(const pqxx::row& row) {
  return StudyInfo{row[0].as<std::int64_t>(), text(row[1]), parse_json_column(text(row[2])),
                   real(row[3])};
}

std::string quoted(pqxx::transaction_base& tx, const std::string& value) {
  return fmt::format("'{}'", tx.esc(value));
}

std::string literal(double value) {
  return fmt::format("{:.17g}::double precision", value);
}

}  // namespace slamtune::storage::postgres_rows
