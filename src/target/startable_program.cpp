#include "target/startable_program.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string_view>

#include "core/input_error.hpp"

namespace slamtune::target {
namespace {

bool is_executable_file(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && ::access(path.c_str(), X_OK) == 0;
}

// The folder of PATH holding `name`, as execvp would search it.
std::optional<std::filesystem::path> find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string_view dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  while (true) {
    const auto colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    const auto candidate = std::filesystem::path(dir.empty() ? "." : std::string(dir)) / name;
    if (is_executable_file(candidate)) return candidate;
    if (colon == std::string_view::npos) return std::nullopt;
    dirs.remove_prefix(colon + 1);
  }
}

}  // namespace

void require_startable_program(const TargetSpec& spec, const std::string& source,
                               std::size_t line) {
  const std::string& program = spec.executable;
  if (program.find('/') != std::string::npos) {
    std::error_code ec;
    if (!std::filesystem::exists(program, ec))
      throw InputError(source, line,
                       "executable '" + program +
                           "' does not exist (a path with a '/' is relative to the target "
                           "file's folder)");
    if (!is_executable_file(program))
      throw InputError(source, line,
                       "executable '" + program +
                           "' is not an executable file (chmod +x it, or name the program)");
    return;
  }
  if (find_on_path(program)) return;
  std::string hint = "; give its path instead";
  if (!spec.source.empty() && is_executable_file(spec.source.parent_path() / program))
    hint = "; to run the one beside the target file write ./" + program;
  throw InputError(source, line,
                   "executable '" + program +
                       "' is not a program on PATH (a bare name is looked "
                       "up there, as a shell does)" +
                       hint);
}

}  // namespace slamtune::target
