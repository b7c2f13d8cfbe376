#pragma once
// Which files of a run the dashboard may send: only those storage names for the run (its
// stdout and stderr logs and its trajectory), and only while they resolve, links followed,
// to a regular file inside the run's workdir. Anything else, a "../../etc/passwd", an encoded
// traversal or a link out of the workdir, is not found.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "storage/storage.hpp"

namespace slamtune::serve {

struct RunFile {
  std::string role;                 // "stdout", "stderr", "trajectory"
  std::string relative;             // its path below the workdir, as the URL names it
  std::filesystem::path canonical;  // where it really is
};

// The run's files that exist and pass the checks above.
std::vector<RunFile> run_files(const storage::RunRecord& run);

// The file that `requested` (a path below the workdir, already URL-decoded) names, if it is
// one of run_files(run).
std::optional<RunFile> find_run_file(const storage::RunRecord& run, const std::string& requested);

}  // namespace slamtune::serve
