#include "dataset/asl_stamps.hpp"

#include <fmt/format.h>

#include <fstream>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"

namespace slamtune::dataset {

std::vector<AslImageEntry> read_asl_image_list(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot open the camera's data.csv");
  std::vector<AslImageEntry> entries;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos)
      throw InputError(file.string(), number,
                       "expected 'stamp_ns,filename' (e.g. 1403636579763555584,"
                       "1403636579763555584.png)");
    std::string_view stamp_text(line.data(), comma);
    while (!stamp_text.empty() && stamp_text.back() == ' ') stamp_text.remove_suffix(1);
    const auto stamp = parse_int64(stamp_text);
    if (!stamp || *stamp < 0)
      throw InputError(file.string(), number,
                       fmt::format("'{}' is not a stamp in whole nanoseconds", stamp_text));
    std::string name = line.substr(comma + 1);
    while (!name.empty() && name.front() == ' ') name.erase(name.begin());
    if (name.empty() || name.find(',') != std::string::npos ||
        name.find("..") != std::string::npos || name.front() == '/')
      throw InputError(file.string(), number,
                       "the second column must be an image file name inside data/");
    if (!entries.empty() && *stamp <= entries.back().stamp_ns)
      throw InputError(
          file.string(), number,
          fmt::format("stamp {} {} the stamp of line {}: stamps must increase strictly (sort the "
                      "file, remove duplicated lines)",
                      *stamp, *stamp == entries.back().stamp_ns ? "repeats" : "is before",
                      entries.back().line));
    entries.push_back({*stamp, std::move(name), number});
  }
  if (entries.empty())
    throw InputError(file.string(), number, "lists no image: a line 'stamp_ns,filename' each");
  return entries;
}

StereoPairing pair_stereo_stamps(const std::vector<AslImageEntry>& left,
                                 const std::vector<AslImageEntry>& right) {
  StereoPairing pairing;
  std::size_t l = 0, r = 0;
  while (l < left.size() || r < right.size()) {
    if (r == right.size() || (l < left.size() && left[l].stamp_ns < right[r].stamp_ns)) {
      pairing.left_only.push_back(left[l++].stamp_ns);
    } else if (l == left.size() || right[r].stamp_ns < left[l].stamp_ns) {
      pairing.right_only.push_back(right[r++].stamp_ns);
    } else {
      pairing.pairs.emplace_back(l++, r++);
    }
  }
  return pairing;
}

}  // namespace slamtune::dataset
