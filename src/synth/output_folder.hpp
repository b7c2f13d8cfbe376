#pragma once
// What both sequence writers (KITTI layout: sequence_generator, ASL layout: euroc_sequence)
// need: the --out folders made or refused with what to change, and the seconds each part took.

#include <chrono>
#include <filesystem>

namespace slamtune::synth {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start);

// Creates `dir` (and its parents); InputError naming it when it cannot be a folder.
void make_folder(const std::filesystem::path& dir);

}  // namespace slamtune::synth
