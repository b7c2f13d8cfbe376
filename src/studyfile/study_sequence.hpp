#pragma once
// A study's sequence opened as its entry in the study file says: its frame range, the
// rectification of an ASL sequence (rectify_alpha) and the association of its stamped ground
// truth (ground_truth: {offset, max_diff}). Every place that opens a study's sequence for a run
// or for its scores (the study's setup, on this machine or a worker's, and the report) opens it
// here, so that all of them rectify and associate alike.

#include <filesystem>
#include <string>

#include "dataset/frame_range.hpp"
#include "dataset/stereo_sequence.hpp"
#include "studyfile/study_file.hpp"
#include "target/run_types.hpp"

namespace slamtune::studyfile {

// How the entry's sequence is opened (its rectify_alpha).
dataset::SequenceOptions sequence_options(const SequenceEntry& entry);

// The opened sequence as a run sees it, named after the entry and with the entry's ground-truth
// association. Throws InputError naming `study_file` and the key's line when the entry gives a
// key of ASL sequences (rectify_alpha, ground_truth) and `opened` is not one.
target::SequenceRef study_sequence_ref(const dataset::StereoSequence& opened,
                                       const SequenceEntry& entry, const std::string& study_file);

// Opens `folder` (the entry's path, or where this machine mounts it) with `range` and the
// entry's options, then study_sequence_ref. An unusable sequence is an InputError naming
// `study_file` and the entry's line, with the sequence's own error after it.
target::SequenceRef open_study_sequence(const SequenceEntry& entry,
                                        const std::filesystem::path& folder,
                                        const dataset::FrameRangeSpec& range,
                                        const std::string& study_file);

}  // namespace slamtune::studyfile
