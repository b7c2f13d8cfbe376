#pragma once
// Rows of the PostgreSQL backend's tables as Storage's records: the column lists every query of
// runs and trials selects, and their readers (shared by postgres_storage.cpp and the dashboard
// reads).

#include <pqxx/pqxx>
#include <string>
#include <string_view>

#include "storage/storage.hpp"

namespace slamtune::storage::postgres_rows {

extern const char* const kRunColumns;    // of "runs r", in read_run's order
extern const char* const kTrialColumns;  // of "trials", in read_trial's order

// The condition that a run of "runs r" belongs to the step in parameter `step_parameter`
// ("$3"), of the study in $1: through the step's trials.
std::string runs_of_step(std::string_view step_parameter);
// The conditions of `filter` on "runs r", with $1 the study, $2 the trial, $3 the step and $4
// the state (a filter not asked for is "$N IS NULL", true).
std::string run_filter_conditions(const RunFilter& filter);

std::string text(const pqxx::field& f);  // "" for NULL
std::optional<std::int64_t> optional_int(const pqxx::field& f);
double number(const pqxx::field& f);  // a non-NULL double
double real(const pqxx::field& f);    // 0 for NULL
RunRecord read_run(const pqxx::row& row);
TrialRecord read_trial(const pqxx::row& row);
StudyInfo read_study(const pqxx::row& row);

// SQL literals for statements built with many rows (VALUES lists): a string (pqxx's own
// quote() trips a false -Wrestrict in GCC 12's string concatenation), and a double that reads
// back bit for bit, so a fidelity written in one statement compares equal in the next.
std::string quoted(pqxx::transaction_base& tx, const std::string& value);
std::string literal(double value);

}  // namespace slamtune::storage::postgres_rows
