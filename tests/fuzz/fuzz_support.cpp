#include "fuzz_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace slamtune::fuzz {

void violated(const std::string& what) {
  std::fprintf(stderr, "fuzz property violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

namespace {

struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    path = std::filesystem::temp_directory_path() / ("slamtune-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

const std::filesystem::path& scratch_dir() {
  static const ScratchDir dir;
  return dir.path;
}

std::filesystem::path write_input(const std::string& name, std::string_view text) {
  const auto path = scratch_dir() / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) violated("cannot write " + path.string());
  return path;
}

std::size_t line_count(std::string_view text) {
  const auto newlines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  return newlines + (text.empty() || text.back() != '\n' ? 1 : 0);
}

void check_rejection(const InputError& error, std::initializer_list<InputFile> inputs) {
  for (const auto& input : inputs) {
    if (error.source() != input.source) continue;
    if (error.line() > line_count(input.text)) {
      violated("the message names line " + std::to_string(error.line()) + " of " + input.source +
               ", which has " + std::to_string(line_count(input.text)) + " lines: " + error.what());
    }
    return;
  }
  if (error.line() != 0) {
    violated("the message names line " + std::to_string(error.line()) + " of " + error.source() +
             ", a file not made of the input: " + error.what());
  }
}

std::pair<std::string_view, std::string_view> split_in_two(std::string_view text) {
  const auto cut = text.find("\n---\n");
  if (cut == std::string_view::npos) return {text, {}};
  return {text.substr(0, cut + 1), text.substr(cut + 5)};
}

}  // namespace slamtune::fuzz
