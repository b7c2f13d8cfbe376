#pragma once
// `slamtune storage copy FROM TO`: moves studies between backends (a study started on a laptop
// in SQLite continues on the cluster's PostgreSQL). Everything the pipeline reads travels:
// the study and its attributes, its key -> value state (optimiser state, steps done), its
// trials with their numbers, states and objectives, and its runs with their results. A run that
// was running or interrupted arrives queued (its claim belongs to the old storage's worker).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/storage.hpp"

namespace slamtune::storage {

struct CopyReport {
  std::vector<std::string> studies;
  std::int64_t trials = 0;
  std::int64_t runs = 0;
  std::int64_t requeued = 0;  // runs that were running or interrupted in the source
};

// The studies a copy takes: the named one (InputError when `from` lacks it, naming those it
// holds), or all. Called before the destination is opened, so that a mistyped name does not
// leave a new, empty SQLite file behind.
std::vector<StudyInfo> studies_to_copy(Storage& from, const std::optional<std::string>& name);

// Copies one study (or every study when `name` is empty). Throws InputError, before writing
// anything, when a study is missing from `from` or already holds trials in `to`.
CopyReport copy_studies(Storage& from, Storage& to, const std::optional<std::string>& name);

}  // namespace slamtune::storage
