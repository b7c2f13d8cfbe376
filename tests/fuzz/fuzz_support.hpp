#pragma once
// What the fuzz harnesses share. Each harness feeds one entry point of slamtune the bytes the
// fuzzer makes, through the same function the CLI calls, and checks what must hold for every
// input: a reader either returns a value or throws InputError (never anything else, never a
// crash), and a rejection names a line the input has. A broken property calls
// violated(), which aborts: libFuzzer keeps the input, and the replay test of the ordinary suite
// (replay_main.cpp) fails on it.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>

#include "core/input_error.hpp"

namespace slamtune::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Prints what broke and aborts.
[[noreturn]] void violated(const std::string& what);

// A folder of this process's own for the inputs that readers take as files (removed at exit).
const std::filesystem::path& scratch_dir();
// Writes `text` to scratch_dir()/name and returns the path.
std::filesystem::path write_input(const std::string& name, std::string_view text);

// Lines of `text` as an editor counts them (a last line without a newline counts).
std::size_t line_count(std::string_view text);

// A file a harness wrote from the fuzzer's bytes, as the reader was told its name.
struct InputFile {
  std::string source;
  std::string_view text;
};
// A rejection must name a line that exists in the file it blames: line 1..line_count(text) of
// one of `inputs`, or 0 (the file as a whole: empty, unreadable). A rejection that names a file
// the fuzzer did not write (a fixture's image, the folder) must not name a line of it.
void check_rejection(const InputError& error, std::initializer_list<InputFile> inputs);
inline void check_rejection(const InputError& error, const std::string& source,
                            std::string_view text) {
  check_rejection(error, {InputFile{source, text}});
}

// The input cut at the first "\n---\n" into two parts (the second empty when there is none):
// harnesses whose entry point reads two files.
std::pair<std::string_view, std::string_view> split_in_two(std::string_view text);

}  // namespace slamtune::fuzz
