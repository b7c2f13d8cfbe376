#pragma once
// Every train step's optimiser built once before the study's first run and dropped: an unknown
// kind or key, or a setting it refuses, is reported before the baseline's first run, not after
// hours of baseline runs. The train step builds it again on the space it then tunes (the
// sensitivity's top k).

#include "core/search_space.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::method {

// `space`: the study's whole space, checked against the target. Throws InputError naming the
// study file.
void check_train_optimizers(const studyfile::StudyFile& file, const SearchSpace& space);

}  // namespace slamtune::method
