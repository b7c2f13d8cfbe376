#pragma once
// What a step needs from the steps before it, checked once the study file is read: a select
// after a train step, a validate or test step after a select, the default's baseline on the
// sequences that selection and testing compare with, held-out sequences that no tuning or
// validation step saw (by name or by the same frames of the same recording), and a space for
// the steps that change parameters. Each problem is an InputError on the step's line.

#include "studyfile/study_file.hpp"

namespace slamtune::studyfile {

void check_step_order(const StudyFile& study);

}  // namespace slamtune::studyfile
