#include "studyfile/study_sequence.hpp"

#include <fmt/format.h>

#include "core/input_error.hpp"

namespace slamtune::studyfile {

dataset::SequenceOptions sequence_options(const SequenceEntry& entry) {
  dataset::SequenceOptions options;
  options.rectify_alpha = entry.rectify_alpha;
  return options;
}

target::SequenceRef study_sequence_ref(const dataset::StereoSequence& opened,
                                       const SequenceEntry& entry, const std::string& study_file) {
  // The layout is known only once the folder is read: a KITTI sequence has no distorted images
  // and a ground truth per frame, so these keys would say something that no run does.
  if (opened.layout != dataset::SequenceLayout::asl) {
    for (const auto& [key, line] : {std::pair{"rectify_alpha", entry.rectify_alpha_line},
                                    std::pair{"ground_truth", entry.ground_truth_line}}) {
      if (line == 0) continue;
      throw InputError(
          study_file, line,
          fmt::format("sequence '{}': '{}' applies to ASL (EuRoC/TUM-VI) sequences "
                      "only, and {} is a {} sequence: remove the key",
                      entry.name, key, opened.path.string(), dataset::to_string(opened.layout)));
    }
  }
  auto ref = target::sequence_ref(opened, entry.name);
  ref.ground_truth_association.offset = entry.ground_truth_offset;
  ref.ground_truth_association.max_diff = entry.ground_truth_max_diff;
  return ref;
}

target::SequenceRef open_study_sequence(const SequenceEntry& entry,
                                        const std::filesystem::path& folder,
                                        const dataset::FrameRangeSpec& range,
                                        const std::string& study_file) {
  dataset::StereoSequence opened;
  try {
    opened = dataset::open_stereo_sequence(folder, range, sequence_options(entry));
  } catch (const InputError& e) {
    throw InputError(study_file, entry.line,
                     fmt::format("sequence '{}': {}", entry.name, e.what()));
  }
  return study_sequence_ref(opened, entry, study_file);
}

}  // namespace slamtune::studyfile
