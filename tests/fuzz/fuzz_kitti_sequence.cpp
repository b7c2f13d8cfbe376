// A KITTI odometry sequence's descriptors as every verb that opens a sequence reads them:
// calib.txt and times.txt of a folder with three stereo pairs (the input is the two files'
// texts, cut at the first line "---"), and calib.txt alone as KITTI raw's calibration reader
// takes it. An input is read or rejected with InputError naming a line of the file it blames.
#include <cstdint>
#include <cstdio>
#include <vector>

#include "dataset/image_file.hpp"
#include "dataset/stereo_calibration.hpp"
#include "dataset/stereo_sequence.hpp"
#include "fuzz_support.hpp"

namespace {

using slamtune::InputError;

// The sequence folder with its images, made once: only the descriptors change per input.
const std::filesystem::path& sequence_folder() {
  static const std::filesystem::path folder = [] {
    const auto dir = slamtune::fuzz::scratch_dir() / "sequence";
    const std::vector<std::uint8_t> pixels(8 * 4, 128);
    for (const char* camera : {"image_0", "image_1"}) {
      std::filesystem::create_directories(dir / camera);
      for (int i = 0; i < 3; ++i) {
        char name[16];
        std::snprintf(name, sizeof name, "%06d.png", i);
        slamtune::dataset::write_gray_png(dir / camera / name, pixels.data(), 8, 4, 8);
      }
    }
    return dir;
  }();
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [calib, times] = slamtune::fuzz::split_in_two(slamtune::fuzz::as_text(data, size));
  const auto& folder = sequence_folder();
  const auto calib_file = slamtune::fuzz::write_input("sequence/calib.txt", calib);
  const auto times_file = slamtune::fuzz::write_input("sequence/times.txt", times);
  try {
    slamtune::dataset::open_stereo_sequence(folder);
  } catch (const InputError& e) {
    slamtune::fuzz::check_rejection(e,
                                    {{calib_file.string(), calib}, {times_file.string(), times}});
  }
  try {
    slamtune::dataset::read_kitti_raw_calibration(calib_file);
  } catch (const InputError& e) {
    slamtune::fuzz::check_rejection(e, calib_file.string(), calib);
  }
  return 0;
}
