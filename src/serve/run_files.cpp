#include "serve/run_files.hpp"

namespace slamtune::serve {
namespace {

namespace fs = std::filesystem;

// `path` with links resolved, if it is a regular file strictly inside `root` (both canonical).
std::optional<fs::path> inside(const fs::path& root, const fs::path& path) {
  std::error_code ec;
  const auto real = fs::canonical(path, ec);
  if (ec || !fs::is_regular_file(real, ec)) return std::nullopt;
  const auto rel = real.lexically_relative(root);
  if (rel.empty() || rel.is_absolute() || *rel.begin() == "..") return std::nullopt;
  return real;
}

}  // namespace

std::vector<RunFile> run_files(const storage::RunRecord& run) {
  std::vector<RunFile> files;
  if (!run.result || run.result->workdir.empty()) return files;
  std::error_code ec;
  const auto root = fs::canonical(run.result->workdir, ec);
  if (ec) return files;
  const std::pair<const char*, const std::string*> named[] = {
      {"stdout", &run.result->stdout_log},
      {"stderr", &run.result->stderr_log},
      {"trajectory", &run.result->trajectory}};
  for (const auto& [role, stored] : named) {
    if (stored->empty()) continue;
    // A stored path may be relative to the workdir or absolute (inside it, or it is refused).
    const fs::path path = fs::path(*stored).is_absolute() ? fs::path(*stored)
                                                          : fs::path(run.result->workdir) / *stored;
    const auto real = inside(root, path);
    if (!real) continue;
    files.push_back({role, real->lexically_relative(root).generic_string(), *real});
  }
  return files;
}

std::optional<RunFile> find_run_file(const storage::RunRecord& run, const std::string& requested) {
  // Compared by name with what storage holds, never opened as asked: the request only selects.
  for (auto& file : run_files(run)) {
    if (file.relative == requested) return file;
  }
  return std::nullopt;
}

}  // namespace slamtune::serve
