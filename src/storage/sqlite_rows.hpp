#pragma once
// Reading trial and run rows of the SQLite schema (sqlite_storage.cpp), shared by the writer's
// methods and the dashboard reads so both decode a row the same way.

#include <string>

#include "storage/sqlite_connection.hpp"
#include "storage/storage.hpp"

namespace slamtune::storage::sqlite_rows {

// Column lists, in the order read_run() / read_trial() read them (runs aliased as r).
extern const char* const kRunColumns;
extern const char* const kTrialColumns;

RunRecord read_run(const sqlite::Statement& s);
TrialRecord read_trial(const sqlite::Statement& s);
StudyInfo read_study(const sqlite::Statement& s);

}  // namespace slamtune::storage::sqlite_rows
