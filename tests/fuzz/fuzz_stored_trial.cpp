// What a study reads back from its storage: a training trial's stored row (its config and
// attributes as JSON text, read by simdjson) and a step's stored search space (nlohmann JSON).
// Storage is written by slamtune, but a copied, hand-edited or half-migrated database must
// still give an error naming the trial, never a crash: the trial reader throws only
// std::invalid_argument, the space reader too. The input is the config text, then the
// attributes after the first line "---".
#include <nlohmann/json.hpp>

#include <cstdint>
#include <stdexcept>

#include "core/search_space.hpp"
#include "fuzz_support.hpp"
#include "method/train_trial_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [config, attributes] =
      slamtune::fuzz::split_in_two(slamtune::fuzz::as_text(data, size));
  static slamtune::method::TrainTrialReader reader;
  slamtune::storage::StoredTrial row;
  row.id = 7;
  row.number = 3;
  row.key = "a=1";
  row.config = config;
  row.attributes = attributes;
  row.state = slamtune::storage::TrialState::complete;
  row.objective = 0.5;
  try {
    reader.read(row);
  } catch (const std::invalid_argument&) {
  }
  nlohmann::json space;
  try {
    space = nlohmann::json::parse(config);
  } catch (const nlohmann::json::exception&) {
    return 0;  // not JSON: nlohmann's own reader, fuzzed on OSS-Fuzz
  }
  try {
    slamtune::search_space_from_json(space);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
