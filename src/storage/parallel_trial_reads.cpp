#include "storage/parallel_trial_reads.hpp"

#include <algorithm>
#include <exception>
#include <future>
#include <memory>
#include <vector>

namespace slamtune::storage {

std::size_t visit_stored_trials_in_parts(
    Storage& storage, StudyId study, const std::string& step, std::size_t max_parts,
    const std::function<void(std::size_t part, const StoredTrial& row)>& visit,
    std::int64_t min_numbers_per_part) {
  const auto numbers = storage.step_numbers(study, step);
  if (!numbers) return 0;
  const std::int64_t width = numbers->last - numbers->first + 1;
  const std::size_t wanted = std::clamp<std::size_t>(
      static_cast<std::size_t>(width / std::max<std::int64_t>(min_numbers_per_part, 1)), 1,
      std::max<std::size_t>(max_parts, 1));
  // Each extra part needs a connection of its own; a storage that cannot be opened again (an
  // in-memory SQLite database has nothing to reopen) is read on one thread, as it always was.
  std::vector<std::unique_ptr<Storage>> readers;
  for (std::size_t p = 1; p < wanted; ++p) {
    try {
      readers.push_back(open_storage_read_only(storage.url()));
    } catch (const std::exception&) {
      readers.clear();
      break;
    }
  }
  const std::size_t parts = readers.size() + 1;
  const auto range_of = [&](std::size_t p) {
    const std::int64_t size = width / static_cast<std::int64_t>(parts);
    const std::int64_t first = numbers->first + static_cast<std::int64_t>(p) * size;
    const std::int64_t last = p + 1 == parts ? numbers->last : first + size - 1;
    return NumberRange{first, last};
  };
  std::vector<std::future<void>> others;
  for (std::size_t p = 1; p < parts; ++p) {
    others.push_back(std::async(std::launch::async, [&, p] {
      readers[p - 1]->visit_stored_trial_range(study, step, range_of(p),
                                               [&](const StoredTrial& row) { visit(p, row); });
    }));
  }
  std::exception_ptr error;
  try {
    storage.visit_stored_trial_range(study, step, range_of(0),
                                     [&](const StoredTrial& row) { visit(0, row); });
  } catch (...) {
    error = std::current_exception();
  }
  for (auto& other : others) {
    try {
      other.get();
    } catch (...) {
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  return parts;
}

}  // namespace slamtune::storage
