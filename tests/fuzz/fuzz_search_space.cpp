// A study's `space:` mapping through search_space_from_yaml, as a study's setup calls it
// (method/study_setup.cpp: a mapping only, its errors kept on a line of the file by
// within_lines_of_its_file). What must hold:
// - accepted, or rejected with InputError naming a line of the file;
// - an accepted space stored as JSON (as a study stores the space a step tuned) reads back as the
//   same space: the same names, types, bounds and grid values.
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include <cstdint>

#include "core/input_lines.hpp"
#include "core/search_space.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto text = slamtune::fuzz::as_text(data, size);
  const std::string source = slamtune::fuzz::write_input("space.yaml", text).string();
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception&) {
    return 0;  // not YAML at all: yaml-cpp's own reader, fuzzed on OSS-Fuzz
  }
  if (!root.IsMap() || !root["space"].IsMap()) return 0;
  try {
    const auto space = slamtune::search_space_from_yaml(root["space"], source);
    const auto json = slamtune::to_json(space);
    const auto back = slamtune::search_space_from_json(json);
    if (slamtune::to_json(back) != json) slamtune::fuzz::violated("space JSON round trip changed");
  } catch (const slamtune::InputError& e) {
    slamtune::fuzz::check_rejection(slamtune::within_lines_of_its_file(e), source, text);
  }
  return 0;
}
