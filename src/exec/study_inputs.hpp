#pragma once
// What a study runs on, checked against its target before the first run (exec/study_setup.hpp
// makes it from a study file): the search space, the sensitivity step's placebo, and every
// sequence with the frames a full run uses. The pipeline plans its steps from it.

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "core/search_space.hpp"

namespace slamtune::exec {

// A sequence as a study needs it: where it is and which frames a full run uses.
struct SequenceInfo {
  std::string name;
  std::filesystem::path path;
  std::size_t first_frame = 0;
  std::size_t end_frame = 0;  // exclusive
  std::size_t total_frames = 0;
};

struct StudyInputs {
  SearchSpace space;                 // the study's space, checked against the target
  std::optional<Parameter> placebo;  // the sensitivity step's placebo when not in the space
  std::map<std::string, SequenceInfo> sequences;
};

}  // namespace slamtune::exec
