#pragma once
// The `data.csv` of an ASL camera folder: one image per line, "stamp_ns,filename" (a '#' header
// line first), and the pairing of the two cameras' images into stereo pairs by stamp.
// Stamps stay integer nanoseconds everywhere: a double holds seconds since 1970 only to ~0.2 us.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace slamtune::dataset {

struct AslImageEntry {
  std::int64_t stamp_ns = 0;
  std::string filename;  // relative to the camera's data/ folder
  std::size_t line = 0;  // in data.csv, for messages
};

// Throws InputError naming the file and line of a malformed line, an unsorted or duplicated
// stamp, or a file with no image.
std::vector<AslImageEntry> read_asl_image_list(const std::filesystem::path& data_csv);

struct StereoPairing {
  // Index pairs (left entry, right entry) of equal stamps, in time order.
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  // Stamps of one camera that the other camera has no image for: reported, never paired with a
  // neighbour (a guess would pair images taken at different times).
  std::vector<std::int64_t> left_only;
  std::vector<std::int64_t> right_only;
};

// Pairs sorted lists by equal stamp.
StereoPairing pair_stereo_stamps(const std::vector<AslImageEntry>& left,
                                 const std::vector<AslImageEntry>& right);

}  // namespace slamtune::dataset
