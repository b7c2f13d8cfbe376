// A study file through parse_study_file, the function `slamtune study run` and every study verb
// call on the file's text. An input is accepted or rejected with InputError naming a line of
// the file. (An inline target's `parameters_from` runs a program to list its parameters: inputs
// that ask for one are skipped, so that the fuzzer never runs what it typed.)
#include <cstdint>

#include "fuzz_support.hpp"
#include "studyfile/study_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto text = slamtune::fuzz::as_text(data, size);
  if (text.find("parameters_from") != std::string_view::npos) return 0;
  const std::string source = (slamtune::fuzz::scratch_dir() / "study.yaml").string();
  try {
    slamtune::studyfile::parse_study_file(std::string(text), source);
  } catch (const slamtune::InputError& e) {
    slamtune::fuzz::check_rejection(e, source, text);
  }
  return 0;
}
