#pragma once
// A big step's trials read on several threads at once: a report or an export of a step of a
// million trials spends most of its time reading rows and parsing them, one core busy while the
// others wait. The step is split into consecutive ranges of trial numbers, and each range is
// read on a thread of its own through a read-only connection of its own (on PostgreSQL the
// server's share of the work splits as well).

#include <cstddef>
#include <functional>
#include <string>

#include "storage/storage.hpp"

namespace slamtune::storage {

// Trials per part below which a step is not split further: a thread and a connection cost
// about a millisecond, a hundred thousand trials a good part of a second.
inline constexpr std::int64_t kTrialsPerReadPart = 100'000;

// Visits every trial of `step` once: visit(part, row) is called from part's thread, each part's
// rows in number order, and every row of part p has a lower number than those of part p + 1,
// so concatenating the parts in order gives visit_stored_trials' order. Uses at most
// `max_parts` parts (numbered from 0), fewer for a small step, and one when the storage cannot
// be opened a second time (an in-memory database). The first part uses `storage` itself. Each
// part reads its own snapshot: a step written to meanwhile may show a trial's newer state in one
// part, never a trial twice or none. Returns how many parts were used. An exception from a part
// is rethrown once every part has stopped.
// A part spans at least `min_numbers_per_part` trial numbers.
std::size_t visit_stored_trials_in_parts(
    Storage& storage, StudyId study, const std::string& step, std::size_t max_parts,
    const std::function<void(std::size_t part, const StoredTrial& row)>& visit,
    std::int64_t min_numbers_per_part = kTrialsPerReadPart);

}  // namespace slamtune::storage
