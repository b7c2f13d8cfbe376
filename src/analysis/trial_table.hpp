#pragma once
// The table of trials the analyses read: each trial's config, its objective (nullopt when it
// failed) and whether it ran at full fidelity, with the space the trials were drawn from. The
// method layer fills it from a stored train step (method/step_importance.hpp); analyses never
// see storage or the study file, so they can be run on any table of trials.

#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/search_space.hpp"

namespace slamtune::analysis {

struct TrialRow {
  const Config* config = nullptr;   // owned by whoever filled the table
  std::optional<double> objective;  // nullopt: failed (or not finished)
  bool finished = false;
  bool full_fidelity = true;  // false: a prefix of the frames, not comparable with full runs
};

struct TrialTable {
  std::string step;
  std::string optimizer;
  // The space the trials were drawn from; nullptr when it was not recorded (bounds and
  // categories are then taken from the trials' own values).
  const SearchSpace* space = nullptr;
  std::vector<TrialRow> rows;  // in the optimiser's order
};

}  // namespace slamtune::analysis
