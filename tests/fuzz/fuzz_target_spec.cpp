// A target file through parse_target_spec, as `slamtune run --target` and a study's target
// file are read. Accepted or rejected with InputError naming a line of the file; inputs with
// `parameters_from` (which runs the named program) are skipped.
#include <cstdint>

#include "fuzz_support.hpp"
#include "target/target_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto text = slamtune::fuzz::as_text(data, size);
  if (text.find("parameters_from") != std::string_view::npos) return 0;
  const std::string source = (slamtune::fuzz::scratch_dir() / "target.yaml").string();
  try {
    slamtune::target::parse_target_spec(std::string(text), source, slamtune::fuzz::scratch_dir());
  } catch (const slamtune::InputError& e) {
    slamtune::fuzz::check_rejection(e, source, text);
  }
  return 0;
}
