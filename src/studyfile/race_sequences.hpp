#pragma once
// How many validation sequences a race needs before it can have a survivor. The race tests each
// candidate across sequences with Wilcoxon's signed-rank test, whose smallest one-sided p over m
// sequences is 2^-m whatever the seeds, so a study file whose race cannot reach its threshold
// is refused when it is read (method/validation_race.hpp runs the race itself).

#include <cstddef>

namespace slamtune::studyfile {

// The fewest validation sequences with which `candidates` candidates raced over `looks` looks
// at family-wise `alpha` can have a survivor: the smallest m with candidates x 2^-m below
// alpha / looks (all m sequences better, Holm's first step).
std::size_t race_sequences_needed(std::size_t candidates, std::size_t looks, double alpha);

}  // namespace slamtune::studyfile
